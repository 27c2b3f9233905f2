#include "triangulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>

namespace spg::vision::detail {
namespace {

const cv::Matx33d& K_of(const StereoCalibration& cal, int cam) {
  return cam == 1 ? cal.K1 : cal.K2;
}
const cv::Mat& D_of(const StereoCalibration& cal, int cam) { return cam == 1 ? cal.D1 : cal.D2; }

double line_distance(const cv::Vec3d& line, const Pixel& p) {
  const double n = std::hypot(line[0], line[1]);
  return n > 0 ? std::abs(line[0] * p.u + line[1] * p.v + line[2]) / n : 0.0;
}

}  // namespace

bool has_distortion(const cv::Mat& D) { return !D.empty() && cv::countNonZero(D != 0.0) > 0; }

cv::Matx33d fundamental(const StereoCalibration& cal) {
  const cv::Vec3d& t = cal.T;
  const cv::Matx33d tx(0, -t[2], t[1], t[2], 0, -t[0], -t[1], t[0], 0);
  const cv::Matx33d E = tx * cal.R;
  return cal.K2.inv().t() * E * cal.K1.inv();
}

Pixel undistort(const StereoCalibration& cal, int cam, const Pixel& p) {
  const cv::Mat& D = D_of(cal, cam);
  if (!has_distortion(D)) return p;
  std::vector<cv::Point2d> in{{p.u, p.v}}, out;
  const cv::Mat K(K_of(cal, cam));
  cv::undistortPoints(in, out, K, D, cv::noArray(), K,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-10));
  return {out[0].x, out[0].y};
}

Pixel project_ideal(const StereoCalibration& cal, int cam, const cv::Vec3d& X) {
  const cv::Vec3d x = cam == 1 ? X : cal.R * X + cal.T;
  const cv::Vec3d p = K_of(cal, cam) * x;
  return {p[0] / p[2], p[1] / p[2]};
}

Pixel project_distorted(const StereoCalibration& cal, int cam, const cv::Vec3d& X) {
  const cv::Mat& D = D_of(cal, cam);
  if (!has_distortion(D)) return project_ideal(cal, cam, X);
  std::vector<cv::Point3d> obj{{X[0], X[1], X[2]}};
  std::vector<cv::Point2d> img;
  cv::Mat rvec = cv::Mat::zeros(3, 1, CV_64F), tvec = cv::Mat::zeros(3, 1, CV_64F);
  if (cam == 2) {
    cv::Rodrigues(cv::Mat(cal.R), rvec);
    tvec = cv::Mat(cal.T).clone();
  }
  cv::projectPoints(obj, rvec, tvec, cv::Mat(K_of(cal, cam)), D, img);
  return {img[0].x, img[0].y};
}

cv::Vec3d camera2_centre(const StereoCalibration& cal) { return -(cal.R.t() * cal.T); }

Triangulated triangulate(const StereoCalibration& cal, const cv::Matx33d& F,
                         const Correspondence& c) {
  Triangulated out;
  triangulate(cal, F, &c, 1, &out);
  return out;
}

void triangulate(const StereoCalibration& cal, const cv::Matx33d& F, const Correspondence* c, int n,
                 Triangulated* out) {
  if (n < 1) return;
  cv::Mat p1(1, n, CV_64FC2), p2(1, n, CV_64FC2);
  for (int i = 0; i < n; ++i) {
    p1.at<cv::Vec2d>(i) = {c[i].cam1.u, c[i].cam1.v};
    p2.at<cv::Vec2d>(i) = {c[i].cam2.u, c[i].cam2.v};
  }
  cv::Mat n1, n2;
  cv::correctMatches(cv::Mat(F), p1, p2, n1, n2);
  const cv::Matx34d P1 = cal.K1 * cv::Matx34d::eye();
  cv::Matx34d Rt;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) Rt(r, k) = cal.R(r, k);
    Rt(r, 3) = cal.T[r];
  }
  const cv::Matx34d P2 = cal.K2 * Rt;
  std::vector<cv::Point2d> v1(static_cast<std::size_t>(n)), v2(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const cv::Vec2d q1 = n1.at<cv::Vec2d>(i), q2 = n2.at<cv::Vec2d>(i);
    v1[static_cast<std::size_t>(i)] = {q1[0], q1[1]};
    v2[static_cast<std::size_t>(i)] = {q2[0], q2[1]};
  }
  cv::Mat X4;
  cv::triangulatePoints(cv::Mat(P1), cv::Mat(P2), v1, v2, X4);
  X4.convertTo(X4, CV_64F);
  for (int i = 0; i < n; ++i) {
    Triangulated& o = out[i];
    o = Triangulated{};
    const cv::Vec3d x1(c[i].cam1.u, c[i].cam1.v, 1.0), x2(c[i].cam2.u, c[i].cam2.v, 1.0);
    o.epipolar_px = 0.5 * (line_distance(F * x1, c[i].cam2) + line_distance(F.t() * x2, c[i].cam1));
    const double w = X4.at<double>(3, i);
    if (!std::isfinite(w) || std::abs(w) < 1e-12) {
      o.reprojection_px = std::numeric_limits<double>::infinity();
      continue;
    }
    o.X = {X4.at<double>(0, i) / w, X4.at<double>(1, i) / w, X4.at<double>(2, i) / w};
    const cv::Vec3d X2 = cal.R * o.X + cal.T;
    o.in_front = o.X[2] > 0 && X2[2] > 0;
    const Pixel r1 = project_ideal(cal, 1, o.X), r2 = project_ideal(cal, 2, o.X);
    o.reprojection_px = std::max(std::hypot(r1.u - c[i].cam1.u, r1.v - c[i].cam1.v),
                                 std::hypot(r2.u - c[i].cam2.u, r2.v - c[i].cam2.v));
  }
}

}  // namespace spg::vision::detail
