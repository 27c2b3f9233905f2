// Grasp planner: monotone prediction, inversion round trips, unreachable targets, closed loop.
#include <gtest/gtest.h>

#include <cmath>

#include "spg/core/error.hpp"
#include "spg/core/planner.hpp"
#include "sweeps.hpp"
#include "test_data.hpp"

namespace spg {
namespace {

StiffnessProfile profile_of(const std::vector<GraspPrediction>& pts) {
  StiffnessProfile p;
  for (const auto& q : pts) {
    ProfileStep s;
    s.pressure_kpa = q.pressure_kpa;
    s.deformation_mm = q.deformation_mm;
    s.force_n = q.force_n;
    s.accepted = true;
    p.steps.push_back(s);
  }
  return p;
}

/// Equilibrium of a linear spring (k, gap) against the model's line at P:
/// a d + b = k (d - G)  =>  d = (b + k G) / (k - a).
double true_deflection(const SpaModel& m, double k, double gap, double p) {
  const SpaLine l = m.line_at(p);
  return (l.intercept_n + k * gap) / (k - l.slope_n_per_mm);
}

StiffnessProfile sensed_linear(const SpaModel& m, double k, double gap) {
  SensingInput in;
  in.left_gap_mm = in.right_gap_mm = gap;
  for (const auto& l : m.lines()) {
    SweepSample s;
    s.pressure_kpa = l.pressure_kpa;
    s.symmetric_deflection_mm = true_deflection(m, k, gap, l.pressure_kpa);
    in.samples.push_back(s);
  }
  return sense_stiffness(in, {m, m});
}

}  // namespace

TEST(Planner, InvertsItsPredictionsOnTheStudysSweeps) {
  for (const SpaModel& m : {test::published_model(), default_srt_m3064_model()}) {
    for (const auto& name : test::sample_names()) {
      const GraspPlanner g(sense_stiffness(test::published_sweep(name), {m, m}));
      std::printf("%-6s %-26s: 0..%g kPa, max F %.3f N, max delta_O %.3f mm, %d knot(s) raised\n",
                  name.c_str(), m.name().c_str(), g.max_pressure_kpa(), g.max_force_n(),
                  g.max_deformation_mm(), g.monotone_adjustments());
      for (int i = 0; i <= 40; ++i) {
        const double f = g.max_force_n() * i / 40.0;
        const GraspPrediction pf = g.for_force(f);
        EXPECT_NEAR(pf.force_n, f, 1e-9) << name << " F=" << f;
        EXPECT_NEAR(g.predict(pf.pressure_kpa).force_n, f, 1e-9);
        const double d = g.max_deformation_mm() * i / 40.0;
        EXPECT_NEAR(g.for_deformation(d).deformation_mm, d, 1e-9) << name << " d=" << d;
      }
      // Monotone in pressure, and through the knots.
      double prev_f = -1, prev_d = -1;
      for (double p = g.min_pressure_kpa(); p <= g.max_pressure_kpa(); p += 0.25) {
        const GraspPrediction q = g.predict(p);
        EXPECT_GE(q.force_n, prev_f - 1e-12);
        EXPECT_GE(q.deformation_mm, prev_d - 1e-12);
        prev_f = q.force_n;
        prev_d = q.deformation_mm;
      }
      for (const auto& k : g.knots()) {
        EXPECT_NEAR(g.predict(k.pressure_kpa).force_n, k.force_n, 1e-12);
      }
    }
  }
}

TEST(Planner, LinearDataIsInterpolatedLinearly) {
  const GraspPlanner g(profile_of({{10, 1, 0.1}, {20, 2, 0.2}, {30, 3, 0.3}}));
  EXPECT_EQ(g.knots().size(), 4u);  // plus the rest point (0, 0, 0)
  EXPECT_NEAR(g.predict(15).deformation_mm, 1.5, 1e-12);
  EXPECT_NEAR(g.predict(5).force_n, 0.05, 1e-12);
  EXPECT_NEAR(g.for_force(0.25).pressure_kpa, 25.0, 1e-9);
  EXPECT_NEAR(g.for_deformation(0.4).pressure_kpa, 4.0, 1e-9);
}

TEST(Planner, NonMonotoneDataIsMadeMonotoneByRunningMax) {
  const GraspPlanner g(profile_of({{10, 1, 0.2}, {20, 2, 0.5}, {30, 1.8, 0.45}, {40, 3, 0.9}}));
  EXPECT_EQ(g.monotone_adjustments(), 1);
  EXPECT_EQ(g.knots()[3].deformation_mm, 2.0);
  EXPECT_EQ(g.knots()[3].force_n, 0.5);
  // On the plateau the smallest pressure reaching the target is returned.
  EXPECT_NEAR(g.for_force(0.5).pressure_kpa, 20.0, 1e-6);
  EXPECT_NEAR(g.predict(25).force_n, 0.5, 1e-12);
}

TEST(Planner, RefusesUnreachableAndBadTargets) {
  const GraspPlanner g(
      sense_stiffness(test::published_sweep("thick"), test::symmetric(test::published_model())));
  try {
    g.for_force(g.max_force_n() + 0.1);
    FAIL();
  } catch (const OutOfRange& e) {
    EXPECT_EQ(e.reason(), "TARGET_UNREACHABLE");
    EXPECT_EQ(e.lo(), 0.0);
    EXPECT_EQ(e.hi(), g.max_force_n());
    std::printf("%s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("0..2.0896"), std::string::npos);
  }
  try {
    g.for_deformation(5.0);
    FAIL();
  } catch (const OutOfRange& e) {
    EXPECT_EQ(e.reason(), "TARGET_UNREACHABLE");
    EXPECT_NEAR(e.hi(), 3.039 - 1.403, 1e-9);
  }
  EXPECT_THROW(g.for_force(NAN), InvalidArgument);
  EXPECT_THROW(g.for_force(-0.1), InvalidArgument);
  EXPECT_THROW(g.for_deformation(NAN), InvalidArgument);
  EXPECT_THROW(g.predict(120), OutOfRange);
  EXPECT_THROW(g.predict(NAN), InvalidArgument);
  EXPECT_THROW(GraspPlanner(StiffnessProfile{}), FailedPrecondition);
}

TEST(Planner, ClosedLoopConvergesOnObjectsUnlikeTheProfile) {
  const SpaModel& m = default_srt_m3064_model();
  const double gap = 1.3;
  const GraspPlanner g(sensed_linear(m, 0.30, gap));  // what sensing saw: a 0.3 N/mm spring
  struct Obj {
    const char* name;
    double k1, k2;  // F = k1 d + k2 d^2
  };
  // The object now: twice as stiff, half as stiff, and a stiffening nonlinear one.
  const Obj objects[] = {{"linear 0.6 N/mm", 0.6, 0.0},
                         {"linear 0.15 N/mm", 0.15, 0.0},
                         {"0.05 d + 0.15 d^2", 0.05, 0.15}};
  for (const Obj& o : objects) {
    const auto obj_force = [&](double d) { return o.k1 * d + o.k2 * d * d; };
    // The true equilibrium, solved here by bisection: model(delta, P) = object(delta - G).
    const auto deflection_at = [&](double p) {
      double lo = gap, hi = SpaModel::kMaxDeflectionMm;
      for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (m.force_n(mid, p) > obj_force(mid - gap) ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    };
    for (TargetKind kind : {TargetKind::kForce, TargetKind::kDeformation}) {
      const bool force = kind == TargetKind::kForce;
      const double target = force ? 1.0 : 2.5;
      std::printf("object %s, target %s\n", o.name, force ? "1.0 N" : "2.5 mm");
      double p = force ? g.for_force(target).pressure_kpa : g.for_deformation(target).pressure_kpa;
      bool converged = false;
      int steps = 0;
      for (; steps < 8 && !converged; ++steps) {
        const double d = deflection_at(p);
        const ClosedLoopStep s = closed_loop_step(kind, target, p, d, gap, m, g);
        const double true_value = force ? obj_force(d - gap) : d - gap;
        std::printf("  step %d: P %.3f kPa -> measured %.4f (true %.4f), error %+.4f, next %.3f\n",
                    steps, p, force ? s.measured_force_n : s.measured_deformation_mm, true_value,
                    s.error, s.next_pressure_kpa);
        EXPECT_LE(std::fabs(s.next_pressure_kpa - p), 10.0 + 1e-12);
        converged = s.converged;
        if (converged) {
          EXPECT_LE(std::fabs(true_value - target), force ? 0.02 : 0.05);
        }
        p = s.next_pressure_kpa;
      }
      EXPECT_TRUE(converged) << o.name;
      EXPECT_LE(steps, 5) << o.name;
    }
  }
}

TEST(Planner, ClosedLoopStepIsBoundedAndValidated) {
  const SpaModel& m = default_srt_m3064_model();
  const GraspPlanner g(sensed_linear(m, 0.30, 1.3));
  ClosedLoopOptions o;
  o.max_step_kpa = 2.0;
  // No contact yet at 20 kPa (deflection below the gap): step up by at most 2 kPa.
  const ClosedLoopStep s = closed_loop_step(TargetKind::kForce, 1.5, 20.0, 1.0, 1.3, m, g, o);
  EXPECT_EQ(s.measured_force_n, 0.0);
  EXPECT_NEAR(s.next_pressure_kpa, 22.0, 1e-12);
  EXPECT_FALSE(s.converged);
  EXPECT_THROW(closed_loop_step(TargetKind::kForce, 50.0, 20, 2, 1.3, m, g), OutOfRange);
  EXPECT_THROW(closed_loop_step(TargetKind::kForce, NAN, 20, 2, 1.3, m, g), InvalidArgument);
  EXPECT_THROW(closed_loop_step(TargetKind::kForce, 1.0, NAN, 2, 1.3, m, g), InvalidArgument);
  EXPECT_THROW(closed_loop_step(TargetKind::kForce, 1.0, 20, NAN, 1.3, m, g), InvalidArgument);
  EXPECT_THROW(closed_loop_step(TargetKind::kForce, 1.0, 20, 2, -1, m, g), InvalidArgument);
  o.max_step_kpa = 0;
  EXPECT_THROW(closed_loop_step(TargetKind::kForce, 1.0, 20, 2, 1.3, m, g, o), InvalidArgument);
}

}  // namespace spg

namespace spg {

// Issue 11, section 3: with the model's limits the planner refuses, at planning time, a target
// whose pressure the model cannot evaluate, and names what can be planned.
TEST(Planner, StaysInsideTheModelsPressureRange) {
  const SpaModel& m = default_srt_m3064_model();
  // A stiff spring: at 10 kPa it is already deformed, so small targets need less than 10 kPa.
  const StiffnessProfile prof = sensed_linear(m, 0.5, 1.4);
  const GraspPlanner open(prof);
  const GraspPlanner limited(prof, plan_limits(m));
  const GraspPrediction at10 = limited.predict(10.0);
  ASSERT_GT(at10.deformation_mm, 0.05);
  const double small = 0.5 * at10.deformation_mm;
  EXPECT_LT(open.for_deformation(small).pressure_kpa, 10.0);  // without limits: below the model
  try {
    limited.for_deformation(small);
    ADD_FAILURE() << "planned below the model's range";
  } catch (const OutOfRange& e) {
    EXPECT_EQ(e.reason(), "TARGET_BELOW_MODEL_RANGE");
    EXPECT_DOUBLE_EQ(e.lo(), at10.deformation_mm);
    EXPECT_DOUBLE_EQ(e.hi(), limited.max_deformation_mm());
  }
  EXPECT_THROW(limited.for_force(0.5 * at10.force_n), OutOfRange);
  // At and above the lowest plannable value the plan is the unlimited one.
  EXPECT_NEAR(limited.for_deformation(at10.deformation_mm).pressure_kpa, 10.0, 1e-6);
  const double mid = 0.5 * (at10.force_n + limited.max_force_n());
  EXPECT_DOUBLE_EQ(limited.for_force(mid).pressure_kpa, open.for_force(mid).pressure_kpa);
  EXPECT_EQ(limited.plannable_min_pressure_kpa(), 10.0);
  EXPECT_EQ(open.plannable_min_pressure_kpa(), 0.0);
  // The closed loop never asks for a pressure the model cannot evaluate: from no contact at
  // 10 kPa toward a target just above the 10 kPa value, the next pressure stays >= 10 kPa.
  for (double measured : {0.0, 1.4 + 0.5 * at10.deformation_mm, 1.4 + 2.0 * at10.deformation_mm}) {
    const ClosedLoopStep s = closed_loop_step(TargetKind::kDeformation, at10.deformation_mm * 1.1,
                                              10.0, measured, 1.4, m, limited);
    EXPECT_GE(s.next_pressure_kpa, 10.0) << measured;
  }
}

TEST(Planner, FlagsDeflectionBeyondTheCalibratedRange) {
  const SpaModel& m = default_srt_m3064_model();              // calibrated 0..8 mm
  const StiffnessProfile prof = sensed_linear(m, 0.25, 1.4);  // soft: 8.9 mm at 100 kPa
  const GraspPlanner g(prof, plan_limits(m));
  for (int i = 0; i <= 20; ++i) {
    const GraspPrediction p = g.predict(10.0 + 4.5 * i);
    EXPECT_NEAR(p.deflection_mm, 1.4 + p.deformation_mm, 1e-12);
    EXPECT_EQ(p.extrapolated, p.deflection_mm > 8.0) << p.pressure_kpa;
  }
  EXPECT_TRUE(g.predict(100.0).extrapolated);
  // A measured deflection beyond 10 mm is extrapolated in the step, not an abort.
  const ClosedLoopStep s = closed_loop_step(TargetKind::kForce, 0.3, 100.0, 10.2, 1.4, m, g);
  EXPECT_TRUE(s.extrapolated);
  EXPECT_NEAR(s.measured_force_n,
              m.line_at(100.0).intercept_n + m.line_at(100.0).slope_n_per_mm * 10.2, 1e-12);
  EXPECT_FALSE(closed_loop_step(TargetKind::kForce, 0.3, 50.0, 5.0, 1.4, m, g).extrapolated);
}

}  // namespace spg

namespace spg {

// Issue 11, section 2: a plan reports 95 % intervals, the sensed steps' interpolated over
// pressure (0 at the rest point).
TEST(Planner, PlansCarryTheProfilesIntervals) {
  const SpaModel& m = default_srt_m3064_model();
  const StiffnessProfile prof = sensed_linear(m, 0.3, 1.4);
  const GraspPlanner g(prof, plan_limits(m));
  for (const ProfileStep& s : prof.steps) {
    if (!s.accepted) continue;
    ASSERT_GT(s.force_ci95_n, 0.0);
    ASSERT_GT(s.deformation_ci95_mm, 0.0);
    const GraspPrediction p = g.predict(s.pressure_kpa);
    EXPECT_DOUBLE_EQ(p.force_ci95_n, s.force_ci95_n);
    EXPECT_DOUBLE_EQ(p.deformation_ci95_mm, s.deformation_ci95_mm);
  }
  const GraspPrediction mid = g.predict(55.0), a = g.predict(50.0), b = g.predict(60.0);
  EXPECT_NEAR(mid.force_ci95_n, 0.5 * (a.force_ci95_n + b.force_ci95_n), 1e-12);
  EXPECT_EQ(GraspPlanner(prof).predict(0.0).force_ci95_n, 0.0);
}

}  // namespace spg
