// The camera hook of the hardware driver (hardware.hpp). The camera device implementation
// (issue 10, camera part) replaces the body below; until then only "no camera" is accepted.
#include "spg/core/error.hpp"
#include "spg/drivers/hardware.hpp"

namespace spg::drivers {

std::unique_ptr<CameraDevice> make_camera_device(const DriverParams& camera_params) {
  const std::string camera = camera_params.get_string("camera", "none");
  if (camera == "none" && camera_params.values().size() <= 1) {
    return nullptr;
  }
  throw InvalidArgument("INVALID_PARAMETER",
                        "parameter 'camera' = '" + camera +
                            "': no camera device is built into this spgd (only 'none')");
}

}  // namespace spg::drivers
