// CalibrateCamera from captured views: a driver whose camera is the real VideoCameraDevice
// reading an MJPG AVI of rendered chessboard views (what a UVC camera in front of a moving board
// would deliver), through Controller::calibrate_camera's capture source.
#include <gtest/gtest.h>

#include <opencv2/videoio.hpp>

#include "spg/core/error.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/domain/controller.hpp"
#include "spg/drivers/camera.hpp"
#include "spg/test/board_views.hpp"
#include "spg/test/temp_dir.hpp"
#include "spg/vision/calibration.hpp"

using namespace spg;
using namespace spg::domain;

namespace {

/// A driver with only a camera (pressure is a stored number): enough for the capture path.
class CameraOnlyDriver final : public drivers::Driver {
 public:
  explicit CameraOnlyDriver(const drivers::DriverParams& p)
      : camera_(make_video_camera_device(p)) {}
  std::string kind() const override { return "camera-only"; }
  drivers::Capabilities capabilities() const override {
    drivers::Capabilities c;
    c.has_camera = true;
    c.camera_gives_images = true;
    c.description = camera_->describe();
    return c;
  }
  std::optional<vision::StereoCalibration> calibration() const override {
    return camera_->calibration();
  }

 protected:
  drivers::Status do_configure() override { return camera_->open(); }
  drivers::Status do_activate() override { return {}; }
  drivers::Status do_deactivate() override { return {}; }
  drivers::Status do_set_pressure_kpa(double p) override {
    pressure_ = p;
    return {};
  }
  drivers::Result<double> do_read_pressure_kpa() override {
    return drivers::Result<double>::success(pressure_);
  }
  drivers::Status do_vent() override {
    pressure_ = 0;
    return {};
  }
  drivers::Result<drivers::Frame> do_capture() override {
    auto r = camera_->grab();
    if (!r.ok())
      return drivers::Result<drivers::Frame>::failure(fail(r.status.reason, r.status.detail));
    return r;
  }

 private:
  std::unique_ptr<drivers::CameraDevice> camera_;
  double pressure_ = 0;
};

class CalibrateFromCapture : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto views = spg::test::board_views(vision::study_calibration());
    cv::VideoWriter w(video_, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                      30.0, {2560, 720}, {cv::VIDEOWRITER_PROP_QUALITY, 95});
    ASSERT_TRUE(w.isOpened());
    for (std::size_t i = 0; i < 12; ++i) {
      cv::Mat frame;
      cv::hconcat(views[i].cam1, views[i].cam2, frame);
      w.write(frame);
    }
    // Frame 13: the board is not in view (the operator moved it out).
    w.write(cv::Mat(720, 2560, CV_8UC3, cv::Scalar::all(120)));
    w.release();
    driver_ = std::make_unique<CameraOnlyDriver>(drivers::DriverParams{{"camera.device", video_}});
    ASSERT_TRUE(driver_->configure().ok);
    ASSERT_TRUE(driver_->activate().ok);
    StoredModel builtin;
    builtin.model = default_srt_m3064_model();
    storage_.seed_if_new(builtin, {});
    ctl_ = std::make_unique<Controller>(Settings{}, storage_, *driver_, nullptr);
  }
  static CalibrateCameraCommand capture(std::uint32_t views) {
    CalibrateCameraCommand c;
    c.source = CameraCaptureViews{views, 0};
    c.board = {9, 6, 10.0};
    return c;
  }

  spg::test::TempDir dir_{"spg-capture"};
  std::string video_ = (dir_ / "boards.avi").string();
  std::unique_ptr<CameraOnlyDriver> driver_;
  storage::Storage storage_{":memory:"};
  std::unique_ptr<Controller> ctl_;
};

}  // namespace

TEST_F(CalibrateFromCapture, CapturedViewsCalibrateAndAViewWithoutTheBoardIsReported) {
  EXPECT_FALSE(ctl_->active_calibration().has_value());  // no camera.calibration configured
  const StoredCalibration c = ctl_->calibrate_camera(capture(13), {}).calibration;
  const vision::StereoCalibration truth = vision::study_calibration();
  std::printf(
      "[figures] CalibrateCamera from 13 captured MJPG frames: RMS %.3f px, fx1 %.2f, "
      "baseline %.3f mm (truth %.1f, %.1f)\n",
      c.rms_px, c.k1[0], c.baseline_mm, truth.K1(0, 0), cv::norm(truth.T));
  EXPECT_EQ(c.source, "capture");
  EXPECT_NEAR(c.k1[0], truth.K1(0, 0), 0.005 * truth.K1(0, 0));
  EXPECT_NEAR(c.baseline_mm, cv::norm(truth.T), 0.005 * cv::norm(truth.T));
  ASSERT_EQ(c.views.size(), 13u);
  EXPECT_FALSE(c.views[12].used);
  EXPECT_EQ(c.views[12].reason, "BOARD_NOT_FOUND");
  ASSERT_TRUE(ctl_->active_calibration().has_value());
  EXPECT_DOUBLE_EQ(ctl_->active_calibration()->K1(0, 0), c.k1[0]);
}

TEST_F(CalibrateFromCapture, TheVideoEndingMidCaptureIsUnavailableAndStoresNothing) {
  try {
    ctl_->calibrate_camera(capture(20), {});
    ADD_FAILURE() << "calibrated past the end of the video";
  } catch (const Unavailable& e) {
    EXPECT_EQ(e.reason(), "CAMERA_LOST");
  }
  EXPECT_EQ(driver_->state(), drivers::DriverState::kError);
  EXPECT_EQ(storage_.calibration_count(), 0u);
  EXPECT_FALSE(ctl_->active_calibration().has_value());
}
