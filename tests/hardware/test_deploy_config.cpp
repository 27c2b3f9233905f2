// deploy/spgd-hardware.yaml and deploy/spgd-hbv.yaml load through the daemon's configuration
// parser and build the hardware driver they describe (without connecting or opening a device:
// nothing listens in the test, and the camera opens at configure).
#include <gtest/gtest.h>

#include "spg/drivers/camera.hpp"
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

TEST(DeployHardwareConfig, TheHbvExampleIsTheStudysCameraAndAModbusTcpRegulator) {
  const DaemonConfig c = load_config(std::string(SPG_TEST_SOURCE_DIR) + "/deploy/spgd-hbv.yaml");
  EXPECT_EQ(c.driver_kind, "hardware");
  EXPECT_EQ(c.listen.rfind("127.0.0.1:", 0), 0u);
  drivers::DriverParams p;
  for (const auto& [k, v] : c.driver_params) p.set(k, v);
  // The HBV OV9732: one device, 2560x720 side by side MJPG at 30 FPS, two 1280x720 views.
  const auto cam = drivers::CameraConfig::from_params(p);
  EXPECT_EQ(cam.layout, drivers::CameraLayout::kSideBySide);
  EXPECT_EQ(cam.width, 2560);
  EXPECT_EQ(cam.height, 720);
  EXPECT_EQ(cam.view_width(), 1280);
  EXPECT_DOUBLE_EQ(cam.fps, 30.0);
  EXPECT_EQ(cam.fourcc, "MJPG");
  EXPECT_FALSE(cam.swap_views);
  EXPECT_TRUE(cam.calibration_file.empty());

  const auto d = drivers::make_driver(c.driver_kind, p);
  EXPECT_EQ(d->state(), drivers::DriverState::kUnconfigured);
  const auto caps = d->capabilities();
  EXPECT_TRUE(caps.has_camera);
  EXPECT_FALSE(caps.has_rig);
  EXPECT_NE(caps.description.find("modbus tcp 127.0.0.1:502 unit 1"), std::string::npos)
      << caps.description;
  EXPECT_NE(caps.description.find("uvc /dev/spg-stereo 2560x720 side-by-side MJPG 30 fps"),
            std::string::npos)
      << caps.description;
  EXPECT_DOUBLE_EQ(d->limits().max_kpa, 90.0);
  EXPECT_LE(c.safety.max_pressure_kpa, d->limits().max_kpa);
  EXPECT_EQ(c.calibration_dir, "/var/lib/spgd/calibrations");
}

}  // namespace
}  // namespace spg::server
