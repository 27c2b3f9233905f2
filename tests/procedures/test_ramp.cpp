// Continuous-ramp sensing on the mock: bad plans refused before anything moves, Stop during the
// ramp vents and reports STOPPED, and the points carry the read-back pressure (the regulator
// lags the set-point) against the mock's truth.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mock_setup.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/procedures/motion.hpp"
#include "spg/procedures/ramp.hpp"
#include "spg/vision/pipeline.hpp"

using namespace spg;
using namespace spg::procedures;
using drivers::MockConfig;
using drivers::MockDriver;

namespace {

std::unique_ptr<MockDriver> active_mock() { return test::active_mock(1e4, 5); }
using test::reason_of;

}  // namespace

TEST(Ramp, BadPlansAreInvalidBeforeAnythingMoves) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double rate : {0.0, -1.0, nan, inf, kMaxRampRateKpaPerS + 0.1}) {
    auto d = active_mock();
    const vision::StereoPipeline pipeline(*d->calibration());
    ActuationOwner owner(*d);
    RampPlan plan;
    plan.rate_kpa_per_s = rate;
    const int64_t t0 = d->now_ns();
    EXPECT_EQ(reason_of([&] {
                owner.perform("ramp", "op", {},
                              [&](Motion& m) { return run_ramp_sweep(m, pipeline, plan); });
              }),
              "INVALID_PLAN")
        << rate;
    EXPECT_EQ(d->now_ns(), t0) << "nothing ran";
    EXPECT_DOUBLE_EQ(d->truth().commanded_kpa, 0.0);
  }
  RampPlan plan;
  EXPECT_NO_THROW(check_ramp_plan(plan));
  plan.rate_kpa_per_s = kMaxRampRateKpaPerS;
  EXPECT_NO_THROW(check_ramp_plan(plan));
  for (auto bad :
       {+[](RampPlan& p) { p.bin_kpa = 0.0; }, +[](RampPlan& p) { p.bin_kpa = 0.5; },  // 201 points
        +[](RampPlan& p) { p.frame_period_s = 0.0; }, +[](RampPlan& p) { p.end_kpa = -5.0; },
        +[](RampPlan& p) { p.max_deflection_rate_mm_per_s = 0.0; },
        +[](RampPlan& p) { p.rate_window_frames = 1; }}) {
    RampPlan p;
    bad(p);
    EXPECT_EQ(reason_of([&] { check_ramp_plan(p); }), "INVALID_PLAN");
  }
  // A ramp beyond the driver's limits is refused as the sweep's plans are.
  auto d = active_mock();
  ASSERT_TRUE(d->narrow_pressure_limits(0.0, 60.0).ok);
  const vision::StereoPipeline pipeline(*d->calibration());
  ActuationOwner owner(*d);
  EXPECT_EQ(reason_of([&] {
              owner.perform("ramp", "op", {},
                            [&](Motion& m) { return run_ramp_sweep(m, pipeline, RampPlan{}); });
            }),
            "PRESSURE_OUT_OF_LIMITS");
}

TEST(Ramp, StopDuringTheRampVentsAndReportsStopped) {
  auto d = active_mock();
  const vision::StereoPipeline pipeline(*d->calibration());
  ActuationOwner owner(*d);
  std::string interrupted;
  double commanded_at_stop = 0.0;
  const std::string reason = reason_of([&] {
    owner.perform("SenseStiffness", "op-1", {}, [&](Motion& m) {
      return run_ramp_sweep(m, pipeline, RampPlan{}, [&](const SweepProgress& p) {
        if (p.phase == "measured" && p.step == 30 && interrupted.empty()) {
          commanded_at_stop = d->truth().commanded_kpa;
          interrupted = owner.stop();
        }
      });
    });
  });
  EXPECT_EQ(reason, "STOPPED");
  EXPECT_EQ(interrupted, "SenseStiffness");
  EXPECT_GT(commanded_at_stop, 20.0) << "the stop came mid-ramp";
  EXPECT_DOUBLE_EQ(d->truth().commanded_kpa, 0.0);
  const ActuationSnapshot s = owner.snapshot();
  EXPECT_DOUBLE_EQ(s.commanded_pressure_kpa, 0.0);
  EXPECT_TRUE(s.operation.empty());
}

TEST(Ramp, PointsCarryTheReadBackPressureNotTheSetPoint) {
  auto d = active_mock();
  const vision::StereoPipeline pipeline(*d->calibration());
  ActuationOwner owner(*d);
  RampPlan plan;
  plan.rate_kpa_per_s = 20.0;
  plan.max_deflection_rate_mm_per_s = std::numeric_limits<double>::infinity();  // never held
  int checked = 0;
  const SweepResult r = owner.perform("ramp", "op", {}, [&](Motion& m) {
    return run_ramp_sweep(m, pipeline, plan, [&](const SweepProgress& p) {
      if (p.phase != "measured" || p.frame == nullptr) return;
      // A first-order regulator (time constant tau) following a ramp of slope r lags it by
      // r tau once the transient (a few tau) is over. The set-point is a staircase that rises
      // after each frame (period T): the frame's set-point was held over the T before it, and
      // the staircase is the ramp delayed by T / 2, so set-point - pressure at the frame is
      // r (tau - T / 2) = 20 x (0.3 - 1/60) = 5.67 kPa on the mock. The point's pressure is what
      // the sensor read, so it shows the lag; the set-point does not.
      const double lag =
          plan.rate_kpa_per_s * (d->config().pressure_tau_s - plan.frame_period_s / 2.0);
      if (p.frame->pressure_kpa > 30.0 && p.frame->pressure_kpa < 90.0) {
        // Tolerance: 5 sigma of one read (0.1 kPa noise, 0.1 kPa resolution); a point has 1-2.
        EXPECT_NEAR(p.frame->pressure_kpa - p.frame->measured_pressure_kpa, lag, 0.5)
            << p.frame->pressure_kpa;
        EXPECT_LT(p.frame->measured_pressure_kpa, d->truth().true_pressure_kpa)
            << "the bin closes after its frames, the pressure has risen since";
        ++checked;
      }
    });
  });
  EXPECT_GT(checked, 50);  // 30..90 kPa in 1 kPa points
  ASSERT_GT(r.frames.size(), 90U);
  for (std::size_t i = 1; i < r.input.samples.size(); ++i) {
    EXPECT_GT(r.input.samples[i].pressure_kpa, r.input.samples[i - 1].pressure_kpa);
    EXPECT_DOUBLE_EQ(r.input.samples[i].pressure_kpa, r.frames[i].measured_pressure_kpa);
  }
  EXPECT_DOUBLE_EQ(d->truth().commanded_kpa, 0.0) << "vented at the end";
}
