// VideoCameraDevice against real video files and image sequences written from rendered frames:
// the capture code a UVC device runs, with OpenCV's file readers as the peer.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "camera_fixture.hpp"
#include "spg/vision/pipeline.hpp"

using namespace spg;
using namespace spg::drivers;
using spg::test::TempDir;

namespace {

constexpr int kFrames = 6;

std::int64_t now_ns() {
  using namespace std::chrono;
  return duration_cast<nanoseconds>(steady_clock::now().time_since_epoch()).count();
}

double pixel_distance(const vision::Pixel& a, const vision::Pixel& b) {
  return std::hypot(a.u - b.u, a.v - b.v);
}

/// Largest distance between the tips the pipeline finds in `got` and in `want` (both cameras).
double tip_shift_px(const vision::StereoPipeline& pipe, const vision::StereoImages& got,
                    const vision::StereoImages& want) {
  const vision::FrameMeasurement a = pipe.measure(got), b = pipe.measure(want);
  EXPECT_TRUE(a.valid) << a.reason << ": " << a.detail;
  EXPECT_TRUE(b.valid) << b.reason << ": " << b.detail;
  const auto& x = a.observation;
  const auto& y = b.observation;
  return std::max({pixel_distance(x.left_tip.cam1, y.left_tip.cam1),
                   pixel_distance(x.left_tip.cam2, y.left_tip.cam2),
                   pixel_distance(x.right_tip.cam1, y.right_tip.cam1),
                   pixel_distance(x.right_tip.cam2, y.right_tip.cam2)});
}

class SideBySideVideo : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    frames_ = spg::test::rendered_frames(kFrames);
    std::vector<cv::Mat> sbs;
    for (const auto& f : frames_) sbs.push_back(spg::test::side_by_side(f));
    spg::test::write_mjpg(video_, sbs);
    calibration_ = spg::test::write_calibration(dir_);
  }
  TempDir dir_{"spg-camera"};
  std::string video_ = (dir_ / "run.avi").string();
  std::string calibration_;
  std::vector<vision::StereoImages> frames_;
};

}  // namespace

TEST_P(SideBySideVideo, ReadsBackTheRenderedViewsThenLosesTheCameraAtTheEndAndReopens) {
  const DriverParams params{{"camera.device", video_},
                            {"camera.backend", GetParam()},
                            {"camera.calibration", calibration_},
                            {"regulator.host", "ignored: not a camera key"}};
  auto camera = make_video_camera_device(params);
  ASSERT_TRUE(camera->calibration().has_value());
  const vision::StereoPipeline pipe(*camera->calibration());
  ASSERT_TRUE(camera->open().ok);
  EXPECT_TRUE(camera->is_open());
  std::int64_t previous = 0;
  double worst_diff = 0.0, worst_shift = 0.0;
  for (int k = 0; k < kFrames; ++k) {
    const std::int64_t before = now_ns();
    const Result<Frame> r = camera->grab();
    const std::int64_t after = now_ns();
    ASSERT_TRUE(r.ok()) << k << ": " << r.status.reason << " " << r.status.detail;
    ASSERT_TRUE(r.value.images.has_value());
    const vision::StereoImages& v = *r.value.images;
    ASSERT_EQ(v.cam1.size(), cv::Size(1280, 720));
    ASSERT_EQ(v.cam2.size(), cv::Size(1280, 720));
    EXPECT_TRUE(std::isnan(r.value.pressure_kpa));
    EXPECT_GT(r.value.stamp_ns, previous);
    EXPECT_GE(r.value.stamp_ns, before);
    EXPECT_LE(r.value.stamp_ns, after);
    previous = r.value.stamp_ns;
    // MJPG is lossy: close in grey levels, and the left half is camera 1 (not camera 2).
    const double d1 = spg::test::mean_abs_diff(v.cam1, frames_[k].cam1);
    const double d2 = spg::test::mean_abs_diff(v.cam2, frames_[k].cam2);
    EXPECT_LT(d1, 3.0);
    EXPECT_LT(d2, 3.0);
    EXPECT_GT(spg::test::mean_abs_diff(v.cam1, frames_[k].cam2), d1);
    worst_diff = std::max({worst_diff, d1, d2});
    const double shift = tip_shift_px(pipe, v, frames_[k]);
    EXPECT_LT(shift, 0.5) << "frame " << k;
    worst_shift = std::max(worst_shift, shift);
  }
  std::printf(
      "[figures] %s MJPG AVI, %d frames: mean |diff| <= %.2f grey levels, detected tips "
      "within %.3f px of the rendered frames'\n",
      GetParam(), kFrames, worst_diff, worst_shift);
  const Result<Frame> end = camera->grab();
  ASSERT_FALSE(end.ok());
  EXPECT_EQ(end.status.reason, "CAMERA_LOST");
  EXPECT_NE(end.status.detail.find("run.avi"), std::string::npos) << end.status.detail;
  EXPECT_FALSE(camera->is_open());
  EXPECT_EQ(camera->grab().status.reason, "CAMERA_LOST");  // stays lost until reopened

  ASSERT_TRUE(camera->open().ok);
  const Result<Frame> again = camera->grab();
  ASSERT_TRUE(again.ok()) << again.status.detail;
  EXPECT_GT(again.value.stamp_ns, previous);
  EXPECT_LT(spg::test::mean_abs_diff(again.value.images->cam1, frames_[0].cam1), 3.0);
}

// auto: FFmpeg reads the file; mjpeg: OpenCV's own MJPEG reader (another implementation).
INSTANTIATE_TEST_SUITE_P(Readers, SideBySideVideo, ::testing::Values("auto", "mjpeg"));

TEST(CameraImageSequence, ReadsAPrintfPatternThroughTheSameCode) {
  TempDir dir("spg-camera");
  const auto frames = spg::test::rendered_frames(3);
  for (int k = 0; k < 3; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "pair_%03d.png", k);
    ASSERT_TRUE(cv::imwrite((dir / name).string(), spg::test::side_by_side(frames[k])));
  }
  auto camera = make_video_camera_device({{"camera.device", (dir / "pair_%03d.png").string()}});
  EXPECT_FALSE(camera->calibration().has_value());
  ASSERT_TRUE(camera->open().ok);
  EXPECT_NE(camera->describe().find("images "), std::string::npos) << camera->describe();
  for (int k = 0; k < 3; ++k) {
    const Result<Frame> r = camera->grab();
    ASSERT_TRUE(r.ok()) << r.status.detail;
    // PNG is lossless: the very pixels.
    EXPECT_EQ(spg::test::mean_abs_diff(r.value.images->cam1, frames[k].cam1), 0.0);
    EXPECT_EQ(spg::test::mean_abs_diff(r.value.images->cam2, frames[k].cam2), 0.0);
  }
  EXPECT_EQ(camera->grab().status.reason, "CAMERA_LOST");
}

TEST(CameraTwoDevices, TwoFilesGiveCameraOneAndCameraTwo) {
  TempDir dir("spg-camera");
  const auto frames = spg::test::rendered_frames(3);
  std::vector<cv::Mat> one, two;
  for (const auto& f : frames) {
    one.push_back(f.cam1);
    two.push_back(f.cam2);
  }
  spg::test::write_mjpg((dir / "cam1.avi").string(), one);
  spg::test::write_mjpg((dir / "cam2.avi").string(), two);
  auto camera =
      make_video_camera_device({{"camera.layout", "two_devices"},
                                {"camera.device", (dir / "cam1.avi").string()},
                                {"camera.device2", (dir / "cam2.avi").string()},
                                {"camera.calibration", spg::test::write_calibration(dir)}});
  ASSERT_TRUE(camera->open().ok);
  for (int k = 0; k < 3; ++k) {
    const Result<Frame> r = camera->grab();
    ASSERT_TRUE(r.ok()) << r.status.detail;
    ASSERT_EQ(r.value.images->cam1.size(), cv::Size(1280, 720));
    EXPECT_LT(spg::test::mean_abs_diff(r.value.images->cam1, frames[k].cam1), 3.0);
    EXPECT_LT(spg::test::mean_abs_diff(r.value.images->cam2, frames[k].cam2), 3.0);
  }
  const Result<Frame> end = camera->grab();
  EXPECT_EQ(end.status.reason, "CAMERA_LOST");
  EXPECT_NE(end.status.detail.find("end of the video"), std::string::npos) << end.status.detail;
}
