#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <opencv2/calib3d.hpp>

#include "spg/core/error.hpp"
#include "spg/sim/renderer.hpp"
#include "spg/vision/calibration.hpp"

using namespace spg::vision;
using namespace spg::sim;

namespace {

const BoardSpec kBoard{9, 6, 10.0};

/// Board pose: centre point and tilt (rad) about x then y, then roll about z.
StereoImages view(const StereoCalibration& cal, const cv::Vec3d& centre, double ax, double ay,
                  double az, uint64_t seed) {
  cv::Mat R;
  cv::Rodrigues(cv::Vec3d(ax, ay, az), R);
  const cv::Matx33d Rb(R);
  const cv::Vec3d ex(Rb(0, 0), Rb(1, 0), Rb(2, 0)), ey(Rb(0, 1), Rb(1, 1), Rb(2, 1));
  const cv::Vec3d origin = centre - 0.5 * (kBoard.inner_cols - 1) * kBoard.square_mm * ex -
                           0.5 * (kBoard.inner_rows - 1) * kBoard.square_mm * ey;
  RenderOptions o;
  o.noise_sigma = 3.0;
  o.blur_sigma = 0.7;
  return render_board(cal, kBoard, Rb, origin, o, seed);
}

std::vector<StereoImages> board_views(const StereoCalibration& cal) {
  std::vector<StereoImages> v;
  uint64_t seed = 1;
  const double t = 0.35;  // ~20 deg
  for (const cv::Vec3d& c : {cv::Vec3d(30, 0, 230), cv::Vec3d(0, -20, 260), cv::Vec3d(60, 20, 250),
                             cv::Vec3d(30, 25, 300), cv::Vec3d(20, -25, 210)})
    for (const cv::Vec3d& a : {cv::Vec3d(t, 0, 0.05), cv::Vec3d(-t, 0.1, -0.1),
                               cv::Vec3d(0.1, t, 0.2), cv::Vec3d(0, -t, 0)})
      v.push_back(view(cal, c, a[0], a[1], a[2], seed++));
  return v;
}

}  // namespace

TEST(CalibrateStereo, RecoversIntrinsicsAndBaselineFromRenderedBoards) {
  const StereoCalibration truth = study_calibration_distorted();
  std::vector<StereoImages> views = board_views(truth);
  // One pair where camera 2 saw no board (covered): reported as rejected, not used.
  views.push_back(view(truth, cv::Vec3d(30, 0, 230), 0, 0, 0, 99));
  views.back().cam2.setTo(cv::Scalar::all(90));
  const CalibrationReport r = calibrate_stereo(views, kBoard);
  const StereoCalibration& c = r.calibration;
  std::printf(
      "[figures] calibration from %zu rendered board pairs (%zu used, %zu rejected): "
      "overall RMS %.3f px, flagged %zu (threshold %.2f px)\n",
      views.size(), r.used_views.size(), r.rejected_views.size(), r.rms_px, r.flagged_views.size(),
      r.flag_rms_px);
  for (int cam = 1; cam <= 2; ++cam) {
    const cv::Matx33d& K = cam == 1 ? c.K1 : c.K2;
    const cv::Matx33d& Kt = cam == 1 ? truth.K1 : truth.K2;
    std::printf(
        "[figures]   camera %d: fx %.2f (truth %.2f) fy %.2f (%.2f) cx %.2f (%.2f) "
        "cy %.2f (%.2f) px\n",
        cam, K(0, 0), Kt(0, 0), K(1, 1), Kt(1, 1), K(0, 2), Kt(0, 2), K(1, 2), Kt(1, 2));
    EXPECT_NEAR(K(0, 0), Kt(0, 0), 3.0);
    EXPECT_NEAR(K(1, 1), Kt(1, 1), 3.0);
    EXPECT_NEAR(K(0, 2), Kt(0, 2), 2.0);
    EXPECT_NEAR(K(1, 2), Kt(1, 2), 2.0);
  }
  std::printf(
      "[figures]   baseline %.3f mm (truth %.3f), T (%.3f %.3f %.3f) truth (%.3f %.3f "
      "%.3f) mm\n",
      cv::norm(c.T), cv::norm(truth.T), c.T[0], c.T[1], c.T[2], truth.T[0], truth.T[1], truth.T[2]);
  EXPECT_NEAR(cv::norm(c.T), cv::norm(truth.T), 0.2);
  EXPECT_LT(cv::norm(c.T - truth.T), 0.5);
  EXPECT_LT(cv::norm(c.R - truth.R), 2e-3);
  EXPECT_NEAR(c.D1.at<double>(0), truth.D1.at<double>(0), 0.01);
  EXPECT_LT(r.rms_px, 0.5);
  ASSERT_EQ(r.rejected_views.size(), 1u);
  EXPECT_EQ(r.rejected_views[0], static_cast<int>(views.size()) - 1);
  EXPECT_EQ(r.used_views.size(), views.size() - 1);
  EXPECT_EQ(r.view_rms_px.size(), r.used_views.size());
  EXPECT_TRUE(r.flagged_views.empty());
  // What it computed is a usable calibration file.
  EXPECT_NO_THROW(calibration_from_string(calibration_to_string(c)));
}

TEST(CalibrateStereo, FlagsAViewWhoseImagesDisagree) {
  const StereoCalibration truth = study_calibration();
  std::vector<StereoImages> views = board_views(truth);
  // View 3: camera 2's image shows the board 4 mm further along x than camera 1's.
  views[3].cam2 = view(truth, cv::Vec3d(64, 25, 300), 0.1, 0.35, 0.2, 500).cam2;
  views[3].cam1 = view(truth, cv::Vec3d(60, 25, 300), 0.1, 0.35, 0.2, 501).cam1;
  const CalibrationReport r = calibrate_stereo(views, kBoard);
  std::printf(
      "[figures] disagreeing view: per-view RMS of view 3 %.3f px, median view ~%.3f px, "
      "flagged:",
      r.view_rms_px[3], r.view_rms_px[0]);
  for (int i : r.flagged_views) std::printf(" %d", i);
  std::printf("\n");
  ASSERT_FALSE(r.flagged_views.empty());
  EXPECT_EQ(r.flagged_views[0], 3);
}

TEST(CalibrateStereo, TooFewViewsAreRefused) {
  const StereoCalibration truth = study_calibration();
  std::vector<StereoImages> views = board_views(truth);
  views.resize(2);
  try {
    calibrate_stereo(views, kBoard);
    ADD_FAILURE() << "calibrated from 2 views";
  } catch (const spg::InvalidArgument& e) {
    EXPECT_EQ(e.reason(), "TOO_FEW_VIEWS");
  }
  EXPECT_THROW(calibrate_stereo(views, BoardSpec{6, 6, 10.0}), spg::InvalidArgument);
}

TEST(CalibrateStereo, ADownscaledSearchRefinedAtFullSizeRecoversTheSamePair) {
  const StereoCalibration truth = study_calibration_distorted();
  const std::vector<StereoImages> views = board_views(truth);
  BoardSearch search;
  search.search_max_side_px = 640;  // 1280x720 views searched at 640x360
  const CalibrationReport r = calibrate_stereo(views, kBoard, search);
  const StereoCalibration& c = r.calibration;
  std::printf(
      "[figures] downscaled search: %zu of %zu used, RMS %.3f px, fx %.2f (truth %.2f), "
      "baseline %.3f mm (truth %.3f)\n",
      r.used_views.size(), views.size(), r.rms_px, c.K1(0, 0), truth.K1(0, 0), cv::norm(c.T),
      cv::norm(truth.T));
  EXPECT_EQ(r.used_views.size(), views.size());
  EXPECT_NEAR(c.K1(0, 0), truth.K1(0, 0), 3.0);
  EXPECT_NEAR(c.K2(1, 1), truth.K2(1, 1), 3.0);
  EXPECT_NEAR(cv::norm(c.T), cv::norm(truth.T), 0.2);
  EXPECT_LT(r.rms_px, 0.5);  // sub-pixel corners at full size, as without downscaling
}

TEST(CalibrateStereo, AWrongBoardSizeStopsTheSearchAtTheViewThatDecides) {
  const StereoCalibration truth = study_calibration();
  std::vector<StereoImages> views = board_views(truth);
  views.resize(4);
  const BoardSpec wrong{8, 5, 10.0};  // the rendered board has 9x6 inner corners
  BoardSearch search;
  search.search_max_side_px = 640;
  search.max_missing_views = 1;
  auto t0 = std::chrono::steady_clock::now();
  try {
    calibrate_stereo(views, wrong, search);
    ADD_FAILURE() << "calibrated with the wrong board size";
  } catch (const spg::InvalidArgument& e) {
    EXPECT_EQ(e.reason(), "TOO_FEW_VIEWS");
    const std::string what = e.what();
    EXPECT_NE(what.find("view(s) 0, 1 "), std::string::npos) << what;
    EXPECT_NE(what.find("search stopped at view 1 of 4"), std::string::npos) << what;
  }
  // Two failed searches (printed, not asserted; one failed search at full size took 167 s on
  // the loaded 2-core machine, docs/hardware-camera.md).
  std::printf("[figures] two failed 8x5 searches in 1280x720 views at 640 px: %.2f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  search.max_missing_views = -1;
  search.give_up_after_missing_first = 1;
  try {
    calibrate_stereo(views, wrong, search);
    ADD_FAILURE() << "calibrated with the wrong board size";
  } catch (const spg::InvalidArgument& e) {
    EXPECT_EQ(e.reason(), "BOARD_NOT_FOUND");
    EXPECT_NE(std::string(e.what()).find("not found in any of the first 1 of 4 views"),
              std::string::npos)
        << e.what();
  }
}
