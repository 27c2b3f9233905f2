#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "spg/core/error.hpp"
#include "spg/sim/renderer.hpp"

using namespace spg::vision;
using namespace spg::sim;

TEST(Renderer, BandEdgeCarriesExactAreaCoverage) {
  const StereoCalibration cal = study_calibration();
  Scene s = study_scene(0.0);
  const RenderedFrame f = render_stereo(cal, s);
  ASSERT_EQ(f.images.cam1.type(), CV_8UC3);
  ASSERT_EQ(f.images.cam1.cols, 1280);
  ASSERT_EQ(f.images.cam2.rows, 720);
  // Hand geometry: the band's left edge x = -10.5 mm at z = 190 mm -> u = 639.5 - 1000*10.5/190.
  const double ue = 639.5 - 1000.0 * 10.5 / 190.0;
  const int col = static_cast<int>(std::floor(ue + 0.5));  // the pixel the edge crosses
  const double cover = col + 0.5 - ue;                     // object share of that pixel
  const int row = 400;                                     // inside the band, below the tips
  for (int ch = 0; ch < 3; ++ch) {
    const double bg = s.background_bgr[ch], ob = s.object.colour_bgr[ch];
    EXPECT_EQ(f.images.cam1.at<cv::Vec3b>(row, col - 1)[ch], s.background_bgr[ch]);
    EXPECT_EQ(f.images.cam1.at<cv::Vec3b>(row, col + 1)[ch], s.object.colour_bgr[ch]);
    EXPECT_NEAR(f.images.cam1.at<cv::Vec3b>(row, col)[ch], bg + cover * (ob - bg), 0.51);
  }
  // Camera 2 sees it shifted by the disparity f * b / z = 1000 * 60 / 190 px.
  const double ue2 = ue - 1000.0 * 60.0 / 190.0;
  const int col2 = static_cast<int>(std::floor(ue2 + 0.5));
  const double cover2 = col2 + 0.5 - ue2;
  EXPECT_NEAR(f.images.cam2.at<cv::Vec3b>(row, col2)[2],
              s.background_bgr[2] + cover2 * (s.object.colour_bgr[2] - s.background_bgr[2]), 0.51);
}

TEST(Renderer, MarkersDecodeWhereTheGeometrySaysTheyAre) {
  const StereoCalibration cal = study_calibration();
  const Scene s = study_scene(2.0);
  const RenderedFrame f = render_stereo(cal, s);
  const cv::Ptr<cv::aruco::DetectorParameters> p = cv::aruco::DetectorParameters::create();
  p->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::Mat grey;
  cv::cvtColor(f.images.cam1, grey, cv::COLOR_BGR2GRAY);
  cv::aruco::detectMarkers(grey, cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50),
                           corners, ids, p);
  ASSERT_EQ(ids.size(), 2u);
  for (size_t k = 0; k < ids.size(); ++k) {
    const Tip& t = ids[k] == 0 ? s.left : s.right;
    ASSERT_EQ(t.marker.id, ids[k]);
    const cv::Vec3d c = t.position_mm + t.marker.offset_mm;
    const double h = t.marker.size_mm / 2;
    // ArUco order: top-left, top-right, bottom-right, bottom-left (outer corners of the border).
    const cv::Vec3d truth[4] = {c + cv::Vec3d(-h, -h, 0), c + cv::Vec3d(h, -h, 0),
                                c + cv::Vec3d(h, h, 0), c + cv::Vec3d(-h, h, 0)};
    for (int i = 0; i < 4; ++i) {
      const double u = 639.5 + 1000.0 * truth[i][0] / truth[i][2];
      const double v = 359.5 + 1000.0 * truth[i][1] / truth[i][2];
      // Pixel-corner convention: the outer corner lies half a pixel outside the last dark pixel
      // centre; OpenCV's sub-pixel corner is within a fraction of a pixel of it.
      EXPECT_NEAR(corners[k][i].x, u, 0.6) << "id " << ids[k] << " corner " << i;
      EXPECT_NEAR(corners[k][i].y, v, 0.6) << "id " << ids[k] << " corner " << i;
    }
  }
}

TEST(Renderer, ProjectSceneMatchesTheGroundTruth) {
  const StereoCalibration cal = study_calibration();
  const Scene s = study_scene(1.0);
  const RenderedFrame f = render_stereo(cal, s);
  const StereoObservation o = project_scene(cal, s);
  EXPECT_TRUE(o.has_edges);
  EXPECT_TRUE(o.undistorted);
  EXPECT_NEAR(o.left_tip.cam1.u, 639.5 + 1000.0 * (-11.0) / 190.0, 1e-9);
  EXPECT_NEAR(o.left_tip.cam2.u, 639.5 + 1000.0 * (-71.0) / 190.0, 1e-9);
  EXPECT_NEAR(o.right_edge.cam1.u, 639.5 + 1000.0 * 10.5 / 190.0, 1e-9);
  EXPECT_DOUBLE_EQ(f.truth.observation.left_tip.cam1.u, o.left_tip.cam1.u);
  EXPECT_DOUBLE_EQ(f.truth.object_width_mm, 21.0);
  EXPECT_LT(cv::norm(f.truth.left_edge_mm - cv::Vec3d(-10.5, 0, 190)), 1e-12);
  EXPECT_FALSE(f.truth.tip_occluded[0]);
  EXPECT_FALSE(project_scene(study_calibration_distorted(), s).undistorted);
}

TEST(Renderer, NoiseIsSeededAndOcclusionIsFlagged) {
  const StereoCalibration cal = study_calibration();
  RenderOptions o;
  o.noise_sigma = 5;
  o.blur_sigma = 0.8;
  const Scene s = study_scene(4.0);
  const RenderedFrame a = render_stereo(cal, s, o, 7), b = render_stereo(cal, s, o, 7);
  const RenderedFrame c = render_stereo(cal, s, o, 8);
  EXPECT_EQ(cv::norm(a.images.cam1, b.images.cam1, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.images.cam1, c.images.cam1, cv::NORM_INF), 0.0);
  o.occlude_beyond_mm = 2.0;  // tip 4 mm in, the object edge at 1.5 mm: 2.5 mm penetration
  const RenderedFrame occ = render_stereo(cal, s, o, 7);
  EXPECT_TRUE(occ.truth.tip_occluded[0]);
  EXPECT_TRUE(occ.truth.tip_occluded[1]);
  EXPECT_GT(cv::norm(occ.images.cam1, a.images.cam1, cv::NORM_L1), 0.0);
}

TEST(Renderer, BadScenesAreRefused) {
  Scene s = study_scene(0.0);
  s.left.position_mm[2] = -5;
  EXPECT_THROW(render_stereo(study_calibration(), s), spg::InvalidArgument);
  s = study_scene(0.0);
  s.object.width_mm = NAN;
  EXPECT_THROW(project_scene(study_calibration(), s), spg::InvalidArgument);
  RenderOptions o;
  o.noise_sigma = -1;
  EXPECT_THROW(render_stereo(study_calibration(), study_scene(0.0), o), spg::InvalidArgument);
}
