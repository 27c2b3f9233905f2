#pragma once
// CalibrateCamera in the domain's types: the command (chessboard views from image files or from
// the driver's camera), the stored calibration record and its per-view report. Plain C++: the
// vision types stay inside the domain's sources, the wire layer converts these.
#include <array>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace spg::domain {

/// One stereo view as encoded image files (PNG, JPEG, ...). cam2 empty: cam1 is side by side.
struct EncodedImagePair {
  std::string cam1;
  std::string cam2;
  std::string name;  ///< for the report
};

/// Views from image files.
struct CalibrationImages {
  std::vector<EncodedImagePair> pairs;
};

/// Views captured from the driver's camera, interval_ms apart (driver clock); frames without the
/// board are left out and reported.
struct CameraCaptureViews {
  std::uint32_t views = 0;
  std::uint32_t interval_ms = 0;
};

struct ChessboardSpec {
  int inner_cols = 0;
  int inner_rows = 0;
  double square_mm = 0.0;
};

/// Refusal rules (defaults: docs/api.md): at least min_views views with the board found, overall
/// RMS at most max_rms_px, and (unless skip_views_without_board) the board found in every pair.
inline constexpr double kDefaultMaxCalibrationRmsPx = 1.0;
inline constexpr std::uint32_t kDefaultMinCalibrationViews = 10;

struct CalibrateCameraCommand {
  std::variant<CalibrationImages, CameraCaptureViews> source;
  ChessboardSpec board;
  std::string name;  ///< empty: "calibration <operation id>"
  double max_rms_px = kDefaultMaxCalibrationRmsPx;
  std::uint32_t min_views = kDefaultMinCalibrationViews;
  bool skip_views_without_board = false;
};

struct CalibrationViewReport {
  std::uint32_t index = 0;
  std::string name;
  bool used = false;
  double rms_px = 0.0;
  std::string reason;  ///< "", "BOARD_NOT_FOUND", "HIGH_ERROR"
};

/// A stored stereo calibration: the numbers (for the wire) and the calibration file's text
/// (vision::calibration_to_string, what the pipeline is built from).
struct StoredCalibration {
  std::string id;  ///< "calibration-<n>"
  std::string name;
  std::string source;  ///< "images", "capture"
  std::int64_t created_unix_ms = 0;
  bool active = false;
  int image_width = 0;
  int image_height = 0;
  std::array<double, 9> k1{}, k2{}, r{};
  std::vector<double> d1, d2;
  std::array<double, 3> t_mm{};
  double baseline_mm = 0.0;
  double rms_px = 0.0;
  ChessboardSpec board;
  std::vector<CalibrationViewReport> views;
  std::string calibration_yaml;
  std::string file_path;  ///< where the daemon wrote the file (empty: not written)
};

struct CalibrateCameraOutcome {
  StoredCalibration calibration;
  std::string operation_id;
};

}  // namespace spg::domain
