// The camera hook of the hardware driver (hardware.hpp): `camera: none` (or no camera key at all)
// builds none; `camera.*` keys (the YAML map `camera:` of the driver section) build the video
// camera (drivers/src/camera, docs/hardware-camera.md).
#include "spg/core/error.hpp"
#include "spg/drivers/camera.hpp"
#include "spg/drivers/hardware.hpp"

namespace spg::drivers {

std::unique_ptr<CameraDevice> make_camera_device(const DriverParams& camera_params) {
  bool has_keys = false;
  for (const auto& kv : camera_params.values()) has_keys |= kv.first.rfind("camera.", 0) == 0;
  const std::string camera = camera_params.get_string("camera", has_keys ? "video" : "none");
  if (camera == "none") {
    if (has_keys)
      throw InvalidArgument("INVALID_PARAMETER",
                            "parameter 'camera' is 'none' but camera.* keys are given");
    return nullptr;
  }
  if (camera != "video")
    throw InvalidArgument("INVALID_PARAMETER",
                          "parameter 'camera' = '" + camera + "': expected none or a camera.* map");
  return make_video_camera_device(camera_params);
}

}  // namespace spg::drivers
