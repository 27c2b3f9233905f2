#include "rig_cell.hpp"

#include <sstream>
#include <stdexcept>

#include "spg/test/files.hpp"

namespace spg::test {
namespace fs = std::filesystem;

namespace {

std::string port_of(const std::string& address) { return address.substr(address.rfind(':') + 1); }

/// Starts a simulator and returns its port; throws with its log when it does not listen.
std::string start_sim(std::unique_ptr<Process>& proc, std::vector<std::string> argv,
                      const fs::path& dir, const std::string& name) {
  argv.insert(argv.end(), {"--address-file", (dir / (name + ".address")).string()});
  proc = std::make_unique<Process>(argv, SpawnOptions{dir / (name + ".log"), {}, {}});
  const std::string addr =
      wait_for_address(dir / (name + ".address"), *proc, std::chrono::seconds(60));
  if (addr.empty())
    throw std::runtime_error(name + " did not listen:\n" +
                             read_file_if_present(dir / (name + ".log")));
  return port_of(addr);
}

/// The rig's register map (modbus_rig_sim.py's docstring) as driver keys.
std::string rig_keys(const std::string& port) {
  std::ostringstream y;
  y << "  rig: modbus\n"
    << "  rig_host: 127.0.0.1\n"
    << "  rig_port: " << port << "\n"
    << "  rig_timeout_ms: 300\n"
    << "  rig_retries: 1\n"
    << "  rig_position_setpoint_register: 0\n"  // holding 0, uint16, 0.001 mm per count
    << "  rig_position_setpoint_scale: 0.001\n"
    << "  rig_position_register: 0\n"  // input 0, int16, 0.001 mm per count
    << "  rig_position_type: int16\n"
    << "  rig_position_scale: 0.001\n"
    << "  rig_force_register: 2\n"  // input 2-3, float32 N, high word first
    << "  rig_force_type: float32\n"
    << "  rig_tolerance_mm: 0.005\n"
    << "  rig_move_timeout_ms: 5000\n"
    << "  rig_poll_ms: 10\n"
    << "  rig_max_deflection_mm: 10\n";
  return y.str();
}

}  // namespace

double json_field(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return -1.0;
  const std::string rest = json.substr(at + key.size() + 4);
  if (rest.rfind("true", 0) == 0) return 1.0;
  if (rest.rfind("false", 0) == 0) return 0.0;
  return std::stod(rest);
}

RigCell::RigCell(const std::string& name, const std::vector<std::string>& reg_args,
                 const std::vector<std::string>& rig_args, const std::string& driver_keys)
    : dir_("spg-rig-" + name) {
  const fs::path d = dir_.path();
  write_file(d / "reg_control.json", "{}");
  rig_control("{}");
  std::vector<std::string> reg{SPG_TEST_PYTHON, SPG_TEST_MODBUS_SIM,
                               "--control",     (d / "reg_control.json").string(),
                               "--state",       (d / "reg_state.json").string()};
  reg.insert(reg.end(), reg_args.begin(), reg_args.end());
  const std::string reg_port = start_sim(reg_, reg, d, "regulator");
  std::vector<std::string> rig{
      SPG_TEST_PYTHON,     SPG_TEST_RIG_SIM,
      "--control",         (d / "rig_control.json").string(),
      "--state",           (d / "rig_state.json").string(),
      "--table",           (data_dir() / "spa_calibration_srt_m3064.csv").string(),
      "--regulator-state", (d / "reg_state.json").string()};
  rig.insert(rig.end(), rig_args.begin(), rig_args.end());
  const std::string rig_port = start_sim(rig_, rig, d, "rig");

  std::string yaml = SimCell::config(d, std::stoi(reg_port), "");
  const std::string anchor = "  kind: hardware\n";
  yaml.insert(yaml.find(anchor) + anchor.size(), rig_keys(rig_port) + driver_keys);
  write_file(d / "spgd.yaml", yaml);
  spgd_ = std::make_unique<Process>(
      std::vector<std::string>{SPG_TEST_SPGD, "--config", (d / "spgd.yaml").string(),
                               "--address-file", (d / "spgd.address").string()},
      SpawnOptions{d / "spgd.log", {}, {}});
  const std::string addr = wait_for_address(d / "spgd.address", *spgd_, std::chrono::seconds(60));
  if (addr.empty()) throw std::runtime_error("spgd did not serve:\n" + spgd_log());
  client_ = std::make_unique<client::Client>(
      client::ClientOptions{addr, std::chrono::milliseconds(60000)});
}

RigCell::~RigCell() {
  client_.reset();
  if (spgd_) spgd_->stop();
  if (rig_) rig_->stop();
  if (reg_) reg_->stop();
}

void RigCell::rig_control(const std::string& json) {
  const fs::path tmp = dir_.path() / "rig_control.json.tmp";
  write_file(tmp, json);
  fs::rename(tmp, dir_.path() / "rig_control.json");
}

RigState RigCell::rig_state() const {
  const std::string j = read_file_if_present(dir_.path() / "rig_state.json");
  RigState s;
  if (j.empty()) return s;
  s.setpoint_mm = json_field(j, "setpoint_mm");
  s.position_mm = json_field(j, "position_mm");
  s.moves = static_cast<int>(json_field(j, "moves"));
  s.force_reads = static_cast<int>(json_field(j, "force_reads"));
  s.listening = json_field(j, "listening") > 0.5;
  return s;
}

SimState RigCell::regulator_state() const {
  const std::string j = read_file_if_present(dir_.path() / "reg_state.json");
  SimState s;
  if (j.empty()) return s;
  s.setpoint_kpa = json_field(j, "setpoint_kpa");
  s.pressure_kpa = json_field(j, "pressure_kpa");
  s.vent = json_field(j, "vent") > 0.5;
  s.writes = static_cast<int>(json_field(j, "writes"));
  s.vents = static_cast<int>(json_field(j, "vents"));
  s.listening = json_field(j, "listening") > 0.5;
  return s;
}

std::string RigCell::spgd_log() const { return read_file_if_present(dir_.path() / "spgd.log"); }

}  // namespace spg::test
