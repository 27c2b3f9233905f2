#include "detection.hpp"

namespace spg::vision::detail {

TipMarkers detect_tip_markers(const cv::Mat&, const PipelineOptions&) {
  TipMarkers t;
  t.left.reason = t.right.reason = kTipNotFound;
  t.left.detail = t.right.detail = "detection not implemented yet";
  return t;
}

EdgePair find_edges(const cv::Mat&, const Pixel&, const Pixel&, double) {
  EdgePair e;
  e.detail = "not implemented yet";
  return e;
}

}  // namespace spg::vision::detail
