#pragma once
// Test-only: the Modbus regulator simulator (modbus_regulator_sim.py, pymodbus) as its own process
// and spgd with driver.kind hardware pointed at it, both through the shared process harness.
#include <filesystem>
#include <memory>
#include <string>

#include "spg/client/client.hpp"
#include "spg/test/process.hpp"
#include "spg/test/temp_dir.hpp"

namespace spg::test {

/// What the simulator last wrote to its state file.
struct SimState {
  double setpoint_kpa = -1.0;
  double pressure_kpa = -1.0;
  bool vent = false;
  int writes = 0;
  int vents = 0;
  bool listening = false;
  bool stuck = false;
  int exception = 0;
  int delay_ms = 0;
};

/// The simulator's state file's text as a SimState (fields absent: their defaults, -1 for the
/// numbers).
SimState parse_sim_state(const std::string& json);

class SimCell {
 public:
  /// Starts the simulator (`sim_args` appended, e.g. "--tau 1") and spgd on it.
  explicit SimCell(const std::string& name, const std::vector<std::string>& sim_args = {},
                   const std::string& extra_yaml = "");
  ~SimCell();

  /// Writes the simulator's control file (JSON), atomically.
  void control(const std::string& json);
  SimState sim_state() const;
  client::Client& client() { return *client_; }
  std::string spgd_log() const;
  /// The spgd configuration it was started with.
  static std::string config(const std::filesystem::path& dir, int port,
                            const std::string& extra_yaml);

 private:
  TempDir dir_;
  std::unique_ptr<Process> sim_;
  std::unique_ptr<Process> spgd_;
  std::unique_ptr<client::Client> client_;
};

/// Polls `pred` every 20 ms for at most `limit`; true once it held.
bool eventually(const std::function<bool()>& pred, std::chrono::milliseconds limit);

}  // namespace spg::test
