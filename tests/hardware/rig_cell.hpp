#pragma once
// Test-only: a whole calibration cell out of processes: the Modbus regulator simulator
// (modbus_regulator_sim.py), the rig simulator (modbus_rig_sim.py: a linear stage and a load cell
// reading the study's raw calibration table at the regulator's true pressure) and spgd with
// driver.kind hardware, rig: modbus, pointed at both.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sim_cell.hpp"

namespace spg::test {

/// What the rig simulator last wrote to its state file.
struct RigState {
  double setpoint_mm = -1.0;
  double position_mm = -1.0;
  int moves = 0;
  int force_reads = 0;
  bool listening = false;
};

class RigCell {
 public:
  /// `reg_args` / `rig_args` are appended to the simulators' command lines, `driver_keys` (YAML
  /// lines under `driver:`) to spgd's driver section.
  RigCell(const std::string& name, const std::vector<std::string>& reg_args,
          const std::vector<std::string>& rig_args, const std::string& driver_keys = "");
  ~RigCell();

  /// Writes the rig simulator's control file (JSON), atomically.
  void rig_control(const std::string& json);
  RigState rig_state() const;
  SimState regulator_state() const;
  client::Client& client() { return *client_; }
  std::string spgd_log() const;

 private:
  TempDir dir_;
  std::unique_ptr<Process> reg_;
  std::unique_ptr<Process> rig_;
  std::unique_ptr<Process> spgd_;
  std::unique_ptr<client::Client> client_;
};

/// A JSON number or boolean field of a flat state file ("key": value); -1 when absent.
double json_field(const std::string& json, const std::string& key);

}  // namespace spg::test
