// The camera's parameters and its open/timeout failures (no device needed).
#include <gtest/gtest.h>

#include "camera_fixture.hpp"
#include "spg/core/error.hpp"

using namespace spg;
using namespace spg::drivers;
using spg::test::TempDir;

namespace {

std::string reason_of(const DriverParams& p) {
  try {
    (void)make_video_camera_device(p);
  } catch (const InvalidArgument& e) {
    return e.reason() + " " + e.what();
  }
  return "accepted";
}

}  // namespace

TEST(CameraParams, DefaultsAreTheHbvSideBySideModule) {
  const CameraConfig c = CameraConfig::from_params({{"camera.device", "/dev/video2"}});
  EXPECT_EQ(c.layout, CameraLayout::kSideBySide);
  EXPECT_EQ(c.width, 2560);
  EXPECT_EQ(c.height, 720);
  EXPECT_EQ(c.view_width(), 1280);
  EXPECT_EQ(c.fourcc, "MJPG");
  EXPECT_DOUBLE_EQ(c.fps, 30.0);
  EXPECT_FALSE(c.exposure.has_value());
  const CameraConfig two = CameraConfig::from_params({{"camera.layout", "two_devices"},
                                                      {"camera.device", "0"},
                                                      {"camera.device2", "1"},
                                                      {"camera.exposure", "156"},
                                                      {"camera.gain", "4"}});
  EXPECT_EQ(two.width, 1280);
  EXPECT_EQ(two.view_width(), 1280);
  EXPECT_EQ(two.exposure.value_or(-1), 156.0);
  EXPECT_EQ(two.gain.value_or(-1), 4.0);
  VideoCameraDevice device(c);
  EXPECT_EQ(device.describe(), "uvc /dev/video2 2560x720 side-by-side MJPG 30 fps");
}

TEST(CameraParams, BadKeysAreNamed) {
  EXPECT_EQ(reason_of({}).rfind("MISSING_PARAMETER", 0), 0u);
  const std::string unknown = reason_of({{"camera.device", "0"}, {"camera.exposre", "1"}});
  EXPECT_EQ(unknown.rfind("UNKNOWN_PARAMETER", 0), 0u);
  EXPECT_NE(unknown.find("camera.exposre"), std::string::npos) << unknown;
  const std::string layout = reason_of({{"camera.device", "0"}, {"camera.layout", "stacked"}});
  EXPECT_NE(layout.find("INVALID_PARAMETER"), std::string::npos);
  EXPECT_NE(layout.find("camera.layout"), std::string::npos) << layout;
  EXPECT_NE(
      reason_of({{"camera.device", "0"}, {"camera.layout", "two_devices"}}).find("camera.device2"),
      std::string::npos);
  EXPECT_NE(reason_of({{"camera.device", "0"}, {"camera.fourcc", "MJPEG"}}).find("fourcc"),
            std::string::npos);
  EXPECT_NE(reason_of({{"camera.device", "0"}, {"camera.width", "2561"}}).find("even width"),
            std::string::npos);
}

TEST(CameraParams, ACalibrationOfAnotherSizeOrUnreadableIsRefused) {
  TempDir dir("spg-camera");
  const std::string cal = spg::test::write_calibration(dir);  // 1280x720 views
  EXPECT_EQ(reason_of({{"camera.device", "0"}, {"camera.calibration", cal}}), "accepted");
  const std::string size =
      reason_of({{"camera.device", "0"}, {"camera.calibration", cal}, {"camera.width", "1280"}});
  EXPECT_NE(size.find("camera.calibration"), std::string::npos) << size;
  EXPECT_NE(size.find("640x720"), std::string::npos) << size;
  const std::string missing =
      reason_of({{"camera.device", "0"}, {"camera.calibration", (dir / "none.yml").string()}});
  EXPECT_NE(missing.find("cannot read"), std::string::npos) << missing;
}

TEST(CameraOpen, AMissingDeviceOrFileIsNamed) {
  TempDir dir("spg-camera");
  for (const std::string& name : {std::string("/dev/video97"), (dir / "missing.avi").string()}) {
    auto camera = make_video_camera_device({{"camera.device", name}});
    const Status s = camera->open();
    EXPECT_EQ(s.reason, "CAMERA_OPEN_FAILED");
    EXPECT_NE(s.detail.find(name), std::string::npos) << s.detail;
    EXPECT_FALSE(camera->is_open());
    EXPECT_EQ(camera->grab().status.reason, "CAMERA_LOST");
  }
  // The second of two devices missing: named too, and nothing is left open.
  const std::string video = (dir / "one.avi").string();
  spg::test::write_mjpg(video, {cv::Mat(720, 1280, CV_8UC3, cv::Scalar::all(100))});
  auto two = make_video_camera_device({{"camera.layout", "two_devices"},
                                       {"camera.device", video},
                                       {"camera.device2", (dir / "two.avi").string()}});
  const Status s = two->open();
  EXPECT_EQ(s.reason, "CAMERA_OPEN_FAILED");
  EXPECT_NE(s.detail.find("two.avi"), std::string::npos) << s.detail;
  EXPECT_FALSE(two->is_open());
}

TEST(CameraOpen, ASourceOfAnotherFrameSizeIsRefused) {
  TempDir dir("spg-camera");
  const std::string video = (dir / "small.avi").string();
  spg::test::write_mjpg(video, {cv::Mat(480, 1280, CV_8UC3, cv::Scalar::all(100))});
  auto camera = make_video_camera_device({{"camera.device", video}});
  const Status s = camera->open();
  EXPECT_EQ(s.reason, "CAMERA_OPEN_FAILED");
  EXPECT_NE(s.detail.find("gives 1280x480"), std::string::npos) << s.detail;
}

TEST(CameraGrab, AReadSlowerThanTheFrameTimeoutIsCameraLost) {
  TempDir dir("spg-camera");
  const std::string video = (dir / "run.avi").string();
  const cv::Mat frame(720, 2560, CV_8UC3, cv::Scalar::all(100));
  spg::test::write_mjpg(video, {frame, frame, frame});
  // The device's clock: each read takes 300 ms; the timeout is 250 ms, then 400 ms.
  std::int64_t t = 0;
  const auto clock = [&t] { return t += 300'000'000; };  // t0 and t1 of each read
  CameraConfig c = CameraConfig::from_params({{"camera.device", video}});
  c.frame_timeout_ms = 250;
  VideoCameraDevice slow(c, clock);
  ASSERT_TRUE(slow.open().ok);
  const Result<Frame> r = slow.grab();
  EXPECT_EQ(r.status.reason, "CAMERA_LOST");
  EXPECT_NE(r.status.detail.find("within 250 ms"), std::string::npos) << r.status.detail;
  EXPECT_FALSE(slow.is_open());
  c.frame_timeout_ms = 400;
  VideoCameraDevice patient(c, clock);
  ASSERT_TRUE(patient.open().ok);
  const Result<Frame> ok = patient.grab();
  ASSERT_TRUE(ok.ok()) << ok.status.detail;
  EXPECT_EQ(ok.value.stamp_ns, t);  // stamped with the device's clock when read
}
