#include "sim_cell.hpp"

#include <sstream>
#include <stdexcept>
#include <thread>

#include "spg/test/files.hpp"

namespace spg::test {
namespace fs = std::filesystem;

bool eventually(const std::function<bool()>& pred, std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

std::string SimCell::config(const fs::path& dir, int port, const std::string& extra_yaml) {
  std::ostringstream y;
  y << "listen: 127.0.0.1:0\n"
    << "storage:\n  path: " << (dir / "spg.db").string() << "\n"
    << "driver:\n"
    << "  kind: hardware\n"
    << "  regulator_host: 127.0.0.1\n"
    << "  regulator_port: " << port << "\n"
    << "  regulator_timeout_ms: 300\n"
    << "  regulator_retries: 1\n"
    << "  regulator_setpoint_register: 0\n"  // holding 0, uint16, 0.1 kPa per count
    << "  regulator_setpoint_scale: 0.1\n"
    << "  regulator_pressure_register: 2\n"  // input 2-3, float32 kPa, high word first
    << "  regulator_pressure_type: float32\n"
    << "  regulator_vent_coil: 0\n"
    << "  regulator_status_register: 10\n"
    << "  regulator_alarm_bits: \"0:OVERPRESSURE,1:SUPPLY_LOW\"\n"
    << "telemetry:\n  enabled: false\n"
    << "log:\n  level: info\n"
    << extra_yaml;
  return y.str();
}

SimCell::SimCell(const std::string& name, const std::vector<std::string>& sim_args,
                 const std::string& extra_yaml)
    : dir_("spg-hw-" + name) {
  const fs::path d = dir_.path();
  control("{}");
  std::vector<std::string> argv{SPG_TEST_PYTHON,  SPG_TEST_MODBUS_SIM,
                                "--address-file", (d / "sim.address").string(),
                                "--control",      (d / "control.json").string(),
                                "--state",        (d / "state.json").string()};
  argv.insert(argv.end(), sim_args.begin(), sim_args.end());
  sim_ = std::make_unique<Process>(argv, SpawnOptions{d / "sim.log", {}, {}});
  const std::string sim_addr = wait_for_address(d / "sim.address", *sim_, std::chrono::seconds(60));
  if (sim_addr.empty())
    throw std::runtime_error("simulator did not listen:\n" + read_file_if_present(d / "sim.log"));
  const int port = std::stoi(sim_addr.substr(sim_addr.rfind(':') + 1));
  write_file(d / "spgd.yaml", config(d, port, extra_yaml));
  spgd_ = std::make_unique<Process>(
      std::vector<std::string>{SPG_TEST_SPGD, "--config", (d / "spgd.yaml").string(),
                               "--address-file", (d / "spgd.address").string()},
      SpawnOptions{d / "spgd.log", {}, {}});
  const std::string addr = wait_for_address(d / "spgd.address", *spgd_, std::chrono::seconds(60));
  if (addr.empty()) throw std::runtime_error("spgd did not serve:\n" + spgd_log());
  client_ = std::make_unique<client::Client>(
      client::ClientOptions{addr, std::chrono::milliseconds(60000)});
}

SimCell::~SimCell() {
  client_.reset();
  if (spgd_) spgd_->stop();
  if (sim_) sim_->stop();
}

void SimCell::control(const std::string& json) {
  const fs::path tmp = dir_.path() / "control.json.tmp";
  write_file(tmp, json);
  fs::rename(tmp, dir_.path() / "control.json");
}

namespace {
double field(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return -1.0;
  const std::string rest = json.substr(at + key.size() + 4);
  if (rest.rfind("true", 0) == 0) return 1.0;
  if (rest.rfind("false", 0) == 0) return 0.0;
  return std::stod(rest);
}
}  // namespace

SimState SimCell::sim_state() const {
  return parse_sim_state(read_file_if_present(dir_.path() / "state.json"));
}

SimState parse_sim_state(const std::string& j) {
  SimState s;
  if (j.empty()) return s;
  s.setpoint_kpa = field(j, "setpoint_kpa");
  s.pressure_kpa = field(j, "pressure_kpa");
  s.vent = field(j, "vent") > 0.5;
  s.writes = static_cast<int>(field(j, "writes"));
  s.vents = static_cast<int>(field(j, "vents"));
  s.listening = field(j, "listening") > 0.5;
  s.stuck = field(j, "stuck") > 0.5;
  s.exception = static_cast<int>(field(j, "exception"));
  s.delay_ms = static_cast<int>(field(j, "delay_ms"));
  return s;
}

std::string SimCell::spgd_log() const { return read_file_if_present(dir_.path() / "spgd.log"); }

}  // namespace spg::test
