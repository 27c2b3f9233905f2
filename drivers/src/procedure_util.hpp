#pragma once
// Private helpers of the sweep and rig procedures.
#include <string>
#include <vector>

#include "spg/drivers/sweep.hpp"

namespace spg::drivers::detail {

/// "12.5 kPa"
std::string kp(double pressure_kpa);
/// Throws Cancelled("CANCELLED") when the caller asks.
void check_cancel(const CancelFn& cancelled, const std::string& where);
/// Throws InvalidArgument("INVALID_PLAN") for an unusable settle rule.
void check_rule(const SettleRule& rule);
/// Throws InvalidArgument("PRESSURE_OUT_OF_LIMITS") naming a planned pressure beyond the limits.
void check_pressures(const Driver& driver, const std::vector<double>& pressures_kpa);
/// Throws FailedPrecondition("NOT_ACTIVE") or Unavailable(<error reason>) in kError.
void check_active(const Driver& driver);

/// Runs body; vents the driver whatever happens (and rethrows).
template <class F>
auto vent_on_exit(Driver& driver, F&& body) -> decltype(body()) {
  try {
    return body();
  } catch (...) {
    driver.vent();
    throw;
  }
}

}  // namespace spg::drivers::detail
