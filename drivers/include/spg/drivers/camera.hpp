#pragma once
// The stereo camera of a real gripper cell: cv::VideoCapture on a UVC device (V4L2), a network
// camera (an MJPEG-over-HTTP or RTSP stream read by FFmpeg), or a video file / image sequence
// through the very same capture code (tests, offline runs).
//
// Layouts: one side-by-side device whose frames hold both views (HBV OV9732: 2560x720 -> two
// 1280x720 views; the left half is camera 1 unless `camera.swap_views`), or two devices, one per
// camera (camera 1 = `camera.device`, camera 2 = `camera.device2`), grabbed together then
// retrieved (the two exposures are as close as the devices allow).
//
// Parameters (DriverParams keys, all with the prefix `camera.`; docs/hardware-camera.md):
//   device      (required) "/dev/video2", a V4L2 index "2", a network stream
//               "http://cam.local/stream.mjpg" / "rtsp://...", a video file "run.avi" or an image
//               sequence "frames/%04d.png"
//   device2     camera 2's source, required for layout two_devices (same forms)
//   layout      side_by_side | two_devices                                  [side_by_side]
//   backend     auto | v4l2 | ffmpeg | gstreamer | images | mjpeg            [auto]
//               (auto: V4L2 for /dev/video* and indices, FFmpeg for a URL, images for a printf
//               pattern, any other backend OpenCV has for a file)
//   width, height  the frame size each source delivers (side_by_side: both views together)
//                                                                      [2560 x 720 / 1280 x 720]
//   fps         requested frame rate (devices)                                [30]
//   fourcc      requested pixel format, 4 characters (devices)                [MJPG]
//   exposure    manual exposure in the device's unit (absent: automatic exposure)
//   gain        gain in the device's unit (absent: the device's)
//   frame_timeout_ms  a read that takes longer is CAMERA_LOST                  [2000]
//   open_timeout_ms   a network stream that does not answer within it fails open [5000]
//   calibration the stereo calibration file (YAML/JSON, vision::calibration_from_string) of one
//               view's size
//   swap_views  side_by_side: the right half is camera 1                       [false]
//
// A source that cannot be opened, or delivers another frame size than configured, fails open()
// with CAMERA_OPEN_FAILED naming it. A failed read (device unplugged, end of a video) or a read
// slower than the frame timeout is CAMERA_LOST with a detail; the device is then closed and
// open() reopens it (a video file starts again from its first frame). Frame stamps are
// steady_clock nanoseconds taken when the frame has been read, strictly increasing.
//
// Live sources (V4L2 devices, network streams) are read continuously by a thread of their own
// and grab() returns the first frame whose read ended after the call (waiting at most the frame
// timeout): a frame is never one that sat in a buffer while the gripper moved. Files and image
// sequences are read on demand, one frame per grab().
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spg/drivers/devices.hpp"
#include "spg/drivers/params.hpp"

namespace spg::drivers {

enum class CameraLayout { kSideBySide, kTwoDevices };

struct CameraConfig {
  std::string device;
  std::string device2;
  CameraLayout layout = CameraLayout::kSideBySide;
  std::string backend = "auto";
  int width = 2560;  ///< of one source's frame
  int height = 720;
  double fps = 30.0;
  std::string fourcc = "MJPG";
  std::optional<double> exposure;
  std::optional<double> gain;
  double frame_timeout_ms = 2000.0;
  double open_timeout_ms = 5000.0;  ///< network streams (FFmpeg)
  std::string calibration_file;
  bool swap_views = false;

  /// The keys under `prefix` (others are ignored: the composite driver shares the params).
  /// Throws InvalidArgument: UNKNOWN_PARAMETER, INVALID_PARAMETER, MISSING_PARAMETER (naming the
  /// full key, e.g. "camera.layout").
  static CameraConfig from_params(const DriverParams& params,
                                  const std::string& prefix = "camera.");
  /// Known keys without the prefix.
  static std::vector<std::string> keys();
  /// One view's size: side_by_side halves the width.
  int view_width() const { return layout == CameraLayout::kSideBySide ? width / 2 : width; }
};

class VideoCameraDevice final : public CameraDevice {
 public:
  /// Loads the calibration file now. Throws InvalidArgument (INVALID_PARAMETER naming
  /// camera.calibration) when it cannot be read, is not a calibration, or its image size is not
  /// one view's. `clock` (nanoseconds; default steady_clock) stamps the frames and times the
  /// reads against the frame timeout.
  explicit VideoCameraDevice(CameraConfig config, std::function<std::int64_t()> clock = {});
  ~VideoCameraDevice() override;
  VideoCameraDevice(const VideoCameraDevice&) = delete;
  VideoCameraDevice& operator=(const VideoCameraDevice&) = delete;

  Status open() override;
  void close() override;
  bool is_open() const override;
  Result<Frame> grab() override;
  std::optional<vision::StereoCalibration> calibration() const override { return calibration_; }
  std::string describe() const override;

  const CameraConfig& config() const noexcept { return config_; }
  /// Frames delivered since the last open().
  long frames_read() const noexcept { return frames_; }

 private:
  struct Source;
  Status open_source(Source& source, const std::string& name);
  Status lost(const std::string& detail);
  /// Live sources: the first frame of each whose read ended after t0; "" or the failure detail.
  std::string read_live(std::int64_t t0, cv::Mat& a, cv::Mat& b, std::int64_t& t1);

  CameraConfig config_;
  std::function<std::int64_t()> clock_;
  std::optional<vision::StereoCalibration> calibration_;
  std::unique_ptr<Source> first_, second_;
  long frames_ = 0;
  std::int64_t last_stamp_ns_ = 0;
  std::vector<std::string> notes_;  ///< settings a device refused (describe())
};

/// A VideoCameraDevice from the `camera.*` keys (the hardware driver reaches it through
/// make_camera_device, hardware.hpp).
/// Throws InvalidArgument as CameraConfig::from_params and VideoCameraDevice's constructor.
std::unique_ptr<CameraDevice> make_video_camera_device(const DriverParams& params);

}  // namespace spg::drivers
