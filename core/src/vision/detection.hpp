#pragma once
// Internal: tip-marker detection and object-edge search on one view.
#include <opencv2/core.hpp>
#include <string>

#include "spg/vision/pipeline.hpp"

namespace spg::vision::detail {

struct MarkerFound {
  bool found = false;
  std::string reason;  ///< TIP_NOT_FOUND / TIP_AMBIGUOUS / TIP_OCCLUDED when !found
  std::string detail;
  cv::Point2d corners[4];  ///< refined outer corners, full resolution
  cv::Point2d centre;      ///< intersection of the diagonals (projective centre of the square)
};

struct TipMarkers {
  MarkerFound left, right;
};

/// Detect both tip markers in a grey 8-bit image (detection at opt.detection_downscale, corners
/// refined at full resolution by fitting lines to the marker's outer edges).
TipMarkers detect_tip_markers(const cv::Mat& grey, const PipelineOptions& opt);

/// The same search in a region around each marker's `previous` corners (both found), with the
/// same refinement: true when both markers were found there exactly once and refined. False
/// (out unspecified) means: search the full frame. `image` is 8-bit grey or BGR: only the
/// regions are converted to grey.
bool detect_tip_markers_near(const cv::Mat& image, const PipelineOptions& opt,
                             const TipMarkers& previous, TipMarkers* out);

struct EdgePair {
  bool found = false;
  std::string detail;
  Pixel left, right;  ///< on the search line, pixel coordinates of the image searched
};

/// Search the object's two outer edges between tip pixels a (left) and b (right) on `bgr` (8-bit
/// BGR, or grey: read as its conversion to BGR would be): colour
/// profile along the line (extended outward by `margin` of the tip distance), background colour
/// from the outer ends, object colour from the middle, sub-pixel crossings of the half level.
EdgePair find_edges(const cv::Mat& bgr, const Pixel& a, const Pixel& b, double min_contrast);

/// Edge crossing on a horizontal-ish search line through `through` with direction `dir` (unit),
/// within [lo, hi] of the line parameter, given background and object colours.
bool find_crossing(const cv::Mat& bgr, const cv::Point2d& through, const cv::Point2d& dir,
                   double from, double to, const cv::Vec3d& bg, const cv::Vec3d& obj, double* t);

}  // namespace spg::vision::detail
