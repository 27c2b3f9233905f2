#include "detection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>
#include <tuple>

namespace spg::vision::detail {
namespace {

/// Grey pixels of a rectangle of the frame: `pixels` holds the frame's pixels from `origin` on
/// (the whole frame: origin 0, 0 and frame = pixels.size()).
struct GreyRegion {
  cv::Mat pixels;
  cv::Point origin;
  cv::Size frame;
};

/// Bilinear interpolation between columns c, c + 1 of rows r0, r1 of 8-bit grey pixels.
inline double bilinear(const uchar* r0, const uchar* r1, int c, double fx, double fy) {
  return (1 - fy) * ((1 - fx) * r0[c] + fx * r0[c + 1]) + fy * ((1 - fx) * r1[c] + fx * r1[c + 1]);
}

/// Bilinear grey sample at frame coordinates (frame borders clamped). The caller makes sure the
/// pixels read lie in the region (refine_in_region); the arithmetic is the same as on the whole
/// frame, so are the values.
inline double grey_at(const GreyRegion& g, double x, double y) {
  x = std::clamp(x, 0.0, g.frame.width - 1.001);
  y = std::clamp(y, 0.0, g.frame.height - 1.001);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  return bilinear(g.pixels.ptr<uchar>(y0 - g.origin.y), g.pixels.ptr<uchar>(y0 + 1 - g.origin.y),
                  x0 - g.origin.x, x - x0, y - y0);
}

/// Bilinear BGR sample (image borders clamped); of a grey image, its grey level in every
/// channel (the same values as the sample of the image converted to BGR).
inline cv::Vec3d colour_at(const cv::Mat& c, double x, double y) {
  x = std::clamp(x, 0.0, c.cols - 1.001);
  y = std::clamp(y, 0.0, c.rows - 1.001);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  if (c.channels() == 1) {
    const double v = bilinear(c.ptr<uchar>(y0), c.ptr<uchar>(y0 + 1), x0, fx, fy);
    return {v, v, v};
  }
  const cv::Vec3b* r0 = c.ptr<cv::Vec3b>(y0);
  const cv::Vec3b* r1 = c.ptr<cv::Vec3b>(y0 + 1);
  cv::Vec3d out;
  for (int k = 0; k < 3; ++k)
    out[k] = (1 - fy) * ((1 - fx) * r0[x0][k] + fx * r0[x0 + 1][k]) +
             fy * ((1 - fx) * r1[x0][k] + fx * r1[x0 + 1][k]);
  return out;
}

const cv::Ptr<cv::aruco::Dictionary>& dictionary() {
  static const cv::Ptr<cv::aruco::Dictionary> d =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  return d;
}

cv::Ptr<cv::aruco::DetectorParameters> detector_parameters() {
  cv::Ptr<cv::aruco::DetectorParameters> p = cv::aruco::DetectorParameters::create();
  // Markers are 20..120 px wide in the detection image: one adaptive-threshold scale suffices.
  p->adaptiveThreshWinSizeMin = 9;
  p->adaptiveThreshWinSizeMax = 21;
  p->adaptiveThreshWinSizeStep = 12;
  p->minMarkerPerimeterRate = 0.02;
  p->cornerRefinementMethod = cv::aruco::CORNER_REFINE_NONE;  // refined below at full resolution
  return p;
}

struct Line {
  cv::Point2d p, d;  ///< point and unit direction
};

/// Fit the marker's outer edge between corners a and b: sub-pixel step positions along the
/// normal (integral of the normalised profile), then a total-least-squares line.
bool fit_side(const GreyRegion& g, cv::Point2d a, cv::Point2d b, cv::Point2d inward, Line* out,
              double* rms, double* light_level) {
  const cv::Point2d ab = b - a;
  const double len = std::hypot(ab.x, ab.y);
  if (len < 8) return false;
  const cv::Point2d d = ab / len;
  cv::Point2d n(-d.y, d.x);  // outward normal
  if (n.dot(inward) > 0) n = -n;
  const int samples = std::clamp(static_cast<int>(len * 0.7), 6, 64);
  const int half = 4;  // profile from 4 px inside (black border) to 4 px outside (white plate)
  std::vector<cv::Point2d> pts;
  pts.reserve(samples);
  std::vector<double> lights;
  lights.reserve(samples);
  for (int i = 0; i < samples; ++i) {
    const double f = 0.15 + 0.7 * (i + 0.5) / samples;
    const cv::Point2d c = a + f * ab;
    double prof[2 * half + 1];
    for (int k = -half; k <= half; ++k) {
      const cv::Point2d q = c + static_cast<double>(k) * n;
      prof[k + half] = grey_at(g, q.x, q.y);
    }
    const double dark = 0.5 * (prof[0] + prof[1]);
    const std::ptrdiff_t last = 2 * static_cast<std::ptrdiff_t>(half);
    const double light = 0.5 * (prof[last] + prof[last - 1]);
    if (light - dark < 25) continue;
    double sum = 0;
    for (double v : prof) sum += std::clamp((v - dark) / (light - dark), 0.0, 1.0);
    // Normalised profile rises 0 -> 1 from k = -half to +half; its step sits at half + 0.5 - sum.
    const double offset = half + 0.5 - sum;
    if (std::abs(offset) > half - 1) continue;
    pts.push_back(c + offset * n);
    lights.push_back(light);
  }
  if (static_cast<int>(pts.size()) < samples / 2) return false;
  std::nth_element(lights.begin(), lights.begin() + static_cast<std::ptrdiff_t>(lights.size() / 2),
                   lights.end());
  *light_level = lights[lights.size() / 2];  // median: robust to noise and to a stray profile
  cv::Vec4d l;
  cv::fitLine(pts, l, cv::DIST_L2, 0, 1e-6, 1e-6);
  out->d = {l[0], l[1]};
  out->p = {l[2], l[3]};
  double ss = 0;
  for (const auto& p : pts) {
    const cv::Point2d r = p - out->p;
    const double e = r.x * out->d.y - r.y * out->d.x;
    ss += e * e;
  }
  *rms = std::sqrt(ss / static_cast<double>(pts.size()));
  return true;
}

bool intersect(const Line& a, const Line& b, cv::Point2d* x) {
  const double den = a.d.x * b.d.y - a.d.y * b.d.x;
  if (std::abs(den) < 1e-9) return false;
  const cv::Point2d w = b.p - a.p;
  const double s = (w.x * b.d.y - w.y * b.d.x) / den;
  *x = a.p + s * a.d;
  return true;
}

/// The detected corners c (detection image) at full resolution.
void full_resolution(const std::vector<cv::Point2f>& c, double scale, cv::Point2d q[4]) {
  for (int i = 0; i < 4; ++i) q[i] = {(c[i].x + 0.5) * scale - 0.5, (c[i].y + 0.5) * scale - 0.5};
}

MarkerFound refine(const GreyRegion& g, const std::vector<cv::Point2f>& c, double scale,
                   const PipelineOptions& opt) {
  MarkerFound m;
  cv::Point2d q[4];
  full_resolution(c, scale, q);
  const cv::Point2d centroid = 0.25 * (q[0] + q[1] + q[2] + q[3]);
  Line sides[4];
  double worst = 0, light[4] = {0, 0, 0, 0};
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d a = q[i], b = q[(i + 1) % 4];
    double rms = 0;
    if (!fit_side(g, a, b, centroid - 0.5 * (a + b), &sides[i], &rms, &light[i])) {
      m.reason = kTipOccluded;
      m.detail = "marker side " + std::to_string(i) + " has no clean edge (partly covered?)";
      return m;
    }
    worst = std::max(worst, rms);
  }
  // The white plate must surround the marker on all four sides: a darker side means something
  // (the object) covers the plate there and may cover the border too.
  const double lmin = *std::min_element(light, light + 4),
               lmax = *std::max_element(light, light + 4);
  if (lmin < 0.7 * lmax) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "plate around the marker not uniform: side brightness %.0f vs "
                  "%.0f (min/max must be >= 0.7)",
                  lmin, lmax);
    m.reason = kTipOccluded;
    m.detail = buf;
    return m;
  }
  for (int i = 0; i < 4; ++i)
    if (!intersect(sides[(i + 3) % 4], sides[i], &m.corners[i])) {
      m.reason = kTipOccluded;
      m.detail = "degenerate marker outline";
      return m;
    }
  double len[4];
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d e = m.corners[(i + 1) % 4] - m.corners[i];
    len[i] = std::hypot(e.x, e.y);
  }
  const double r1 = std::max(len[0], len[2]) / std::max(1e-9, std::min(len[0], len[2]));
  const double r2 = std::max(len[1], len[3]) / std::max(1e-9, std::min(len[1], len[3]));
  if (r1 > opt.max_side_ratio || r2 > opt.max_side_ratio || worst > 0.75) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "marker outline irregular: side ratios %.3f %.3f (max %.3f), "
                  "edge fit rms %.2f px (max 0.75)",
                  r1, r2, opt.max_side_ratio, worst);
    m.reason = kTipOccluded;
    m.detail = buf;
    return m;
  }
  // The projective centre of a square is the intersection of its diagonals.
  const Line d1{m.corners[0],
                (m.corners[2] - m.corners[0]) / cv::norm(m.corners[2] - m.corners[0])};
  const Line d2{m.corners[1],
                (m.corners[3] - m.corners[1]) / cv::norm(m.corners[3] - m.corners[1])};
  if (!intersect(d1, d2, &m.centre)) {
    m.reason = kTipOccluded;
    m.detail = "degenerate marker outline";
    return m;
  }
  m.found = true;
  return m;
}

}  // namespace

namespace {

struct Detected {
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
};

/// aruco's detection on `part` (the grey pixels of a region of a frame whose downscaled size is
/// `small_frame`) downscaled by f. aruco's perimeter limits are rates of the larger side of the
/// image searched: a region's rates are set so that its limits in pixels are the whole frame's
/// (in a small region the minimum would drop to a few pixels and every noise speck would be
/// approximated and decoded as a candidate).
Detected detect_small(const cv::Mat& part, int f, cv::Size small_frame) {
  static const cv::Ptr<cv::aruco::DetectorParameters> base = detector_parameters();
  // A copy per call: detectMarkers writes to its parameters, and the cameras run in parallel.
  const cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  *params = *base;
  cv::Mat small = part;
  if (f > 1) cv::resize(part, small, cv::Size(part.cols / f, part.rows / f), 0, 0, cv::INTER_AREA);
  const int frame_side = std::max(small_frame.width, small_frame.height);
  const int side = std::max(small.cols, small.rows);
  if (side != frame_side) {
    // aruco: limit = (unsigned)(rate * side). The frame's limits plus one half, over the
    // region's side, truncate to the frame's limits.
    const auto frame_limit = [&](double rate) {
      return static_cast<double>(static_cast<unsigned>(rate * frame_side));
    };
    params->minMarkerPerimeterRate = (frame_limit(base->minMarkerPerimeterRate) + 0.5) / side;
    params->maxMarkerPerimeterRate = (frame_limit(base->maxMarkerPerimeterRate) + 0.5) / side;
  }
  Detected d;
  cv::aruco::detectMarkers(small, dictionary(), d.corners, d.ids, params);
  return d;
}

cv::Size small_size(const cv::Mat& frame, int f) { return {frame.cols / f, frame.rows / f}; }

/// The frame's pixels (8-bit grey or BGR) in roi as grey.
cv::Mat grey_of(const cv::Mat& frame, const cv::Rect& roi) {
  if (frame.channels() == 1) return frame(roi);
  cv::Mat g;
  cv::cvtColor(frame(roi), g, cv::COLOR_BGR2GRAY);  // per pixel: the same as the whole frame's
  return g;
}

/// Whether every grey pixel that refine reads for the quad q (full resolution) lies in the
/// region: fit_side samples up to 4 px outside the quad's sides (bilinear: one more pixel),
/// clamped to the frame.
bool refine_in_region(const cv::Point2d q[4], const GreyRegion& g) {
  const double reach = 4.0 + 1e-6;
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (int i = 0; i < 4; ++i) {
    x0 = std::min(x0, q[i].x), y0 = std::min(y0, q[i].y), x1 = std::max(x1, q[i].x),
    y1 = std::max(y1, q[i].y);
  }
  const auto first = [](double v, int frame_side) {
    return static_cast<int>(std::clamp(std::floor(v), 0.0, frame_side - 2.0));
  };
  const int px0 = first(x0 - reach, g.frame.width), py0 = first(y0 - reach, g.frame.height);
  const int px1 = first(x1 + reach, g.frame.width) + 1, py1 = first(y1 + reach, g.frame.height) + 1;
  return px0 >= g.origin.x && py0 >= g.origin.y && px1 < g.origin.x + g.pixels.cols &&
         py1 < g.origin.y + g.pixels.rows;
}

}  // namespace

TipMarkers detect_tip_markers(const cv::Mat& grey, const PipelineOptions& opt) {
  const Detected d =
      detect_small(grey, opt.detection_downscale, small_size(grey, opt.detection_downscale));
  // The downscaled image has grey.cols / downscale columns (integer division, as cv::resize).
  const int small_cols = grey.cols / opt.detection_downscale;
  const double scale = static_cast<double>(grey.cols) / small_cols;
  const GreyRegion whole{grey, {0, 0}, grey.size()};
  TipMarkers out;
  for (auto [m, id, name] : {std::tuple{&out.left, opt.left_marker.id, "left"},
                             std::tuple{&out.right, opt.right_marker.id, "right"}}) {
    const auto n = std::count(d.ids.begin(), d.ids.end(), id);
    if (n == 0) {
      m->reason = kTipNotFound;
      m->detail = std::string(name) + " tip marker id " + std::to_string(id) +
                  " not found (missing or occluded)";
      continue;
    }
    if (n > 1) {
      m->reason = kTipAmbiguous;
      m->detail = std::string(name) + " tip marker id " + std::to_string(id) + " seen " +
                  std::to_string(n) + " times";
      continue;
    }
    const size_t k = std::find(d.ids.begin(), d.ids.end(), id) - d.ids.begin();
    *m = refine(whole, d.corners[k], scale, opt);
    if (!m->found) m->detail = std::string(name) + " tip: " + m->detail;
  }
  return out;
}

bool detect_tip_markers_near(const cv::Mat& image, const PipelineOptions& opt,
                             const TipMarkers& previous, TipMarkers* out) {
  const int f = opt.detection_downscale;
  if (image.cols % f != 0 || image.rows % f != 0 || !previous.left.found || !previous.right.found)
    return false;
  const cv::Rect frame(0, 0, image.cols, image.rows);
  for (auto [prev, m, id] : {std::tuple{&previous.left, &out->left, opt.left_marker.id},
                             std::tuple{&previous.right, &out->right, opt.right_marker.id}}) {
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const auto& q : prev->corners) {
      x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x),
      y1 = std::max(y1, q.y);
    }
    // The marker's box grown by its size on every side (motion between frames, aruco's quiet
    // zone), aligned to the downscale factor: the region's downscaled pixels are then exactly
    // those of the downscaled full frame.
    const double grow = std::max(x1 - x0, y1 - y0) + 8.0 * f;
    int rx0 = static_cast<int>(std::floor(x0 - grow)) / f * f;
    int ry0 = static_cast<int>(std::floor(y0 - grow)) / f * f;
    int rx1 = (static_cast<int>(std::ceil(x1 + grow)) + f - 1) / f * f;
    int ry1 = (static_cast<int>(std::ceil(y1 + grow)) + f - 1) / f * f;
    const cv::Rect roi = cv::Rect(rx0, ry0, rx1 - rx0, ry1 - ry0) & frame;
    if (roi.width < 8 * f || roi.height < 8 * f) return false;
    // Only the region is converted to grey; refine reads it at frame coordinates.
    const GreyRegion region{grey_of(image, roi), roi.tl(), image.size()};
    const Detected d = detect_small(region.pixels, f, small_size(image, f));
    if (std::count(d.ids.begin(), d.ids.end(), id) != 1) return false;
    const size_t k = std::find(d.ids.begin(), d.ids.end(), id) - d.ids.begin();
    std::vector<cv::Point2f> c = d.corners[k];
    for (auto& p : c)
      // roi.x and roi.y are multiples of f (rounded down above): the divisions are exact.
      p += cv::Point2f(static_cast<float>(roi.x) / static_cast<float>(f),
                       static_cast<float>(roi.y) / static_cast<float>(f));
    cv::Point2d q[4];
    full_resolution(c, static_cast<double>(f), q);
    if (!refine_in_region(q, region)) return false;
    *m = refine(region, c, static_cast<double>(f), opt);
    if (!m->found) return false;  // the full frame's search reports it
  }
  return true;
}

bool find_crossing(const cv::Mat& bgr, const cv::Point2d& through, const cv::Point2d& dir,
                   double from, double to, const cv::Vec3d& bg, const cv::Vec3d& obj, double* t) {
  // Normalised object-ness s in [0, 1] along the line; averaged over 5 px across the line.
  const cv::Point2d across(-dir.y, dir.x);
  const cv::Vec3d diff = obj - bg;
  const double dd = diff.dot(diff);
  auto s_at = [&](double p) {
    double acc = 0;
    for (int k = -2; k <= 2; ++k) {
      const cv::Point2d q = through + p * dir + static_cast<double>(k) * across;
      acc += (colour_at(bgr, q.x, q.y) - bg).dot(diff) / dd;
    }
    return std::clamp(acc / 5.0, 0.0, 1.0);
  };
  // Coarse: walk from `from` (inside the object) toward `to` until s drops below 1/2.
  const double step = to > from ? 0.5 : -0.5;
  double p = from;
  bool crossed = false;
  for (; (to - p) * step > 0; p += step)
    if (s_at(p) < 0.5) {
      crossed = true;
      break;
    }
  if (!crossed) return false;
  // Fine: for a box-filtered step, s(w) = clamp(e + 1/2 - w) in walk coordinates w, and the sum
  // of s over unit steps w = -half..half is e + half + 1/2 (exact while the ramp is inside).
  const int half = 4;
  const double sign = step > 0 ? 1.0 : -1.0;
  const double p0 = p - 0.5 * step;
  double sum = 0;
  for (int k = -half; k <= half; ++k) sum += s_at(p0 + sign * k);
  const double e = sum - half - 0.5;
  *t = p0 + sign * e;
  return std::abs(e) <= half - 1;
}

EdgePair find_edges(const cv::Mat& bgr, const Pixel& a, const Pixel& b, double min_contrast) {
  EdgePair e;
  const cv::Point2d pa(a.u, a.v), pb(b.u, b.v);
  const double len = cv::norm(pb - pa);
  if (len < 10) {
    e.detail = "tips too close in the image";
    return e;
  }
  const cv::Point2d dir = (pb - pa) / len;
  auto mean_colour = [&](double p0, double p1) {
    cv::Vec3d acc(0, 0, 0);
    int n = 0;
    for (double p = p0; p <= p1; p += 1.0, ++n) {
      const cv::Point2d q = pa + p * dir;
      acc += colour_at(bgr, q.x, q.y);
    }
    return acc / std::max(1, n);
  };
  // Background just outside both tips; object colour over the middle of the span.
  const cv::Vec3d bg =
      0.5 * (mean_colour(-0.06 * len, -0.01 * len) + mean_colour(1.01 * len, 1.06 * len));
  const cv::Vec3d obj = mean_colour(0.35 * len, 0.65 * len);
  const double contrast = cv::norm(obj - bg);
  if (contrast < min_contrast) {
    char buf[120];
    std::snprintf(buf, sizeof buf, "object/background contrast %.1f < %.1f", contrast,
                  min_contrast);
    e.detail = buf;
    return e;
  }
  double tl = 0, tr = 0;
  const bool okl = find_crossing(bgr, pa, dir, 0.5 * len, -0.02 * len, bg, obj, &tl);
  const bool okr = find_crossing(bgr, pa, dir, 0.5 * len, 1.02 * len, bg, obj, &tr);
  if (!okl || !okr) {
    e.detail = std::string("no object edge between the tips on the ") + (okl ? "right" : "left");
    return e;
  }
  e.found = true;
  e.left = {pa.x + tl * dir.x, pa.y + tl * dir.y};
  e.right = {pa.x + tr * dir.x, pa.y + tr * dir.y};
  return e;
}

}  // namespace spg::vision::detail
