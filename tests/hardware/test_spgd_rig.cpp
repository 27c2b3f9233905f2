// spgd's FitSPAModel in rig mode over gRPC with driver.kind hardware, rig: modbus: the regulator
// simulator and the rig simulator are their own processes. The rig's load cell reads the study's
// raw calibration table (Table 4, verbatim) at the stage's position and the regulator's true
// pressure, plus noise; the fitted lines are compared with plain least-squares lines through the
// same table values (computed here, not by FitSPAModel's code). And the fault: the rig dropped
// mid-fit.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <map>
#include <thread>

#include "rig_cell.hpp"
#include "spg/test/csv.hpp"

namespace spg::test {
namespace {

using namespace std::chrono_literals;
using client::RpcError;

/// Table 4 of the study: force at (deflection in 0.1 mm, pressure in kPa).
std::map<std::pair<long, long>, double> study_table() {
  const CsvTable t = read_data_csv("spa_calibration_srt_m3064.csv");
  std::map<std::pair<long, long>, double> out;
  for (std::size_t r = 0; r < t.size(); ++r)
    out[{std::lround(t.number(r, "delta_s_mm") * 10.0), std::lround(t.number(r, "pressure_kpa"))}] =
        t.number(r, "force_n");
  return out;
}

struct Line {
  double a = 0.0, b = 0.0;
};

/// Ordinary least squares through (x, y) by the textbook sums.
Line ols(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i] / n;
    my += y[i] / n;
  }
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return {sxy / sxx, my - sxy / sxx * mx};
}

v1::FitSPAModelRequest rig_fit(double d_stop, double d_step, double p_start, double p_stop,
                               double p_step) {
  v1::FitSPAModelRequest r;
  auto* g = r.mutable_rig_grid();
  g->set_deflection_start_mm(0.0);
  g->set_deflection_stop_mm(d_stop);
  g->set_deflection_step_mm(d_step);
  g->set_pressure_start_kpa(p_start);
  g->set_pressure_stop_kpa(p_stop);
  g->set_pressure_step_kpa(p_step);
  r.set_name("rig fit");
  r.set_activate(true);
  return r;
}

// Fast simulated devices: regulator tau 0.05 s, stage tau 0.03 s (the rig's default); load-cell
// noise sigma 0.003 N (the rig's default).
const std::vector<std::string> kFastRegulator = {"--tau", "0.05"};

TEST(SpgdRig, FitsTheSpaModelOnTheRigAgreeingWithTheFingerTheSimulatorUsed) {
  RigCell cell("fit", kFastRegulator, {});
  auto& c = cell.client();
  const auto info = c.get_info();
  EXPECT_TRUE(info.capabilities().calibration_rig());
  EXPECT_NE(info.driver_description().find("rig modbus tcp 127.0.0.1"), std::string::npos)
      << info.driver_description();

  // 0..8 mm in 1 mm steps (table points, away from the table's two typos at 4.8 mm / 10 kPa and
  // 7.2 mm / 50 kPa) x 20..100 kPa (no zero-force tail there): 45 points.
  const auto fit = c.fit_model(rig_fit(8.0, 1.0, 20.0, 100.0, 20.0));
  const auto& m = fit.model();
  EXPECT_EQ(m.source(), "rig");
  EXPECT_TRUE(m.active());
  ASSERT_EQ(m.lines_size(), 5) << m.DebugString();

  // Tolerance. The fitted line differs from the truth's least-squares line by the load-cell noise
  // (sigma 0.003 N over 9 points at 0..8 mm: Sxx = 60 mm^2, so se(a) = sigma / sqrt(Sxx) =
  // 0.00039 N/mm, se(b) = sigma * sqrt(1/9 + 16/60) = 0.0018 N) and by what the simulated devices
  // leave: the stage within 0.005 mm and the pressure within 0.01 kPa of their set-points after
  // the 0.2 s dwell (5 and 4 time constants), i.e. < 0.0005 N. Five standard errors plus that:
  const double tol_a = 5 * 0.00039 + 0.0002, tol_b = 5 * 0.0018 + 0.0005;
  const auto table = study_table();
  for (const auto& line : m.lines()) {
    const long p = std::lround(line.pressure_kpa());
    std::vector<double> x, y;
    for (long d = 0; d <= 80; d += 10) {
      bool rejected = false;
      for (const auto& r : fit.rejected_points())
        rejected |= std::lround(r.pressure_kpa()) == p && std::lround(r.deflection_mm() * 10) == d;
      if (rejected) continue;
      x.push_back(static_cast<double>(d) / 10.0);
      y.push_back(table.at({d, p}));
    }
    const Line truth = ols(x, y);
    EXPECT_EQ(line.points_used(), static_cast<int>(x.size())) << p << " kPa";
    EXPECT_NEAR(line.slope_n_per_mm(), truth.a, tol_a) << p << " kPa";
    EXPECT_NEAR(line.intercept_n(), truth.b, tol_b) << p << " kPa";
    std::printf("[ figure ] %ld kPa: a %.5f (truth %.5f) N/mm, b %.5f (truth %.5f) N, rmse %.4f\n",
                p, line.slope_n_per_mm(), truth.a, line.intercept_n(), truth.b, line.rmse_n());
  }
  EXPECT_EQ(c.get_model().id(), m.id());  // stored and active

  // After the fit: the stage back at its first grid point, the regulator vented.
  EXPECT_TRUE(eventually(
      [&] {
        const SimState s = cell.regulator_state();
        return s.vent && s.setpoint_kpa == 0.0 && std::abs(cell.rig_state().position_mm) < 0.01;
      },
      5s));
  EXPECT_EQ(c.get_state().state().kind(), v1::GRIPPER_STATE_KIND_IDLE);
}

// The rig mounted on the right finger (`rig_side: right`): a rig fit is for that finger and becomes
// its active model, the left one keeps its own; a rig fit for the left finger is refused before
// the stage moves.
TEST(SpgdRig, ARigOnTheRightFingerCalibratesTheRightFinger) {
  RigCell cell("right", kFastRegulator, {}, "  rig_side: right\n");
  auto& c = cell.client();
  EXPECT_NE(c.get_info().driver_description().find("on the right finger"), std::string::npos)
      << c.get_info().driver_description();
  const std::string left_before = c.get_model().id();

  v1::FitSPAModelRequest left = rig_fit(2.0, 1.0, 40.0, 40.0, 10.0);
  left.set_side(v1::FINGER_SIDE_LEFT);
  try {
    c.fit_model(left);
    ADD_FAILURE() << "a rig fit for the left finger was not refused";
  } catch (const RpcError& e) {
    EXPECT_EQ(e.code(), grpc::StatusCode::FAILED_PRECONDITION) << e.status_message();
    EXPECT_EQ(e.reason(), "RIG_SIDE_UNREACHABLE") << e.status_message();
  }
  EXPECT_EQ(cell.rig_state().moves, 0);

  v1::FitSPAModelRequest right = rig_fit(2.0, 1.0, 40.0, 40.0, 10.0);
  right.set_side(v1::FINGER_SIDE_RIGHT);
  const auto fit = c.fit_model(right);
  EXPECT_EQ(fit.model().source(), "rig");
  EXPECT_EQ(fit.model().lines_size(), 1);
  EXPECT_GT(cell.rig_state().moves, 0);
  const auto st = c.get_state().state();
  EXPECT_EQ(st.right_active_model_id(), fit.model().id());
  EXPECT_EQ(st.left_active_model_id(), left_before);  // the left finger keeps its model
}

TEST(SpgdRig, ARigDroppedMidFitIsUnavailableStoresNothingAndVents) {
  RigCell cell("drop", kFastRegulator, {});
  auto& c = cell.client();
  const int models_before = c.list_models().models_size();
  const std::string active_before = c.get_model().id();

  std::atomic<bool> done{false};
  std::string reason, message;
  grpc::StatusCode code = grpc::StatusCode::OK;
  std::thread fit([&] {
    try {
      c.fit_model(rig_fit(8.0, 1.0, 20.0, 100.0, 20.0));
    } catch (const RpcError& e) {
      reason = e.reason();
      message = e.status_message();
      code = e.code();
    }
    done = true;
  });
  // Mid-fit: the second pressure is being measured.
  ASSERT_TRUE(eventually([&] { return cell.rig_state().force_reads >= 12; }, 40s))
      << cell.spgd_log();
  cell.rig_control(R"({"drop": true})");
  ASSERT_TRUE(eventually([&] { return done.load(); }, 40s));
  fit.join();
  EXPECT_EQ(code, grpc::StatusCode::UNAVAILABLE) << message;
  EXPECT_EQ(reason, "DEVICE_LOST") << message;

  // Nothing stored, the active model unchanged; the daemon serves reads; the regulator vented.
  EXPECT_EQ(c.list_models().models_size(), models_before);
  EXPECT_EQ(c.get_model().id(), active_before);
  const auto st = c.get_state().state();
  EXPECT_EQ(st.kind(), v1::GRIPPER_STATE_KIND_FAULT) << st.DebugString();
  EXPECT_NE(st.last_error().find("[DEVICE_LOST]"), std::string::npos) << st.last_error();
  EXPECT_TRUE(eventually(
      [&] {
        const SimState s = cell.regulator_state();
        return s.vent && s.setpoint_kpa == 0.0 && s.pressure_kpa < 1.0;
      },
      5s))
      << "regulator not vented";

  // The rig comes back: the supervisor reconfigures the driver; a short fit works again.
  cell.rig_control("{}");
  ASSERT_TRUE(eventually([&] { return c.get_state().state().driver_state() == "ACTIVE"; }, 30s))
      << cell.spgd_log();
  const auto again = c.fit_model(rig_fit(2.0, 1.0, 40.0, 40.0, 10.0));
  EXPECT_EQ(again.model().lines_size(), 1);
  EXPECT_EQ(c.list_models().models_size(), models_before + 1);
}

}  // namespace
}  // namespace spg::test
