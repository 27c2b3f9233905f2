#include "spg/vision/deflection.hpp"

#include <cmath>

#include "spg/core/error.hpp"

namespace spg::vision {
namespace {

bool finite3(const cv::Vec3d& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

cv::Vec3d unit(const cv::Vec3d& v) { return v / cv::norm(v); }

}  // namespace

DeflectionEstimator::DeflectionEstimator(const FrameMeasurement& rest) : rest_(rest) {
  if (!rest.valid || !finite3(rest.left_tip_mm) || !finite3(rest.right_tip_mm) ||
      !finite3(rest.stereo_centre_mm))
    throw InvalidArgument("REST_FRAME_INVALID",
                          "the rest frame is not a valid measurement: " + rest.reason);
  centre_ = rest.stereo_centre_mm;
  const cv::Vec3d span = rest.right_tip_mm - rest.left_tip_mm;
  if (!(cv::norm(span) > 1e-6))
    throw InvalidArgument("REST_FRAME_INVALID", "the rest tips coincide");
  const cv::Vec3d u = unit(span);
  origin_ = 0.5 * (rest.left_tip_mm + rest.right_tip_mm);
  const cv::Vec3d view = unit(origin_ - centre_);
  const cv::Vec3d n = view - view.dot(u) * u;
  if (!(cv::norm(n) > 1e-6))
    throw InvalidArgument("REST_FRAME_INVALID", "the closing axis points at the cameras");
  normal_ = unit(n);
  left0_ = on_plane(rest.left_tip_mm);
  right0_ = on_plane(rest.right_tip_mm);
  axis_ = unit(right0_ - left0_);
}

cv::Vec3d DeflectionEstimator::on_plane(const cv::Vec3d& p) const {
  const cv::Vec3d ray = p - centre_;
  const double den = normal_.dot(ray);
  if (std::abs(den) < 1e-12) return p;
  return centre_ + (normal_.dot(origin_ - centre_) / den) * ray;
}

SideDeflection DeflectionEstimator::measure(const FrameMeasurement& f) const {
  if (!f.valid || !finite3(f.left_tip_mm) || !finite3(f.right_tip_mm))
    throw InvalidArgument("FRAME_INVALID", "the frame is not a valid measurement: " + f.reason);
  SideDeflection d;
  d.left_mm = (on_plane(f.left_tip_mm) - left0_).dot(axis_);
  d.right_mm = (right0_ - on_plane(f.right_tip_mm)).dot(axis_);
  d.tip_distance_mm = f.tip_distance_mm;
  d.symmetric_mm = 0.5 * (rest_.tip_distance_mm - f.tip_distance_mm);
  return d;
}

GapEstimate DeflectionEstimator::gaps(const FrameMeasurement& f) const {
  if (!f.valid || !f.has_object || !finite3(f.left_edge_mm) || !finite3(f.right_edge_mm))
    throw InvalidArgument("NO_OBJECT", "the frame has no object edges: " + f.object_reason);
  const cv::Vec3d el = on_plane(f.left_edge_mm), er = on_plane(f.right_edge_mm);
  GapEstimate g;
  g.left_gap_mm = (el - left0_).dot(axis_);
  g.right_gap_mm = (right0_ - er).dot(axis_);
  g.object_width_mm = (er - el).dot(axis_);
  g.rest_tip_distance_mm = rest_.tip_distance_mm;
  g.symmetric_gap_mm = 0.5 * (rest_.tip_distance_mm - f.object_width_mm);
  return g;
}

}  // namespace spg::vision
