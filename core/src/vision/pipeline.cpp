#include "spg/vision/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <tuple>

#include "detection.hpp"
#include "spg/core/error.hpp"
#include "spg/vision/calibration.hpp"
#include "triangulation.hpp"
#include "worker.hpp"

namespace spg::vision {
namespace {

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

FrameMeasurement rejected(FrameMeasurement m, const std::string& reason,
                          const std::string& detail) {
  m.valid = false;
  m.reason = reason;
  m.detail = detail;
  return m;
}

/// Checks one triangulated correspondence; returns an empty reason when it passes.
std::string check(const detail::Triangulated& t, const PipelineOptions& o, const std::string& what,
                  std::string* detail_out) {
  if (!(t.epipolar_px <= o.max_epipolar_error_px)) {
    *detail_out =
        what + fmt(": epipolar error %.3f px > %.3f px", t.epipolar_px, o.max_epipolar_error_px);
    return kEpipolarError;
  }
  if (!t.in_front) {
    *detail_out = what + ": triangulated point is not in front of both cameras";
    return kBehindCamera;
  }
  if (!(t.reprojection_px <= o.max_reprojection_error_px)) {
    *detail_out = what + fmt(": reprojection error %.3f px > %.3f px", t.reprojection_px,
                             o.max_reprojection_error_px);
    return kReprojectionError;
  }
  return {};
}

bool finite_pixel(const Pixel& p) { return std::isfinite(p.u) && std::isfinite(p.v); }
bool finite_corr(const Correspondence& c) { return finite_pixel(c.cam1) && finite_pixel(c.cam2); }

Correspondence undistorted(const StereoCalibration& cal, const Correspondence& c) {
  return {detail::undistort(cal, 1, c.cam1), detail::undistort(cal, 2, c.cam2)};
}

/// Triangulates and checks a valid frame's object edges (finite, undistorted pixels) into m:
/// their errors, then has_object and the edges, or object_reason and object_detail.
void add_edges(const StereoCalibration& cal, const cv::Matx33d& F, const PipelineOptions& o,
               const Correspondence& left, const Correspondence& right, FrameMeasurement* m) {
  const Correspondence c[2] = {left, right};
  detail::Triangulated t[2];
  detail::triangulate(cal, F, c, 2, t);
  for (int i = 0; i < 2; ++i) {
    m->edge_epipolar_error_px[i] = t[i].epipolar_px;
    m->edge_reprojection_error_px[i] = t[i].reprojection_px;
  }
  std::string d;
  std::string why = check(t[0], o, "left edge", &d);
  if (why.empty()) why = check(t[1], o, "right edge", &d);
  if (!why.empty()) {
    m->object_reason = why;
    m->object_detail = d;
    return;
  }
  m->has_object = true;
  m->left_edge_mm = t[0].X;
  m->right_edge_mm = t[1].X;
  m->object_width_mm = cv::norm(t[1].X - t[0].X);
}

}  // namespace

struct StereoPipeline::Tracker {
  std::mutex mutex;
  detail::TipMarkers last[2];  ///< found = false: no hint
  detail::Worker worker;       ///< searches camera 2 (busy: another frame's; then both here)
};

StereoPipeline::StereoPipeline(StereoCalibration calibration, PipelineOptions options)
    : cal_(std::move(calibration)),
      opt_(std::move(options)),
      tracker_(std::make_shared<Tracker>()) {
  validate_calibration(cal_);
  if (!(opt_.max_epipolar_error_px > 0) || !(opt_.max_reprojection_error_px > 0))
    throw InvalidArgument("PIPELINE_OPTIONS_INVALID", "thresholds must be positive");
  if (opt_.detection_downscale < 1 || opt_.detection_downscale > 8)
    throw InvalidArgument("PIPELINE_OPTIONS_INVALID", "detection_downscale must be 1..8");
  if (opt_.left_marker.id == opt_.right_marker.id || opt_.left_marker.id < 0 ||
      opt_.right_marker.id < 0 || opt_.left_marker.id >= 50 || opt_.right_marker.id >= 50)
    throw InvalidArgument("PIPELINE_OPTIONS_INVALID", "marker ids must differ and be in 0..49");
  F_ = detail::fundamental(cal_);
}

FrameMeasurement StereoPipeline::measure(const StereoObservation& obs) const {
  FrameMeasurement m;
  m.stereo_centre_mm = 0.5 * detail::camera2_centre(cal_);
  if (!finite_corr(obs.left_tip) || !finite_corr(obs.right_tip))
    return rejected(m, kTipNotFound, "a tip pixel is not finite");
  StereoObservation u = obs;
  if (!obs.undistorted) {
    u.left_tip = undistorted(cal_, obs.left_tip);
    u.right_tip = undistorted(cal_, obs.right_tip);
    if (obs.has_edges) {
      u.left_edge = undistorted(cal_, obs.left_edge);
      u.right_edge = undistorted(cal_, obs.right_edge);
    }
    u.undistorted = true;
  }
  m.observation = u;
  m.observation.has_edges = false;

  const Correspondence tips[2] = {u.left_tip, u.right_tip};
  detail::Triangulated t[2];
  detail::triangulate(cal_, F_, tips, 2, t);
  const detail::Triangulated& L = t[0];
  const detail::Triangulated& R = t[1];
  m.epipolar_error_px[0] = L.epipolar_px;
  m.epipolar_error_px[1] = R.epipolar_px;
  m.reprojection_error_px[0] = L.reprojection_px;
  m.reprojection_error_px[1] = R.reprojection_px;
  std::string d;
  std::string why = check(L, opt_, "left tip", &d);
  if (why.empty()) why = check(R, opt_, "right tip", &d);
  if (!why.empty()) return rejected(m, why, d);
  m.left_tip_mm = L.X;
  m.right_tip_mm = R.X;
  m.tip_distance_mm = cv::norm(R.X - L.X);
  m.valid = true;

  if (obs.has_edges) {
    if (!finite_corr(obs.left_edge) || !finite_corr(obs.right_edge)) {
      m.object_reason = kEdgeNotFound;
      m.object_detail = "an edge pixel is not finite";
      return m;
    }
    add_edges(cal_, F_, opt_, u.left_edge, u.right_edge, &m);
    m.observation.has_edges = m.has_object;
  }
  return m;
}

FrameMeasurement StereoPipeline::measure(const StereoImages& images) const {
  FrameMeasurement m;
  m.stereo_centre_mm = 0.5 * detail::camera2_centre(cal_);
  const cv::Mat* views[2] = {&images.cam1, &images.cam2};
  for (int i = 0; i < 2; ++i) {
    const cv::Mat& v = *views[i];
    if (v.empty() || v.depth() != CV_8U || (v.channels() != 1 && v.channels() != 3) ||
        v.cols != cal_.image_width || v.rows != cal_.image_height)
      return rejected(m, kBadImage,
                      "camera " + std::to_string(i + 1) + ": expected an 8-bit grey or BGR " +
                          std::to_string(cal_.image_width) + "x" +
                          std::to_string(cal_.image_height) + " image");
  }
  detail::TipMarkers found[2], hint[2];
  if (opt_.track_markers) {
    std::lock_guard<std::mutex> lock(tracker_->mutex);
    hint[0] = tracker_->last[0];
    hint[1] = tracker_->last[1];
  }
  const auto detect = [&](int i) {
    // The tracked search converts only its regions to grey; the whole frame only when needed.
    const cv::Mat& v = *views[i];
    if (opt_.track_markers && detail::detect_tip_markers_near(v, opt_, hint[i], &found[i])) return;
    cv::Mat grey = v;
    if (v.channels() == 3) cv::cvtColor(v, grey, cv::COLOR_BGR2GRAY);
    found[i] = detail::detect_tip_markers(grey, opt_);
  };
  if (opt_.track_markers) {  // camera 2 on the worker while this thread searches camera 1
    const std::function<void()> second = [&detect] { detect(1); };
    detail::Handoff handoff(tracker_->worker, second);
    detect(0);
    handoff.finish();
    std::lock_guard<std::mutex> lock(tracker_->mutex);
    for (int i = 0; i < 2; ++i) {
      const bool both = found[i].left.found && found[i].right.found;
      tracker_->last[i] = both ? found[i] : detail::TipMarkers{};
    }
  } else {
    detect(0);
    detect(1);
  }
  for (int i = 0; i < 2; ++i) {
    for (const detail::MarkerFound* f : {&found[i].left, &found[i].right})
      if (!f->found)
        return rejected(m, f->reason, "camera " + std::to_string(i + 1) + ": " + f->detail);
  }
  // The marker's physical size: triangulate its corners (both markers' in one call), compare
  // the side lengths.
  Correspondence corners[8];
  for (int j = 0; j < 2; ++j) {
    const detail::MarkerFound& f1 = j == 0 ? found[0].left : found[0].right;
    const detail::MarkerFound& f2 = j == 0 ? found[1].left : found[1].right;
    for (int k = 0; k < 4; ++k)
      corners[4 * j + k] = undistorted(
          cal_, {{f1.corners[k].x, f1.corners[k].y}, {f2.corners[k].x, f2.corners[k].y}});
  }
  detail::Triangulated corners_mm[8];
  detail::triangulate(cal_, F_, corners, 8, corners_mm);
  for (const auto& [X, marker, name] : {std::tuple{corners_mm, &opt_.left_marker, "left"},
                                        std::tuple{corners_mm + 4, &opt_.right_marker, "right"}}) {
    double lo = 1e9, hi = 0;
    for (int k = 0; k < 4; ++k) {
      const double l = cv::norm(X[(k + 1) % 4].X - X[k].X);
      lo = std::min(lo, l);
      hi = std::max(hi, l);
    }
    const double tol = opt_.max_marker_size_error * marker->size_mm;
    if (!(lo >= marker->size_mm - tol) || !(hi <= marker->size_mm + tol))
      return rejected(m, kTipOccluded,
                      std::string(name) + " tip marker" +
                          fmt(": sides %.3f..%.3f mm, expected %.3f mm", lo, hi, marker->size_mm) +
                          fmt(" +- %.3f mm (partly covered?)", tol));
  }
  // Triangulate the marker centres, then move to the tips by the mounting offsets.
  StereoObservation centres;
  centres.undistorted = false;
  centres.left_tip = {{found[0].left.centre.x, found[0].left.centre.y},
                      {found[1].left.centre.x, found[1].left.centre.y}};
  centres.right_tip = {{found[0].right.centre.x, found[0].right.centre.y},
                       {found[1].right.centre.x, found[1].right.centre.y}};
  FrameMeasurement c = measure(centres);
  if (!c.valid) return c;
  m = c;
  m.left_tip_mm = c.left_tip_mm - opt_.left_marker.offset_mm;
  m.right_tip_mm = c.right_tip_mm - opt_.right_marker.offset_mm;
  m.tip_distance_mm = cv::norm(m.right_tip_mm - m.left_tip_mm);
  m.observation = StereoObservation{};
  m.observation.left_tip = {detail::project_ideal(cal_, 1, m.left_tip_mm),
                            detail::project_ideal(cal_, 2, m.left_tip_mm)};
  m.observation.right_tip = {detail::project_ideal(cal_, 1, m.right_tip_mm),
                             detail::project_ideal(cal_, 2, m.right_tip_mm)};
  if (!opt_.find_edges) return m;

  // Object edges along each view's (distorted) line between the tips.
  detail::EdgePair edges[2];
  for (int i = 0; i < 2; ++i) {
    const Pixel a = detail::project_distorted(cal_, i + 1, m.left_tip_mm);
    const Pixel b = detail::project_distorted(cal_, i + 1, m.right_tip_mm);
    edges[i] = detail::find_edges(*views[i], a, b, opt_.min_edge_contrast);  // grey or BGR
    if (!edges[i].found) {
      m.object_reason = kEdgeNotFound;
      m.object_detail = "camera " + std::to_string(i + 1) + ": " + edges[i].detail;
      return m;
    }
  }
  // As measure(StereoObservation) with these edges would, without triangulating the tips again.
  const Correspondence left_edge{edges[0].left, edges[1].left};
  const Correspondence right_edge{edges[0].right, edges[1].right};
  if (!finite_corr(left_edge) || !finite_corr(right_edge)) {
    m.object_reason = kEdgeNotFound;
    m.object_detail = "an edge pixel is not finite";
    return m;
  }
  const Correspondence ul = undistorted(cal_, left_edge), ur = undistorted(cal_, right_edge);
  add_edges(cal_, F_, opt_, ul, ur, &m);
  if (m.has_object) {
    m.observation.has_edges = true;
    m.observation.left_edge = ul;
    m.observation.right_edge = ur;
  }
  return m;
}

}  // namespace spg::vision
