#include <gtest/gtest.h>

#include <string>

#include "spg/server/config.hpp"

namespace spg::server {
namespace {

std::string key_of_error(const std::string& yaml) {
  try {
    parse_config(yaml, "/base");
  } catch (const ConfigError& e) {
    return e.key();
  }
  return "(no error)";
}

TEST(Config, EmptyDocumentGivesDefaults) {
  const DaemonConfig c = parse_config("", "/base");
  EXPECT_EQ(c.listen, "127.0.0.1:50051");
  EXPECT_EQ(c.driver_kind, "mock");
  EXPECT_EQ(c.storage_path, "/base/spgd.db");
  EXPECT_DOUBLE_EQ(c.safety.max_pressure_kpa, 100.0);
}

TEST(Config, ReadsEveryDocumentedKey) {
  const DaemonConfig c = parse_config(R"(
listen: 127.0.0.1:0
gripper_id: cell-7
storage: {path: data/spgd.db, templates: /abs/t.csv}
driver: {kind: replay, recording: rec.csv, calibration: cal.yaml, object_width_mm: 20.9}
safety: {min_pressure_kpa: 0, max_pressure_kpa: 80, max_sweep_steps: 20,
         closed_loop_max_iterations: 5, max_closed_loop_step_kpa: 4}
sensing: {settle_consecutive_reads: 3, settle_tolerance_kpa: 0.2, settle_timeout_ms: 100, frames_per_step: 3}
telemetry: {enabled: true, domain_id: 7, config: dds.xml, state_rate_hz: 20}
log: {level: debug}
)",
                                      "/etc/spg");
  EXPECT_EQ(c.listen, "127.0.0.1:0");
  EXPECT_EQ(c.gripper_id, "cell-7");
  EXPECT_EQ(c.storage_path, "/etc/spg/data/spgd.db");
  EXPECT_EQ(c.templates_path, "/abs/t.csv");
  EXPECT_EQ(c.driver_kind, "replay");
  EXPECT_EQ(c.driver_params.at("recording"), "/etc/spg/rec.csv");
  EXPECT_EQ(c.driver_params.at("calibration"), "/etc/spg/cal.yaml");
  EXPECT_EQ(c.driver_params.at("object_width_mm"), "20.9");
  EXPECT_EQ(c.driver_params.count("kind"), 0u);
  EXPECT_DOUBLE_EQ(c.safety.max_pressure_kpa, 80.0);
  EXPECT_EQ(c.safety.max_sweep_steps, 20u);
  EXPECT_EQ(c.safety.closed_loop_max_iterations, 5u);
  EXPECT_EQ(c.sensing.frames_per_step, 3u);
  EXPECT_EQ(c.sensing.settle_consecutive_reads, 3u);
  EXPECT_EQ(c.sensing.settle_timeout_ms, 100u);
  EXPECT_TRUE(c.telemetry.enabled);
  EXPECT_EQ(c.telemetry.domain_id, 7u);
  EXPECT_EQ(c.telemetry.cyclone_config, "/etc/spg/dds.xml");
  EXPECT_DOUBLE_EQ(c.telemetry.state_rate_hz, 20.0);
  EXPECT_EQ(c.log_level, "debug");
}

TEST(Config, ErrorsNameTheKey) {
  EXPECT_EQ(key_of_error("listen: nonsense"), "listen");
  EXPECT_EQ(key_of_error("listen: 127.0.0.1:99999"), "listen");
  EXPECT_EQ(key_of_error("gripper_id: ''"), "gripper_id");
  EXPECT_EQ(key_of_error("storage: {path: ''}"), "storage.path");
  EXPECT_EQ(key_of_error("storage: 3"), "storage");
  EXPECT_EQ(key_of_error("driver: {kind: mock, object: banana}"), "driver.object");
  EXPECT_EQ(key_of_error("driver: {kind: mock, object: [a, b]}"), "driver.object");
  EXPECT_EQ(key_of_error("safety: {max_pressure_kpa: .nan}"), "safety.max_pressure_kpa");
  EXPECT_EQ(key_of_error("safety: {max_pressure_kpa: abc}"), "safety.max_pressure_kpa");
  EXPECT_EQ(key_of_error("safety: {min_pressure_kpa: 50, max_pressure_kpa: 40}"),
            "safety.max_pressure_kpa");
  EXPECT_EQ(key_of_error("safety: {max_sweep_steps: 2.5}"), "safety.max_sweep_steps");
  EXPECT_EQ(key_of_error("telemetry: {enabled: maybe}"), "telemetry.enabled");
  EXPECT_EQ(key_of_error("telemetry: {enabled: true}"), "telemetry.config");
  EXPECT_EQ(key_of_error("telemetry: {state_rate_hz: -1}"), "telemetry.state_rate_hz");
  EXPECT_EQ(key_of_error("log: {level: loud}"), "log.level");
  EXPECT_EQ(key_of_error("listne: 127.0.0.1:1"), "listne");
  EXPECT_EQ(key_of_error("safety: {max_presure_kpa: 1}"), "safety.max_presure_kpa");
  EXPECT_EQ(key_of_error("listen: [unclosed"), "(document)");
  EXPECT_EQ(key_of_error("- a\n- b\n"), "(document)");
}

TEST(Config, MessageContainsKeyAndValue) {
  try {
    parse_config("safety: {max_pressure_kpa: 500}");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("safety.max_pressure_kpa"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("500"), std::string::npos);
  }
}

TEST(Config, MissingFileIsAConfigError) {
  EXPECT_THROW(load_config("/nonexistent/spgd.yaml"), ConfigError);
}

TEST(Config, ShippedDefaultParses) {
  const DaemonConfig c = load_config(std::string(SPG_TEST_DATA) + "/../../deploy/spgd.yaml");
  EXPECT_EQ(c.listen, "127.0.0.1:50051");
  EXPECT_EQ(c.driver_kind, "mock");
  EXPECT_EQ(c.driver_params.count("time_scale"), 1u);
  EXPECT_FALSE(c.telemetry.cyclone_config.empty());
}

}  // namespace
}  // namespace spg::server
