#pragma once
// Internal: undistortion, projection and checked two-view triangulation.
#include <opencv2/core.hpp>

#include "spg/vision/types.hpp"

namespace spg::vision::detail {

bool has_distortion(const cv::Mat& D);
/// Fundamental matrix for undistorted pixels: x2^T F x1 = 0.
cv::Matx33d fundamental(const StereoCalibration& cal);
/// Camera `cam` (1 or 2) pixel -> undistorted pixel (same K).
Pixel undistort(const StereoCalibration& cal, int cam, const Pixel& p);
/// 3D point (camera-1 frame) -> ideal (undistorted) pixel in camera `cam`.
Pixel project_ideal(const StereoCalibration& cal, int cam, const cv::Vec3d& X);
/// 3D point -> actual (distorted) pixel in camera `cam`.
Pixel project_distorted(const StereoCalibration& cal, int cam, const cv::Vec3d& X);
cv::Vec3d camera2_centre(const StereoCalibration& cal);

struct Triangulated {
  cv::Vec3d X{0, 0, 0};
  double epipolar_px = 0;      ///< symmetric point-to-epipolar-line distance, mean of both views
  double reprojection_px = 0;  ///< max over both views of |observed - reprojected|
  bool in_front = false;       ///< positive depth in both cameras
};

/// Undistorted pixels in, optimal correction (cv::correctMatches) then DLT triangulation.
Triangulated triangulate(const StereoCalibration& cal, const cv::Matx33d& F,
                         const Correspondence& c);

/// The same for n correspondences in one call of each OpenCV function (they treat every point
/// on its own, so out[i] is triangulate(cal, F, c[i]); one call saves their per-call set-up).
void triangulate(const StereoCalibration& cal, const cv::Matx33d& F, const Correspondence* c, int n,
                 Triangulated* out);

}  // namespace spg::vision::detail
