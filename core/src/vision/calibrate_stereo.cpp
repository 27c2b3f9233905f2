#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "spg/core/error.hpp"
#include "spg/vision/calibration.hpp"

namespace spg::vision {
namespace {

bool find_board(const cv::Mat& img, const BoardSpec& b, int max_side,
                std::vector<cv::Point2f>* corners) {
  if (img.empty() || img.depth() != CV_8U) return false;
  cv::Mat grey = img;
  if (img.channels() == 3) cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  const cv::Size pattern(b.inner_cols, b.inner_rows);
  const int flags =
      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK;
  const int side = std::max(grey.cols, grey.rows);
  if (max_side > 0 && side > max_side) {
    const double scale = static_cast<double>(max_side) / side;
    cv::Mat small;
    cv::resize(grey, small, cv::Size(), scale, scale, cv::INTER_AREA);
    if (!cv::findChessboardCorners(small, pattern, *corners, flags)) {
      return false;
    }
    for (auto& p : *corners) {
      p *= static_cast<float>(1.0 / scale);
    }
  } else if (!cv::findChessboardCorners(grey, pattern, *corners, flags)) {
    return false;
  }
  cv::cornerSubPix(grey, *corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 50, 1e-4));
  return true;
}

std::string view_list(const std::vector<int>& views) {
  std::string s;
  for (int v : views) {
    s += (s.empty() ? "" : ", ") + std::to_string(v);
  }
  return s;
}

}  // namespace

CalibrationReport calibrate_stereo(const std::vector<StereoImages>& views, const BoardSpec& b,
                                   const BoardSearch& search) {
  if (b.inner_cols < 3 || b.inner_rows < 3 || b.inner_cols == b.inner_rows || !(b.square_mm > 0))
    throw InvalidArgument("BOARD_INVALID",
                          "chessboard needs >= 3x3 inner corners, cols != rows, square > 0");
  if (views.empty()) throw InvalidArgument("TOO_FEW_VIEWS", "no views given");
  const cv::Size size = views.front().cam1.size();
  std::vector<cv::Point3f> board;
  for (int r = 0; r < b.inner_rows; ++r)
    for (int c = 0; c < b.inner_cols; ++c)
      board.emplace_back(static_cast<float>(c * b.square_mm), static_cast<float>(r * b.square_mm),
                         0.f);
  CalibrationReport rep;
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> img1, img2;
  for (size_t i = 0; i < views.size(); ++i) {
    std::vector<cv::Point2f> c1, c2;
    const int side = search.search_max_side_px;
    const bool ok = views[i].cam1.size() == size && views[i].cam2.size() == size &&
                    find_board(views[i].cam1, b, side, &c1) &&
                    find_board(views[i].cam2, b, side, &c2);
    if (!ok) {
      rep.rejected_views.push_back(static_cast<int>(i));
      if (search.max_missing_views >= 0 &&
          static_cast<int>(rep.rejected_views.size()) > search.max_missing_views) {
        throw InvalidArgument(
            "TOO_FEW_VIEWS",
            "the " + std::to_string(b.inner_cols) + "x" + std::to_string(b.inner_rows) +
                " board was not found in both images of view(s) " + view_list(rep.rejected_views) +
                " (search stopped at view " + std::to_string(i) + " of " +
                std::to_string(views.size()) + ": at most " +
                std::to_string(search.max_missing_views) + " may lack it)");
      }
      if (rep.used_views.empty() &&
          static_cast<int>(rep.rejected_views.size()) == search.give_up_after_missing_first) {
        throw InvalidArgument(
            "BOARD_NOT_FOUND",
            "the " + std::to_string(b.inner_cols) + "x" + std::to_string(b.inner_rows) +
                " board was not found in any of the first " +
                std::to_string(rep.rejected_views.size()) + " of " + std::to_string(views.size()) +
                " views (search stopped: is the board size right?)");
      }
      continue;
    }
    rep.used_views.push_back(static_cast<int>(i));
    obj.push_back(board);
    img1.push_back(c1);
    img2.push_back(c2);
  }
  if (obj.size() < 3)
    throw InvalidArgument("TOO_FEW_VIEWS", "the board was found in " + std::to_string(obj.size()) +
                                               " stereo pairs; at least 3 are needed");
  cv::Mat K1, D1, K2, D2, R, T, E, F, per_view;
  std::vector<cv::Mat> rv, tv;
  cv::calibrateCamera(obj, img1, size, K1, D1, rv, tv);
  cv::calibrateCamera(obj, img2, size, K2, D2, rv, tv);
  rep.rms_px = cv::stereoCalibrate(
      obj, img1, img2, K1, D1, K2, D2, size, R, T, E, F, per_view, cv::CALIB_USE_INTRINSIC_GUESS,
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-9));
  StereoCalibration& c = rep.calibration;
  c.image_width = size.width;
  c.image_height = size.height;
  c.K1 = cv::Matx33d(K1);
  c.K2 = cv::Matx33d(K2);
  c.D1 = D1.reshape(1, 1).clone();
  c.D2 = D2.reshape(1, 1).clone();
  c.R = cv::Matx33d(R);
  c.T = cv::Vec3d(T.at<double>(0), T.at<double>(1), T.at<double>(2));
  per_view.convertTo(per_view, CV_64F);
  for (int i = 0; i < per_view.rows; ++i) {
    const double e1 = per_view.at<double>(i, 0), e2 = per_view.at<double>(i, 1);
    rep.view_rms_px.push_back(std::sqrt(0.5 * (e1 * e1 + e2 * e2)));
  }
  std::vector<double> sorted = rep.view_rms_px;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                   sorted.end());
  rep.flag_rms_px = std::max(1.0, 3.0 * sorted[sorted.size() / 2]);
  for (size_t i = 0; i < rep.view_rms_px.size(); ++i)
    if (rep.view_rms_px[i] > rep.flag_rms_px) rep.flagged_views.push_back(rep.used_views[i]);
  return rep;
}

}  // namespace spg::vision
