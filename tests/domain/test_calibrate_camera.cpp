// CalibrateCamera in the domain: rendered chessboard views of a known camera pair through the
// Controller (mock driver, in-memory storage): what it recovers, what it stores and activates,
// and the refusals that change nothing.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "domain_setup.hpp"
#include "spg/core/error.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/domain/controller.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/test/board_views.hpp"
#include "spg/test/temp_dir.hpp"
#include "spg/vision/calibration.hpp"

using namespace spg;
using namespace spg::domain;

namespace {

class CalibrateCameraTest : public ::testing::Test {
 protected:
  void SetUp() override {
    driver_ = test_setup::active_stepped_mock(drivers::MockConfig{});
    storage_ = test_setup::seeded_storage(false);
    settings_.calibration_dir = (dir_ / "calibrations").string();
    ctl_ = std::make_unique<Controller>(settings_, *storage_, *driver_, nullptr);
  }

  /// The truth: another pair than the mock's ideal one (same image size).
  static const vision::StereoCalibration& truth() {
    static const vision::StereoCalibration t = vision::study_calibration_distorted();
    return t;
  }
  static const std::vector<vision::StereoImages>& views() {
    static const std::vector<vision::StereoImages> v = spg::test::board_views(truth());
    return v;
  }
  /// A copy whose images can be changed (cv::Mat copies share their pixels).
  static std::vector<vision::StereoImages> copy_of_views() {
    std::vector<vision::StereoImages> out;
    for (const auto& v : views()) out.push_back({v.cam1.clone(), v.cam2.clone()});
    return out;
  }
  static CalibrateCameraCommand command(const std::vector<vision::StereoImages>& v) {
    CalibrateCameraCommand c;
    CalibrationImages images;
    for (std::size_t i = 0; i < v.size(); ++i)
      images.pairs.push_back({spg::test::png(v[i].cam1), spg::test::png(v[i].cam2),
                              "view" + std::to_string(i) + ".png"});
    c.source = std::move(images);
    c.board = {9, 6, 10.0};
    return c;
  }

  /// Everything CalibrateCamera may change.
  std::string snapshot() const {
    std::ostringstream os;
    os << storage_->calibration_count() << ";";
    if (auto a = storage_->active_calibration()) os << a->id;
    os << ";" << vision::calibration_to_string(*ctl_->active_calibration()) << ";";
    std::error_code ec;
    for (const auto& f : std::filesystem::directory_iterator(dir_ / "calibrations", ec))
      os << f.path().filename().string() << ",";
    return os.str();
  }

  /// Runs a command that must be refused; checks it changed nothing. Returns "REASON message".
  std::string refused(const CalibrateCameraCommand& c) {
    const std::string before = snapshot();
    std::string what = "accepted";
    try {
      ctl_->calibrate_camera(c, {});
    } catch (const Error& e) {
      what = e.reason() + " " + e.what();
    }
    EXPECT_EQ(snapshot(), before) << what;
    return what;
  }

  spg::test::TempDir dir_{"spg-calibrate"};
  Settings settings_;
  std::unique_ptr<drivers::MockDriver> driver_;
  std::unique_ptr<storage::Storage> storage_;
  std::unique_ptr<Controller> ctl_;
};

}  // namespace

TEST_F(CalibrateCameraTest, RecoversTheRenderersCameraPairStoresAndActivatesIt) {
  ASSERT_FALSE(storage_->active_calibration().has_value());
  const CalibrateCameraOutcome out = ctl_->calibrate_camera(command(views()), {});
  const StoredCalibration& c = out.calibration;
  const double fx1 = c.k1[0], fx2 = c.k2[0];
  const double baseline = cv::norm(truth().T);
  std::printf(
      "[figures] CalibrateCamera, 20 rendered views: RMS %.3f px; fx1 %.2f (truth %.2f, "
      "%.3f %%), fx2 %.2f (truth %.2f, %.3f %%), baseline %.3f mm (truth %.3f, %.3f %%)\n",
      c.rms_px, fx1, truth().K1(0, 0), 100 * std::abs(fx1 / truth().K1(0, 0) - 1), fx2,
      truth().K2(0, 0), 100 * std::abs(fx2 / truth().K2(0, 0) - 1), c.baseline_mm, baseline,
      100 * std::abs(c.baseline_mm / baseline - 1));
  EXPECT_NEAR(fx1, truth().K1(0, 0), 0.005 * truth().K1(0, 0));
  EXPECT_NEAR(c.k1[4], truth().K1(1, 1), 0.005 * truth().K1(1, 1));
  EXPECT_NEAR(fx2, truth().K2(0, 0), 0.005 * truth().K2(0, 0));
  EXPECT_NEAR(c.baseline_mm, baseline, 0.005 * baseline);
  EXPECT_LT(c.rms_px, 1.0);
  ASSERT_EQ(c.views.size(), 20u);
  for (const auto& v : c.views) {
    EXPECT_TRUE(v.used) << v.index;
    EXPECT_GT(v.rms_px, 0.0);
  }
  EXPECT_EQ(c.views[3].name, "view3.png");
  EXPECT_EQ(c.source, "images");
  EXPECT_TRUE(c.active);
  EXPECT_EQ(c.id, "calibration-1");

  // Stored and active; the file holds the same calibration.
  EXPECT_EQ(storage_->active_calibration()->id, c.id);
  const auto file = std::filesystem::path(c.file_path);
  EXPECT_EQ(file.parent_path(), dir_ / "calibrations");
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), c.calibration_yaml);
  const vision::StereoCalibration from_file = vision::calibration_from_string(text.str());
  EXPECT_DOUBLE_EQ(from_file.K1(0, 0), fx1);

  // The vision pipeline uses it now, and after a restart (a new Controller on the storage).
  EXPECT_DOUBLE_EQ(ctl_->active_calibration()->K1(0, 0), fx1);
  ctl_.reset();
  ctl_ = std::make_unique<Controller>(settings_, *storage_, *driver_, nullptr);
  EXPECT_DOUBLE_EQ(ctl_->active_calibration()->K1(0, 0), fx1);
  EXPECT_NE(ctl_->active_calibration()->K1(0, 0), driver_->calibration()->K1(0, 0));
  const auto ops = storage_->list_operations({1, ""}).items;
  ASSERT_EQ(ops.size(), 1u);
  EXPECT_EQ(ops[0].name + " " + ops[0].status_code + " " + ops[0].result_id,
            "CalibrateCamera OK calibration-1");
}

TEST_F(CalibrateCameraTest, ABadViewSetIsRefusedWithItsReasonAndChangesNothing) {
  std::vector<vision::StereoImages> few(views().begin(), views().begin() + 5);
  EXPECT_EQ(refused(command(few)).rfind("TOO_FEW_VIEWS", 0), 0u);

  std::vector<vision::StereoImages> covered = copy_of_views();
  covered[4].cam2.setTo(cv::Scalar::all(90));  // camera 2 saw no board
  const std::string no_board = refused(command(covered));
  EXPECT_EQ(no_board.rfind("BOARD_NOT_FOUND", 0), 0u) << no_board;
  EXPECT_NE(no_board.find("view(s) 4 "), std::string::npos) << no_board;

  CalibrateCameraCommand strict = command(views());
  strict.max_rms_px = 0.01;
  EXPECT_EQ(refused(strict).rfind("RMS_TOO_HIGH", 0), 0u);

  CalibrateCameraCommand broken = command(views());
  std::get<CalibrationImages>(broken.source).pairs[2].cam2 = "not an image";
  const std::string unreadable = refused(broken);
  EXPECT_EQ(unreadable.rfind("IMAGE_UNREADABLE", 0), 0u) << unreadable;
  EXPECT_NE(unreadable.find("pair 2"), std::string::npos) << unreadable;

  std::vector<vision::StereoImages> small = copy_of_views();
  for (auto& v : small) {
    cv::resize(v.cam1, v.cam1, {640, 360});
    cv::resize(v.cam2, v.cam2, {640, 360});
  }
  EXPECT_EQ(refused(command(small)).rfind("IMAGE_SIZE_MISMATCH", 0), 0u);

  CalibrateCameraCommand square = command(views());
  square.board = {6, 6, 10.0};
  EXPECT_EQ(refused(square).rfind("BOARD_INVALID", 0), 0u);
  EXPECT_EQ(storage_->calibration_count(), 0u);
}

TEST_F(CalibrateCameraTest, ViewsWithoutTheBoardCanBeLeftOutAndAreReported) {
  std::vector<vision::StereoImages> covered = copy_of_views();
  covered[4].cam2.setTo(cv::Scalar::all(90));
  CalibrateCameraCommand c = command(covered);
  c.skip_views_without_board = true;
  const StoredCalibration out = ctl_->calibrate_camera(c, {}).calibration;
  ASSERT_EQ(out.views.size(), 20u);
  EXPECT_FALSE(out.views[4].used);
  EXPECT_EQ(out.views[4].reason, "BOARD_NOT_FOUND");
  EXPECT_TRUE(out.views[5].used);
  EXPECT_EQ(storage_->calibration_count(), 1u);
}

TEST_F(CalibrateCameraTest, AWrongBoardSizeIsRefusedAtTheFirstViewItRulesOutAndChangesNothing) {
  // The rendered board has 9x6 inner corners; the request says 8x5. Each failed search costs
  // cv::findChessboardCorners its whole threshold / dilation sweep, so the search stops at the
  // first view that decides the refusal (the time is printed, not asserted).
  CalibrateCameraCommand wrong = command(views());
  wrong.board = {8, 5, 10.0};
  auto t0 = std::chrono::steady_clock::now();
  const std::string strict = refused(wrong);
  const double strict_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(strict.rfind("BOARD_NOT_FOUND", 0), 0u) << strict;
  EXPECT_NE(strict.find("8x5 board was not found in both images of view(s) 0 "), std::string::npos)
      << strict;
  EXPECT_NE(strict.find("search stopped at view 0 of 20"), std::string::npos) << strict;

  // Leaving views without the board out: none of the first 3 views has it, it gives up there.
  wrong.skip_views_without_board = true;
  t0 = std::chrono::steady_clock::now();
  const std::string lenient = refused(wrong);
  const double lenient_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(lenient.rfind("BOARD_NOT_FOUND", 0), 0u) << lenient;
  EXPECT_NE(lenient.find("not found in any of the first 3 of 20 views"), std::string::npos)
      << lenient;
  std::printf(
      "[ figure ] wrong board size, 20 pairs of 1280x720: refused in %.2f s (strict), "
      "%.2f s (skip_views_without_board)\n",
      strict_s, lenient_s);
  EXPECT_EQ(storage_->calibration_count(), 0u);
}

TEST_F(CalibrateCameraTest, CapturingFromACameraWithoutImagesIsAFailedPrecondition) {
  // The mock's camera gives observations only: no images to calibrate from.
  CalibrateCameraCommand c;
  c.source = CameraCaptureViews{12, 0};
  c.board = {9, 6, 10.0};
  try {
    ctl_->calibrate_camera(c, {});
    ADD_FAILURE() << "calibrated from a camera without images";
  } catch (const FailedPrecondition& e) {
    EXPECT_EQ(e.reason(), "NO_CAMERA_IMAGES");
  }
  EXPECT_EQ(storage_->calibration_count(), 0u);
}

// docs/api.md, "Limits": an uploaded image is bounded in pixels by its header, before it is
// decoded. Blank images compress to almost nothing, so a few kilobytes declare tens of
// megapixels: the bound must not depend on the request's size in bytes.
TEST_F(CalibrateCameraTest, ImagesBeyondThePixelBoundsAreRefusedFromTheirHeadersAndChangeNothing) {
  const auto blank = [](int w, int h) {
    return spg::test::png(cv::Mat(h, w, CV_8UC1, cv::Scalar(128)));
  };
  const auto pairs_of = [](const std::string& image, std::size_t n) {
    CalibrateCameraCommand c;
    CalibrationImages images;
    for (std::size_t i = 0; i < n; ++i) images.pairs.push_back({image, image, "blank"});
    c.source = std::move(images);
    c.board = {9, 6, 10.0};
    c.min_views = 3;
    return c;
  };
  // One image: 5792 x 5792 = 33,547,264 pixels is within 2^25 = 33,554,432; 5793 x 5793 =
  // 33,558,849 is beyond. Within, the images are decoded and the request fails later (one view).
  const std::string at = blank(5792, 5792), above = blank(5793, 5793);
  std::printf("[figures] a blank 5793 x 5793 PNG is %zu bytes\n", above.size());
  EXPECT_EQ(refused(pairs_of(at, 1)).rfind("TOO_FEW_VIEWS", 0), 0u);
  const std::string one = refused(pairs_of(above, 1));
  EXPECT_EQ(one.rfind("IMAGE_TOO_LARGE", 0), 0u) << one;
  EXPECT_NE(one.find("pair 0: the camera 1 image is 5793x5793 pixels"), std::string::npos) << one;
  // A side: 16384 within, 16385 beyond.
  EXPECT_EQ(refused(pairs_of(blank(16384, 2), 1)).rfind("TOO_FEW_VIEWS", 0), 0u);
  const std::string wide = refused(pairs_of(blank(2, 16385), 1));
  EXPECT_EQ(wide.rfind("IMAGE_TOO_LARGE", 0), 0u) << wide;

  // The request: 8 pairs of 5792 x 5792 are 536,756,224 pixels, within 2^29 = 536,870,912:
  // past the bound, they reach the decoder (pair 0's first image is cut after its header, so
  // nothing more is decoded). A 9th pair goes beyond (18 x 33,547,264 = 603,850,752 pixels):
  // refused naming pair 8, with nothing decoded.
  auto eight = pairs_of(at, 8);
  std::get<CalibrationImages>(eight.source).pairs[0].cam1 = at.substr(0, 100);
  const std::string within = refused(eight);
  EXPECT_EQ(within.rfind("IMAGE_UNREADABLE", 0), 0u) << within;
  EXPECT_NE(within.find("pair 0: the camera 1 image is not an image file OpenCV can decode"),
            std::string::npos)
      << within;
  const std::string nine = refused(pairs_of(at, 9));
  EXPECT_EQ(nine.rfind("IMAGE_TOO_LARGE", 0), 0u) << nine;
  EXPECT_NE(nine.find("the images up to pair 8 have 603850752 pixels"), std::string::npos) << nine;

  // A format without a readable size in its header is not decoded at all.
  const std::string gif = std::string("GIF89a") + std::string(64, '\0');
  const std::string unknown = refused(pairs_of(gif, 3));
  EXPECT_EQ(unknown.rfind("IMAGE_UNREADABLE", 0), 0u) << unknown;
  EXPECT_EQ(storage_->calibration_count(), 0u);
}
