// Modbus RTU end to end: socat makes a pseudo-terminal pair that stands for the RS-485 line; the
// regulator simulator serves Modbus RTU on one end with pymodbus's serial server
// (modbus_rtu_sim.py), and the hardware driver's RTU configuration names the other end. A set-point
// / read / vent round trip through the driver, then a grasp by pressure through spgd. Every
// process (socat, simulator, spgd) is the test's own and is stopped by its pid.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "hardware_test_util.hpp"
#include "sim_cell.hpp"
#include "spg/drivers/factory.hpp"
#include "spg/test/files.hpp"
#include "spg/test/process.hpp"
#include "spg/test/temp_dir.hpp"

namespace spg::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

/// The simulator's map (modbus_regulator_sim.py) on an RTU line at 19200 8E1, unit 7.
std::map<std::string, std::string> rtu_keys(const fs::path& device) {
  return {{"regulator_transport", "rtu"},
          {"regulator_device", device.string()},
          {"regulator_baud", "19200"},
          {"regulator_parity", "E"},
          {"regulator_unit_id", "7"},
          {"regulator_timeout_ms", "300"},
          {"regulator_retries", "1"},
          {"regulator_setpoint_register", "0"},
          {"regulator_setpoint_scale", "0.1"},
          {"regulator_pressure_register", "2"},
          {"regulator_pressure_type", "float32"},
          {"regulator_vent_coil", "0"},
          {"regulator_status_register", "10"},
          {"regulator_alarm_bits", "0:OVERPRESSURE,1:SUPPLY_LOW"}};
}

/// socat's pty pair and the RTU simulator on its first end. A pty has no parity bit: the driver's
/// 8E1 is set and ignored; pyserial's asyncio transport refuses parity on a pty (EINVAL), so the
/// simulator's end is opened 8N1.
class RtuLine {
 public:
  explicit RtuLine(const std::string& name) : dir_("spg-rtu-" + name) {
    const fs::path d = dir_.path();
    write_file(d / "control.json", "{}");
    socat_ = std::make_unique<Process>(
        std::vector<std::string>{SPG_TEST_SOCAT, "-d", "-d",
                                 "pty,raw,echo=0,link=" + (d / "tty-sim").string(),
                                 "pty,raw,echo=0,link=" + (d / "tty-spgd").string()},
        SpawnOptions{d / "socat.log", {}, {}});
    if (!wait_for_text(d / "socat.log", "starting data transfer loop", *socat_, 20s))
      throw std::runtime_error("socat gave no pty pair:\n" + read_file_if_present(d / "socat.log"));
    sim_ = std::make_unique<Process>(
        std::vector<std::string>{
            SPG_TEST_PYTHON, SPG_TEST_RTU_SIM, "--device", (d / "tty-sim").string(), "--baud",
            "19200", "--parity", "N", "--ready-file", (d / "sim.ready").string(), "--control",
            (d / "control.json").string(), "--state", (d / "state.json").string(), "--tau", "0.1"},
        SpawnOptions{d / "sim.log", {}, {}});
    if (wait_for_address(d / "sim.ready", *sim_, 60s).empty())
      throw std::runtime_error("the RTU simulator did not open its end:\n" +
                               read_file_if_present(d / "sim.log"));
  }
  ~RtuLine() {
    if (sim_) sim_->stop();
    if (socat_) socat_->stop();
  }
  fs::path device() const { return dir_.path() / "tty-spgd"; }
  const fs::path& dir() const { return dir_.path(); }
  SimState state() const {
    const std::string j = read_file_if_present(dir_.path() / "state.json");
    SimState s;
    const auto field = [&](const std::string& key) {
      const auto at = j.find("\"" + key + "\": ");
      if (at == std::string::npos) return -1.0;
      const std::string rest = j.substr(at + key.size() + 4);
      return rest.rfind("true", 0) == 0 ? 1.0 : rest.rfind("false", 0) == 0 ? 0.0 : std::stod(rest);
    };
    if (j.empty()) return s;
    s.setpoint_kpa = field("setpoint_kpa");
    s.pressure_kpa = field("pressure_kpa");
    s.vent = field("vent") > 0.5;
    s.writes = static_cast<int>(field("writes"));
    s.vents = static_cast<int>(field("vents"));
    return s;
  }
  std::string sim_log() const { return read_file_if_present(dir_.path() / "sim.log"); }

 private:
  TempDir dir_;
  std::unique_ptr<Process> socat_;
  std::unique_ptr<Process> sim_;
};

TEST(ModbusRtu, SetpointReadAndVentRoundTripThroughTheDriver) {
  RtuLine line("driver");
  drivers::DriverParams p;
  for (const auto& [k, v] : rtu_keys(line.device())) p.set(k, v);
  const auto d = drivers::make_driver("hardware", p);
  EXPECT_NE(d->capabilities().description.find("modbus rtu " + line.device().string() +
                                               " 19200 E81 unit 7"),
            std::string::npos)
      << d->capabilities().description;
  ASSERT_TRUE(d->configure()) << d->error_detail();
  ASSERT_TRUE(d->activate()) << d->error_detail();
  EXPECT_TRUE(
      eventually([&] { return line.state().vent && line.state().setpoint_kpa == 0.0; }, 5s));

  ASSERT_TRUE(d->set_pressure_kpa(test_key(), 35.0));
  EXPECT_TRUE(eventually(
      [&] {
        const SimState s = line.state();
        return s.setpoint_kpa == 35.0 && !s.vent;
      },
      5s));
  // The measured pressure (float32 over two registers, through the RTU framing) approaches it.
  double read = std::nan("");
  EXPECT_TRUE(eventually(
      [&] {
        const auto r = d->read_pressure_kpa();
        read = r.ok() ? r.value : std::nan("");
        return r.ok() && std::abs(read - 35.0) < 0.5;
      },
      10s))
      << "last read " << read << " kPa; " << d->error_detail();

  ASSERT_TRUE(d->vent(test_key()));
  EXPECT_TRUE(eventually(
      [&] {
        const SimState s = line.state();
        return s.vent && s.setpoint_kpa == 0.0 && s.pressure_kpa < 1.0;
      },
      10s));
  const auto after = d->read_pressure_kpa();
  ASSERT_TRUE(after.ok()) << after.status.detail;
  EXPECT_LT(after.value, 1.0);
  EXPECT_TRUE(d->deactivate());
}

TEST(ModbusRtu, SpgdGraspsByPressureThroughTheRtuLine) {
  RtuLine line("spgd");
  const fs::path d = line.dir();
  std::ostringstream y;
  y << "listen: 127.0.0.1:0\n"
    << "storage:\n  path: " << (d / "spg.db").string() << "\n"
    << "driver:\n  kind: hardware\n";
  for (const auto& [k, v] : rtu_keys(line.device())) y << "  " << k << ": \"" << v << "\"\n";
  y << "telemetry:\n  enabled: false\n";
  write_file(d / "spgd.yaml", y.str());
  Process spgd({SPG_TEST_SPGD, "--config", (d / "spgd.yaml").string(), "--address-file",
                (d / "spgd.address").string()},
               SpawnOptions{d / "spgd.log", {}, {}});
  const std::string addr = wait_for_address(d / "spgd.address", spgd, 60s);
  ASSERT_FALSE(addr.empty()) << read_file_if_present(d / "spgd.log");
  client::Client c(client::ClientOptions{addr, std::chrono::milliseconds(60000)});
  EXPECT_NE(c.get_info().driver_description().find("modbus rtu"), std::string::npos);

  v1::GraspRequest g;
  g.set_target_pressure_kpa(30.0);
  EXPECT_EQ(c.grasp(g).outcome(), v1::GRASP_OUTCOME_APPLIED);
  EXPECT_TRUE(eventually(
      [&] {
        const SimState s = line.state();
        return s.setpoint_kpa == 30.0 && !s.vent && std::abs(s.pressure_kpa - 30.0) < 0.6;
      },
      5s));
  EXPECT_NEAR(c.get_state().state().pressure_kpa(), 30.0, 0.8);
  const auto rel = c.release();
  EXPECT_NEAR(rel.pressure_kpa(), 0.0, 0.8);
  EXPECT_TRUE(
      eventually([&] { return line.state().vent && line.state().setpoint_kpa == 0.0; }, 5s));
  EXPECT_EQ(spgd.stop().exit_code(), 0) << read_file_if_present(d / "spgd.log");
}

}  // namespace
}  // namespace spg::test
