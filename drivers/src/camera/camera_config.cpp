// CameraConfig::from_params: the `camera.*` keys of the hardware driver (spg/drivers/camera.hpp).
#include <cmath>

#include "spg/core/error.hpp"
#include "spg/drivers/camera.hpp"

namespace spg::drivers {

std::vector<std::string> CameraConfig::keys() {
  return {"device",
          "device2",
          "layout",
          "backend",
          "width",
          "height",
          "fps",
          "fourcc",
          "exposure",
          "gain",
          "frame_timeout_ms",
          "open_timeout_ms",
          "calibration",
          "swap_views"};
}

namespace {

[[noreturn]] void invalid(const std::string& key, const std::string& why) {
  throw InvalidArgument("INVALID_PARAMETER", "parameter '" + key + "': " + why);
}

}  // namespace

CameraConfig CameraConfig::from_params(const DriverParams& params, const std::string& prefix) {
  DriverParams own;  // the keys under the prefix, full names
  std::vector<std::string> known;
  for (const auto& k : keys()) known.push_back(prefix + k);
  for (const auto& [key, value] : params.values())
    if (key.compare(0, prefix.size(), prefix) == 0) own.set(key, value);
  own.check_known("camera", known);
  const auto key = [&](const char* k) { return prefix + k; };

  CameraConfig c;
  c.device = own.require_string(key("device"));
  c.layout = own.get_choice(key("layout"), "side_by_side", {"side_by_side", "two_devices"}) ==
                     "side_by_side"
                 ? CameraLayout::kSideBySide
                 : CameraLayout::kTwoDevices;
  if (c.layout == CameraLayout::kTwoDevices) {
    c.device2 = own.require_string(key("device2"));
    c.width = 1280;
  } else if (own.has(key("device2"))) {
    invalid(key("device2"), "only for layout two_devices");
  }
  c.backend = own.get_choice(key("backend"), c.backend,
                             {"auto", "v4l2", "ffmpeg", "gstreamer", "images", "mjpeg"});
  c.width = static_cast<int>(own.get_int(key("width"), c.width, 2, 16384));
  c.height = static_cast<int>(own.get_int(key("height"), c.height, 1, 16384));
  if (c.layout == CameraLayout::kSideBySide && c.width % 2 != 0)
    invalid(key("width"), "side_by_side needs an even width (two views)");
  c.fps = own.get_double(key("fps"), c.fps, 0.1, 1000.0);
  c.fourcc = own.get_string(key("fourcc"), c.fourcc);
  if (c.fourcc.size() != 4) invalid(key("fourcc"), "'" + c.fourcc + "' is not 4 characters");
  if (own.has(key("exposure"))) c.exposure = own.get_double(key("exposure"), 0.0);
  if (own.has(key("gain"))) c.gain = own.get_double(key("gain"), 0.0);
  c.frame_timeout_ms = own.get_double(key("frame_timeout_ms"), c.frame_timeout_ms, 1.0, 600000.0);
  c.open_timeout_ms = own.get_double(key("open_timeout_ms"), c.open_timeout_ms, 1.0, 600000.0);
  c.calibration_file = own.get_string(key("calibration"), "");
  c.swap_views = own.get_bool(key("swap_views"), false);
  if (c.swap_views && c.layout != CameraLayout::kSideBySide)
    invalid(key("swap_views"), "only for layout side_by_side (swap device and device2 instead)");
  return c;
}

std::unique_ptr<CameraDevice> make_video_camera_device(const DriverParams& params) {
  return std::make_unique<VideoCameraDevice>(CameraConfig::from_params(params));
}

}  // namespace spg::drivers
