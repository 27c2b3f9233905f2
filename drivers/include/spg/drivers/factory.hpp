#pragma once
// Drivers are selected by name from the daemon's configuration through this one factory.
//
// Parameters common to every kind (the factory applies them; they can only narrow the device's
// range): `limit_min_kpa`, `limit_max_kpa`. The hard limits are enforced inside Driver itself
// (see driver.hpp), so no caller can command beyond them.
// Per-kind parameters: docs/drivers.md (mock: MockConfig, replay: ReplayConfig);
// hardware: docs/hardware.md.
#include <memory>
#include <string>
#include <vector>

#include "spg/drivers/driver.hpp"
#include "spg/drivers/params.hpp"

namespace spg::drivers {

/// The kinds make_driver knows: {"mock", "replay", "hardware"}.
std::vector<std::string> known_driver_kinds();

/// Builds an unconfigured driver. Throws spg::InvalidArgument: "UNKNOWN_DRIVER" (naming the known
/// kinds), "UNKNOWN_PARAMETER", "INVALID_PARAMETER", "MISSING_PARAMETER" (naming the key).
/// Call configure() and activate() on the result.
std::unique_ptr<Driver> make_driver(const std::string& kind, const DriverParams& params);

}  // namespace spg::drivers
