#pragma once
// Stereo calibration: FileStorage text I/O (YAML or JSON, in memory: the caller does the file),
// the study's ideal camera pair, and calibration from chessboard image pairs.
#include <string>
#include <vector>

#include "spg/vision/types.hpp"

namespace spg::vision {

/// Parse FileStorage text (YAML or JSON) with keys image_width, image_height, K1, D1, K2, D2, R, T
/// (T in mm). Throws spg::InvalidArgument (reason CALIBRATION_INVALID) naming the offending key
/// when a key is missing, has the wrong shape or holds a non-finite value.
StereoCalibration calibration_from_string(const std::string& text);

/// Serialise to FileStorage text (YAML unless json). Throws InvalidArgument on an invalid
/// calibration.
std::string calibration_to_string(const StereoCalibration& calibration, bool json = false);

/// Throws InvalidArgument (CALIBRATION_INVALID) when sizes, shapes or values are not usable.
void validate_calibration(const StereoCalibration& calibration);

/// The study's geometry as an ideal pair: 1280x720 per view, f = 1000 px, principal point at the
/// image centre, camera 2 displaced 60 mm along +x (T = (-60, 0, 0) mm), no distortion.
StereoCalibration study_calibration();
/// The same pair with mild radial/tangential distortion and slightly different intrinsics and a
/// small relative rotation (for tests of undistortion and calibration).
StereoCalibration study_calibration_distorted();

/// A chessboard: inner corners cols x rows, square side in mm.
struct BoardSpec {
  int inner_cols = 9;
  int inner_rows = 6;
  double square_mm = 10.0;
};

struct CalibrationReport {
  StereoCalibration calibration;
  double rms_px = 0.0;              ///< overall RMS reprojection error (cv::stereoCalibrate)
  std::vector<double> view_rms_px;  ///< per used view: RMS over both cameras
  std::vector<int> used_views;      ///< indices into the input views where the board was found
  std::vector<int> rejected_views;  ///< board not found in one or both images
  std::vector<int> flagged_views;   ///< used views with RMS over flag_rms_px
  double flag_rms_px = 0.0;
};

/// Bounds of the chessboard search. cv::findChessboardCorners gives up on an image only after it
/// tried every threshold and dilation, which takes seconds on a 1280x720 view when the board size
/// is wrong (the image holds a chessboard, so CALIB_CB_FAST_CHECK passes it on).
struct BoardSearch {
  /// Stop at the view that makes more than this many views without the board (-1: search every
  /// view): a caller that refuses beyond that number learns it after one failed search, not after
  /// all of them. Throws InvalidArgument TOO_FEW_VIEWS naming the views.
  int max_missing_views = -1;
  /// Give up when the board is in none of the first this many views (0: never): a wrong board
  /// size, or no board at all. Throws InvalidArgument BOARD_NOT_FOUND.
  int give_up_after_missing_first = 0;
  /// The corners are searched in a copy downscaled so that its longer side is at most this many
  /// pixels (0: at full size), then refined to sub-pixel at full size.
  int search_max_side_px = 0;
};

/// Detect the chessboard in every pair (sub-pixel corners), run cv::stereoCalibrate (intrinsics,
/// 5 distortion coefficients, R, T in mm). Views whose RMS exceeds max(1.0 px, 3 x median) are
/// flagged. Throws InvalidArgument (BOARD_INVALID / TOO_FEW_VIEWS) when fewer than 3 pairs are
/// usable or past search.max_missing_views, BOARD_NOT_FOUND past
/// search.give_up_after_missing_first.
CalibrationReport calibrate_stereo(const std::vector<StereoImages>& views, const BoardSpec& board,
                                   const BoardSearch& search = {});

}  // namespace spg::vision
