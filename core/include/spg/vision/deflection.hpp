#pragma once
// Per-side tip deflection relative to a rest frame, robust to the stereo depth noise.
//
// A triangulated point's error lies mostly along the ray from the stereo centre (the midpoint of
// the camera centres): ~0.6 mm per px of disparity at 190 mm, against ~0.13 mm sideways. The
// estimator therefore moves every point along that ray onto the closing plane - the plane through
// the rest tips' midpoint that contains the closing axis (rest left -> rest right tip) and faces
// the cameras - and measures displacements along the closing axis there. The depth error then
// drops out, and rest and current frames share the same plane (same lateral scale).
#include "spg/vision/pipeline.hpp"

namespace spg::vision {

struct SideDeflection {
  double left_mm = kNaN;       ///< left tip's displacement toward the object (toward the right tip)
  double right_mm = kNaN;      ///< right tip's displacement toward the object
  double symmetric_mm = kNaN;  ///< the study's rule: (rest distance - distance) / 2, 3D distances
  double tip_distance_mm = kNaN;
};

struct GapEstimate {
  double left_gap_mm = kNaN;  ///< rest left tip to the object's left edge, along the closing axis
  double right_gap_mm = kNaN;
  double object_width_mm = kNaN;  ///< between the edges, along the closing axis on the plane
  double rest_tip_distance_mm = kNaN;
  double symmetric_gap_mm = kNaN;  ///< the study's rule (rest distance - width) / 2
};

class DeflectionEstimator {
 public:
  /// Throws InvalidArgument (REST_FRAME_INVALID) when `rest` is not a valid measurement.
  explicit DeflectionEstimator(const FrameMeasurement& rest);
  /// Throws InvalidArgument (FRAME_INVALID) for an invalid frame.
  SideDeflection measure(const FrameMeasurement& frame) const;
  /// Gaps from this estimator's rest tips and the object edges of `frame_with_object` (usually
  /// the rest frame itself). Throws InvalidArgument (NO_OBJECT) when it has no edges.
  GapEstimate gaps(const FrameMeasurement& frame_with_object) const;

  /// The point where the ray from the stereo centre through p meets the closing plane.
  cv::Vec3d on_plane(const cv::Vec3d& p) const;
  const cv::Vec3d& closing_axis() const { return axis_; }

 private:
  FrameMeasurement rest_;
  cv::Vec3d centre_;          ///< stereo centre
  cv::Vec3d axis_;            ///< unit, rest left -> rest right
  cv::Vec3d origin_;          ///< rest midpoint (on the plane)
  cv::Vec3d normal_;          ///< unit plane normal
  cv::Vec3d left0_, right0_;  ///< rest tips on the plane
};

}  // namespace spg::vision
