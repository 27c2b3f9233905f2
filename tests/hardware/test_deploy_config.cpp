// deploy/spgd-hardware.yaml loads through the daemon's configuration parser and builds the
// hardware driver it describes (without connecting: nothing listens in the test).
#include <gtest/gtest.h>

#include "spg/drivers/factory.hpp"
#include "spg/server/config.hpp"

namespace spg::server {
namespace {

TEST(DeployHardwareConfig, LoadsAndBuildsTheHardwareDriver) {
  const DaemonConfig c =
      load_config(std::string(SPG_TEST_SOURCE_DIR) + "/deploy/spgd-hardware.yaml");
  EXPECT_EQ(c.driver_kind, "hardware");
  EXPECT_EQ(c.listen.rfind("127.0.0.1:", 0), 0u);
  EXPECT_EQ(c.driver_params.at("regulator_host"), "127.0.0.1");
  drivers::DriverParams p;
  for (const auto& [k, v] : c.driver_params) p.set(k, v);
  const auto d = drivers::make_driver(c.driver_kind, p);
  EXPECT_EQ(d->state(), drivers::DriverState::kUnconfigured);
  const auto caps = d->capabilities();
  EXPECT_FALSE(caps.has_camera);
  EXPECT_FALSE(caps.has_rig);
  EXPECT_FALSE(caps.per_side_pressure);
  EXPECT_DOUBLE_EQ(d->limits().max_kpa, 90.0);
  EXPECT_NE(caps.description.find("modbus tcp 127.0.0.1:502 unit 1"), std::string::npos)
      << caps.description;
  EXPECT_LE(c.safety.max_pressure_kpa, d->limits().max_kpa);
}

}  // namespace
}  // namespace spg::server
