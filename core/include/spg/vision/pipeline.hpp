#pragma once
// One stereo frame -> 3D tips and object edges, with per-correspondence checks. Accepts raw images
// (marker detection, sub-pixel corner refinement, edge search) or already-extracted pixels; both
// paths give the same FrameMeasurement. A frame that fails a check is rejected with a stable reason
// (valid = false) and the numbers in `detail`; it never carries a wrong number.
#include <limits>
#include <memory>
#include <string>

#include "spg/vision/markers.hpp"
#include "spg/vision/types.hpp"

namespace spg::vision {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Rejection reasons (FrameMeasurement::reason).
inline constexpr const char* kTipNotFound = "TIP_NOT_FOUND";
inline constexpr const char* kTipAmbiguous = "TIP_AMBIGUOUS";
inline constexpr const char* kTipOccluded = "TIP_OCCLUDED";
inline constexpr const char* kEpipolarError = "EPIPOLAR_ERROR";
inline constexpr const char* kReprojectionError = "REPROJECTION_ERROR";
inline constexpr const char* kEdgeNotFound = "EDGE_NOT_FOUND";
inline constexpr const char* kBadImage = "BAD_IMAGE";
inline constexpr const char* kBehindCamera = "BEHIND_CAMERA";

struct PipelineOptions {
  TipMarker left_marker = default_left_marker();
  TipMarker right_marker = default_right_marker();
  /// Max symmetric epipolar distance of one correspondence (px, undistorted). Detected tips reach
  /// ~0.05 px; hand-picked pixels a few px. Over it: EPIPOLAR_ERROR.
  double max_epipolar_error_px = 2.0;
  /// Max distance between an observed pixel and the reprojected triangulated point (px).
  double max_reprojection_error_px = 2.0;
  /// Detect markers in an image downscaled by this factor (1 = full resolution), then refine the
  /// corners at full resolution.
  int detection_downscale = 2;
  /// A detected marker whose opposite sides differ by more than this ratio is partly covered.
  double max_side_ratio = 1.15;
  /// Each marker's four corners are triangulated: a side whose 3D length differs from
  /// TipMarker::size_mm by more than this fraction means a partly covered (or wrong) marker.
  double max_marker_size_error = 0.04;
  /// Image path: search each camera's markers first in a region around where the previous frame
  /// found them (then the full frame when they are not both found there); the cameras are
  /// searched in parallel. The refinement is the same, so are the tips (bench_vision checks).
  bool track_markers = true;
  bool find_edges = true;         ///< image path: search the object's edges between the tips
  double min_edge_contrast = 20;  ///< colour distance object vs background (grey levels)
};

/// Everything in mm in the camera-1 frame; NaN where absent.
struct FrameMeasurement {
  bool valid = false;
  std::string reason;  ///< empty when valid, else one of the k* reasons above
  std::string detail;  ///< human detail with the numbers
  cv::Vec3d left_tip_mm{kNaN, kNaN, kNaN};
  cv::Vec3d right_tip_mm{kNaN, kNaN, kNaN};
  double tip_distance_mm = kNaN;
  /// Left, right tip (image path: of the marker centres that the tips are derived from).
  double epipolar_error_px[2] = {kNaN, kNaN};
  double reprojection_error_px[2] = {kNaN, kNaN};  ///< left, right tip
  bool has_object = false;
  /// Why the object's edges are absent on a valid frame (tips still usable): empty when found
  /// or not searched, else EDGE_NOT_FOUND / EPIPOLAR_ERROR / REPROJECTION_ERROR / BEHIND_CAMERA.
  std::string object_reason;
  std::string object_detail;
  cv::Vec3d left_edge_mm{kNaN, kNaN, kNaN};
  cv::Vec3d right_edge_mm{kNaN, kNaN, kNaN};
  double object_width_mm = kNaN;
  double edge_epipolar_error_px[2] = {kNaN, kNaN};
  double edge_reprojection_error_px[2] = {kNaN, kNaN};
  /// Midpoint of the two camera centres (camera-1 frame): the direction of depth uncertainty.
  cv::Vec3d stereo_centre_mm{kNaN, kNaN, kNaN};
  StereoObservation observation;  ///< the (undistorted) pixels used: tips, and edges if found
};

class StereoPipeline {
 public:
  /// Throws InvalidArgument when the calibration or options are unusable.
  explicit StereoPipeline(StereoCalibration calibration, PipelineOptions options = {});
  FrameMeasurement measure(const StereoObservation& observation) const;
  FrameMeasurement measure(const StereoImages& images) const;
  const StereoCalibration& calibration() const { return cal_; }
  const PipelineOptions& options() const { return opt_; }

 private:
  struct Tracker;  ///< the previous frame's markers per camera (track_markers), thread-safe
  StereoCalibration cal_;
  PipelineOptions opt_;
  std::shared_ptr<Tracker> tracker_;
  cv::Matx33d F_;  ///< fundamental matrix, undistorted pixels: x2^T F x1 = 0
};

}  // namespace spg::vision
