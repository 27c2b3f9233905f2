// SPA calibration on the rig (sweep.hpp): imposed deflection x pressure grid, load-cell reads.
#include <cmath>

#include "file_util.hpp"
#include "procedure_util.hpp"
#include "spg/core/error.hpp"
#include "spg/drivers/sweep.hpp"

namespace spg::drivers {

std::vector<CalibrationPoint> run_rig_calibration(
    Driver& driver, const RigCalibrationPlan& plan, const CancelFn& cancelled,
    const std::function<void(const RigProgress&)>& progress) {
  using detail::kp;
  detail::check_rule(plan.settle);
  std::vector<double> grid = plan.deflections_mm;
  if (grid.empty()) {
    for (int i = 0; i <= 40; ++i) {
      grid.push_back(0.2 * i);
    }
  }
  if (plan.pressures_kpa.empty() || plan.reads_per_point < 1 || !(plan.dwell_s >= 0.0)) {
    throw InvalidArgument("INVALID_PLAN",
                          "rig calibration needs pressures, reads_per_point >= 1, dwell >= 0");
  }
  detail::check_pressures(driver, plan.pressures_kpa);
  detail::check_active(driver);
  const Capabilities caps = driver.capabilities();
  if (!caps.has_rig) {
    throw FailedPrecondition("NO_RIG", driver.kind() + " driver has no rig");
  }
  for (double d : grid) {
    if (!std::isfinite(d) || d < 0.0 || d > caps.rig_max_deflection_mm) {
      throw InvalidArgument("INVALID_PLAN", "deflection " + format_double(d) +
                                                " mm outside the rig's [0, " +
                                                format_double(caps.rig_max_deflection_mm) + "] mm");
    }
  }
  return detail::vent_on_exit(driver, [&] {
    std::vector<CalibrationPoint> points;
    const int total = static_cast<int>(grid.size() * plan.pressures_kpa.size());
    for (double p : plan.pressures_kpa) {
      // Retract to the first grid point, then pressurise (the study moved the cell per pressure).
      if (Status s = driver.rig_move_to_mm(grid.front()); !s.ok) {
        throw Unavailable(s.reason, "rig move at " + kp(p) + ": " + s.detail);
      }
      settle_at(driver, p, plan.settle, cancelled);
      for (double d : grid) {
        detail::check_cancel(cancelled, "during rig calibration at " + kp(p));
        if (progress) {
          progress({static_cast<int>(points.size()), total, p, d});
        }
        if (Status s = driver.rig_move_to_mm(d); !s.ok) {
          throw Unavailable(
              s.reason, "rig move to " + format_double(d) + " mm at " + kp(p) + ": " + s.detail);
        }
        driver.sleep_for_s(plan.dwell_s);
        double sum = 0.0;
        for (int k = 0; k < plan.reads_per_point; ++k) {
          Result<double> f = driver.rig_read_force_n();
          if (!f.ok()) {
            throw Unavailable(f.status.reason, "load cell at " + format_double(d) + " mm, " +
                                                   kp(p) + ": " + f.status.detail);
          }
          sum += f.value;
        }
        points.push_back({d, p, sum / plan.reads_per_point});
      }
    }
    driver.rig_move_to_mm(grid.front());
    driver.vent();
    return points;
  });
}

}  // namespace spg::drivers
