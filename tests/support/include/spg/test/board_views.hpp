#pragma once
// Rendered chessboard views of a known camera pair (drivers/sim's render_board), for the camera
// calibration tests. Header-only: link spg::sim where it is used.
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "spg/sim/renderer.hpp"

namespace spg::test {

inline const vision::BoardSpec kTestBoard{9, 6, 10.0};

/// One view: the board centred at `centre` (mm, camera-1 frame), rotated by the Rodrigues vector.
inline vision::StereoImages board_view(const vision::StereoCalibration& cal,
                                       const cv::Vec3d& centre, const cv::Vec3d& rotation,
                                       std::uint64_t seed) {
  cv::Mat R;
  cv::Rodrigues(rotation, R);
  const cv::Matx33d Rb(R);
  const cv::Vec3d ex(Rb(0, 0), Rb(1, 0), Rb(2, 0)), ey(Rb(0, 1), Rb(1, 1), Rb(2, 1));
  const vision::BoardSpec& b = kTestBoard;
  const cv::Vec3d origin = centre - 0.5 * (b.inner_cols - 1) * b.square_mm * ex -
                           0.5 * (b.inner_rows - 1) * b.square_mm * ey;
  sim::RenderOptions o;
  o.noise_sigma = 2.0;
  o.blur_sigma = 0.7;
  return sim::render_board(cal, b, Rb, origin, o, seed);
}

/// 20 views: five positions at 210..300 mm, four tilts of ~20 degrees each.
inline std::vector<vision::StereoImages> board_views(const vision::StereoCalibration& cal) {
  std::vector<vision::StereoImages> v;
  std::uint64_t seed = 1;
  const double t = 0.35;
  for (const cv::Vec3d& c : {cv::Vec3d(30, 0, 230), cv::Vec3d(0, -20, 260), cv::Vec3d(60, 20, 250),
                             cv::Vec3d(30, 25, 300), cv::Vec3d(20, -25, 210)})
    for (const cv::Vec3d& a : {cv::Vec3d(t, 0, 0.05), cv::Vec3d(-t, 0.1, -0.1),
                               cv::Vec3d(0.1, t, 0.2), cv::Vec3d(0, -t, 0)})
      v.push_back(board_view(cal, c, a, seed++));
  return v;
}

inline std::string png(const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  cv::imencode(".png", image, bytes);
  return std::string(bytes.begin(), bytes.end());
}

inline std::string jpeg(const cv::Mat& image, int quality = 95) {
  std::vector<unsigned char> bytes;
  cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, quality});
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace spg::test
