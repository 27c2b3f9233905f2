#include "spg/drivers/factory.hpp"

#include <algorithm>

#include "spg/core/error.hpp"
#include "spg/drivers/hardware.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/drivers/replay.hpp"

namespace spg::drivers {

namespace {
const std::vector<std::string> kCommonKeys = {"limit_min_kpa", "limit_max_kpa"};

DriverParams without_common(const DriverParams& params) {
  DriverParams out;
  for (const auto& kv : params.values()) {
    if (std::find(kCommonKeys.begin(), kCommonKeys.end(), kv.first) == kCommonKeys.end()) {
      out.set(kv.first, kv.second);
    }
  }
  return out;
}
}  // namespace

std::vector<std::string> known_driver_kinds() { return {"mock", "replay", "hardware"}; }

std::unique_ptr<Driver> make_driver(const std::string& kind, const DriverParams& params) {
  const DriverParams own = without_common(params);
  std::unique_ptr<Driver> driver;
  if (kind == "mock") {
    driver = std::make_unique<MockDriver>(MockConfig::from_params(own));
  } else if (kind == "replay") {
    driver = std::make_unique<ReplayDriver>(ReplayConfig::from_params(own));
  } else if (kind == "hardware") {
    driver = make_hardware_driver(own);
  } else {
    std::string known;
    for (const auto& k : known_driver_kinds()) {
      known += (known.empty() ? "" : ", ") + k;
    }
    throw InvalidArgument("UNKNOWN_DRIVER", "unknown driver kind '" + kind + "'; known: " + known);
  }
  const PressureLimits caps = driver->limits();
  const double lo = params.get_double("limit_min_kpa", caps.min_kpa);
  const double hi = params.get_double("limit_max_kpa", caps.max_kpa);
  if (lo > hi) {
    throw InvalidArgument("INVALID_PARAMETER",
                          "parameter 'limit_min_kpa' is above 'limit_max_kpa'");
  }
  if (Status s = driver->narrow_pressure_limits(lo, hi); !s.ok) {
    throw InvalidArgument("INVALID_PARAMETER",
                          "parameters 'limit_min_kpa'/'limit_max_kpa': " + s.detail);
  }
  return driver;
}

}  // namespace spg::drivers
