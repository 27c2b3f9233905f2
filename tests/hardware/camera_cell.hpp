#pragma once
// Test-only: a whole simulated cell with a camera: the Modbus regulator simulator
// (modbus_regulator_sim.py), the camera peer (camera_peer/, spg-camera-peer) following its
// pressure and serving an MJPEG stream on loopback, and spgd with driver.kind hardware reading
// both, optionally publishing on DDS (the per-test loopback config of tests/dds).
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim_cell.hpp"
#include "spg/client/client.hpp"
#include "spg/test/process.hpp"
#include "spg/test/temp_dir.hpp"

namespace spg::test {

/// One row of the peer's truth file: what one frame showed.
struct PeerTruth {
  long seq = 0;
  std::int64_t render_ns = 0;  ///< steady clock (the same clock spgd stamps frames with)
  double pressure_kpa = 0.0;   ///< the regulator simulator's true pressure the frame shows
  double deflection_mm[2] = {0.0, 0.0};  ///< left, right
  double force_n[2] = {0.0, 0.0};
  double deformation_mm[2] = {0.0, 0.0};
  double stiffness_n_per_mm[2] = {0.0, 0.0};  ///< the tube's static dB/d delta_O there
  bool touching = false;                      ///< both tips
  double mean_force() const { return (force_n[0] + force_n[1]) / 2.0; }
  double mean_deformation() const { return (deformation_mm[0] + deformation_mm[1]) / 2.0; }
  double mean_stiffness() const { return (stiffness_n_per_mm[0] + stiffness_n_per_mm[1]) / 2.0; }
};

struct CameraCellOptions {
  std::vector<std::string> sim_args;   ///< e.g. {"--tau", "0.2"}
  std::vector<std::string> peer_args;  ///< e.g. {"--object", "thick"}
  std::string extra_yaml;              ///< appended to spgd's configuration
  std::string camera_yaml;             ///< extra driver lines, e.g. "  camera.fps: 10\n"
  /// camera.frame_timeout_ms: the peer renders 2560x720 pairs at up to 15 fps, but on a loaded
  /// machine a frame can take over a second.
  int frame_timeout_ms = 5000;
  /// Non-empty: telemetry on this Cyclone DDS config file with this gripper id.
  std::filesystem::path dds_config;
  std::string gripper_id = "spg-camera-cell";
};

class CameraCell {
 public:
  explicit CameraCell(const std::string& name, CameraCellOptions options = {});
  ~CameraCell();

  client::Client& client() { return *client_; }
  SimState sim_state() const;
  /// Writes the regulator simulator's / the peer's control file (JSON), atomically.
  void sim_control(const std::string& json);
  void peer_control(const std::string& json);
  /// Stops the camera peer (SIGTERM: it closes its connections) / starts it again on its port
  /// (one below the ephemeral range, so that no other process takes it meanwhile).
  void stop_peer();
  void start_peer();
  /// Every frame the peer rendered so far (all its runs).
  std::vector<PeerTruth> truth() const;
  std::string spgd_log() const;
  std::string peer_log() const;
  std::filesystem::path path(const std::string& name) const { return dir_.path() / name; }
  /// A child with this cell's DDS environment (stdout to <name>.out).
  Process spawn(const std::vector<std::string>& argv, const std::string& name) const;
  /// Keeps the directory (logs, truth) after the test; done by itself when the test failed.
  void keep() { dir_.keep(); }

 private:
  std::string spgd_config(int sim_port) const;

  TempDir dir_;
  CameraCellOptions options_;
  int peer_port_ = 0;
  std::unique_ptr<Process> sim_;
  std::unique_ptr<Process> peer_;
  std::unique_ptr<Process> spgd_;
  std::unique_ptr<client::Client> client_;
};

/// How a sweep that was interrupted ended.
struct InterruptedSweep {
  bool reached_third_step = false;  ///< the interruption came while step 3 (or later) settled
  grpc::StatusCode code = grpc::StatusCode::OK;
  std::string reason;
};

/// Fits the SPA model from the study's calibration table and makes it active.
void fit_table_model(client::Client& c);

/// Runs a six-step sweep (0 to 100 kPa, held between steps) on its own thread, calls `interrupt`
/// once its third step is settling (or when the sweep ended before that), and returns how the
/// sweep ended (waiting at most 60 s for each).
InterruptedSweep sweep_interrupted_at_third_step(client::Client& c,
                                                 const std::function<void()>& interrupt);

}  // namespace spg::test
