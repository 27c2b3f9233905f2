#include "daemon.hpp"

#include <signal.h>

#include <sstream>
#include <stdexcept>

namespace spg::test {
namespace fs = std::filesystem;

DaemonOptions DaemonOptions::for_object(const std::string& object, double time_scale) {
  DaemonOptions o;
  o.driver["object"] = object;
  // The job tests check the daemon end to end against a truth they compute exactly (truth.cpp:
  // an in-test mock with these parameters, at static equilibrium), so they run the mock of the
  // first release: the per-pressure lines as finger truth, no creep or hysteresis, the
  // renderer's own calibration, 0.1 px noise. The mock's independent truth (the defaults) and
  // the honest accuracy against it are measured by tests/accuracy (docs/accuracy.md) and
  // tests/drivers (test_mock_truth.cpp).
  o.driver["finger_truth"] = "lines";
  o.driver["object_creep"] = "0";
  o.driver["object_hysteresis"] = "0";
  o.driver["calibration_error"] = "0";
  o.driver["pixel_noise_px"] = "0.1";
  std::ostringstream ts;
  ts << time_scale;
  o.driver["time_scale"] = ts.str();
  return o;
}

std::string Daemon::config_yaml(const fs::path& dir, const DaemonOptions& o) {
  std::ostringstream y;
  y << "listen: 127.0.0.1:0\n"
    << "gripper_id: test-gripper\n"
    << "storage:\n  path: " << (dir / "spg.db").string() << "\n"
    << "driver:\n  kind: mock\n";
  for (const auto& kv : o.driver) y << "  " << kv.first << ": " << kv.second << "\n";
  y << "telemetry:\n  enabled: false\n"
    << "log:\n  level: info\n"
    << o.extra_yaml;
  return y.str();
}

Daemon::Daemon(const fs::path& dir, const DaemonOptions& options)
    : dir_(dir), address_file_(dir / "spgd.address"), log_file_(dir / "spgd.log") {
  write_file(dir / "spgd.yaml", config_yaml(dir, options));
  start();
}

Daemon::~Daemon() { stop(); }

std::string Daemon::log() const { return read_file_if_present(log_file_); }

void Daemon::start() {
  std::error_code ec;
  fs::remove(address_file_, ec);
  address_.clear();
  process_ = std::make_unique<Process>(
      std::vector<std::string>{spgd_path(), "--config", (dir_ / "spgd.yaml").string(),
                               "--address-file", address_file_.string()},
      SpawnOptions{log_file_, {}, {}});
  address_ = wait_for_address(address_file_, *process_, std::chrono::seconds(30));
  if (!address_.empty()) return;
  const ExitStatus s = process_->stop();
  throw std::runtime_error("spgd did not serve (" + s.describe() + "):\n" + log());
}

int Daemon::stop() { return process_ ? process_->stop().exit_code() : -1; }

int Daemon::kill() {
  if (!process_) return -1;
  if (process_->running()) ::kill(process_->pid(), SIGKILL);
  return process_->wait(std::chrono::seconds(10)).exit_code();
}

void Daemon::restart() {
  stop();
  start();
}

std::string spgd_path() { return SPG_TEST_SPGD; }
std::string spgctl_path() { return SPG_TEST_SPGCTL; }
fs::path source_dir() { return SPG_TEST_SOURCE_DIR; }

}  // namespace spg::test
