#pragma once
// The replay driver: plays a recorded sweep through the real pipeline.
//
// Recording: either a CSV file (one row per pressure step; header naming at least
//   pressure_kpa,left_cam1_u,left_cam1_v,left_cam2_u,left_cam2_v,
//   right_cam1_u,right_cam1_v,right_cam2_u,right_cam2_v
// in any order; optionally the eight object-edge columns left_edge_cam1_u ... right_edge_cam2_v
// (all eight empty in a row: no edges at that step);
// '#' lines are comments; other columns are ignored; pixels are in undistorted images), or a folder
// of stereo images named <pressure>kpa.png (side-by-side pair, split in halves) or
// <pressure>kpa_cam1.png + <pressure>kpa_cam2.png.
// Plus a stereo calibration file (vision::calibration_from_string) and optionally the object width.
//
// set_pressure_kpa(p) selects the recorded step at p (within 0.05 kPa); a pressure that was not
// recorded fails with "PRESSURE_NOT_RECORDED" naming the recorded ones. read_pressure_kpa() returns
// the selected step's pressure; vent() selects 0 kPa; capture() returns that step's observation or
// images.
#include <string>
#include <vector>

#include "spg/drivers/driver.hpp"
#include "spg/drivers/params.hpp"

namespace spg::drivers {

/// Parameter keys: recording (CSV file or image folder, required), calibration_file (required),
/// object_width_mm (optional).
struct ReplayConfig {
  std::string recording;
  std::string calibration_file;
  double object_width_mm = kNaN;

  static ReplayConfig from_params(const DriverParams& params);
  static std::vector<std::string> keys();
};

struct ReplayStep {
  double pressure_kpa = 0.0;
  vision::StereoObservation observation;  ///< CSV recordings
  std::string cam1_path;                  ///< image recordings (cam2_path empty: side-by-side)
  std::string cam2_path;
};

/// Parses the CSV recording format. Throws InvalidArgument ("BAD_RECORDING") with the line number.
std::vector<ReplayStep> parse_replay_csv(const std::string& text);
/// Writes the CSV recording format (with edge columns when any observation has edges).
std::string write_replay_csv(const std::vector<ReplayStep>& steps, const std::string& comment = {});

class ReplayDriver final : public Driver {
 public:
  explicit ReplayDriver(ReplayConfig config);

  std::string kind() const override { return "replay"; }
  Capabilities capabilities() const override;
  std::optional<vision::StereoCalibration> calibration() const override;
  double object_width_hint_mm() const override { return config_.object_width_mm; }
  const std::vector<ReplayStep>& steps() const noexcept { return steps_; }

 protected:
  Status do_configure() override;
  Status do_activate() override;
  Status do_deactivate() override;
  Status do_set_pressure_kpa(double pressure_kpa) override;
  Result<double> do_read_pressure_kpa() override;
  Status do_vent() override;
  Result<Frame> do_capture() override;

 private:
  ReplayConfig config_;
  std::vector<ReplayStep> steps_;
  std::optional<vision::StereoCalibration> calibration_;
  bool images_ = false;
  int current_ = -1;  ///< index into steps_, -1: none selected
  double min_kpa_ = 0.0;
  double max_kpa_ = 0.0;
};

}  // namespace spg::drivers
