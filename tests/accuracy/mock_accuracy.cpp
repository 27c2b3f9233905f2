// Seeded sweeps and grasps on the mock against its truth (mock_accuracy.hpp).
#include "mock_accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>

#include "spg/core/planner.hpp"
#include "spg/procedures/grasp_loop.hpp"
#include "spg/procedures/motion.hpp"
#include "spg/procedures/sweep.hpp"
#include "spg/vision/pipeline.hpp"

namespace spg::accuracy {

std::vector<Tube> study_tubes() {
  // samples.csv: measured width (stereo) and gap of the study's samples.
  return {{"thin", drivers::MockObject::kThin, 20.901, 1.439},
          {"slim", drivers::MockObject::kSlim, 21.129, 1.383},
          {"medium", drivers::MockObject::kMedium, 21.184, 1.27},
          {"thick", drivers::MockObject::kThick, 21.244, 1.403}};
}

drivers::MockConfig mock_config(const Tube& tube, unsigned seed) {
  drivers::MockConfig c;
  c.time_scale = 1e4;
  c.clock = drivers::MockClockMode::kStepped;
  c.object = tube.object;
  c.object_width_mm = tube.width_mm;
  c.gap_mm = tube.gap_mm;
  c.seed = seed;
  return c;
}

namespace {

struct Live {
  explicit Live(const drivers::MockConfig& c) : driver(c) {
    driver.configure();
    driver.activate();
  }
  drivers::MockDriver driver;
};

double mean2(double a, double b) { return 0.5 * (a + b); }

StiffnessProfile sweep_and_sense(drivers::MockDriver& d, const vision::StereoPipeline& pipeline,
                                 std::map<double, drivers::MockTruth>* truth,
                                 const procedures::SweepPlan& plan = {}) {
  procedures::ActuationOwner owner(d);
  const procedures::SweepResult sweep =
      owner.perform("accuracy sweep", "op-acc", {}, [&](procedures::Motion& m) {
        return procedures::run_sweep(m, pipeline, plan, [&](const procedures::SweepProgress& p) {
          if (truth && p.phase == "capture") {
            (*truth)[p.pressure_kpa] = d.truth();
          }
        });
      });
  const GripperModel model{default_srt_m3064_model(), default_srt_m3064_model()};
  return sense_stiffness(sweep.input, model);
}

}  // namespace

SweepRun sense_once(const Tube& tube, unsigned seed, double pressure_jitter_kpa) {
  Live live(mock_config(tube, seed));
  const vision::StereoPipeline pipeline(*live.driver.calibration());
  procedures::SweepPlan plan;
  if (pressure_jitter_kpa > 0.0) {
    // Every step but the rest moved by a uniform draw, kept within the calibrated 10..100 kPa.
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> shift(-pressure_jitter_kpa, pressure_jitter_kpa);
    for (std::size_t i = 1; i < plan.pressures_kpa.size(); ++i) {
      plan.pressures_kpa[i] = std::clamp(plan.pressures_kpa[i] + shift(rng), 10.0, 100.0);
    }
  }
  std::map<double, drivers::MockTruth> truth;
  SweepRun run;
  run.profile = sweep_and_sense(live.driver, pipeline, &truth, plan);
  run.gap_mm = run.profile.gap_mm;
  run.gap_true_mm = tube.gap_mm;
  for (const ProfileStep& s : run.profile.steps) {
    if (!s.accepted) {
      continue;
    }
    const drivers::MockTruth& t = truth.at(s.pressure_kpa);
    StepError e;
    e.pressure_kpa = s.pressure_kpa;
    e.deflection_mm = s.deflection_mm;
    e.deflection_true_mm = mean2(t.left.deflection_mm, t.right.deflection_mm);
    e.force_n = s.force_n;
    e.force_true_n = mean2(t.left.force_n, t.right.force_n);
    e.force_ci95_n = s.force_ci95_n;
    e.deformation_mm = s.deformation_mm;
    e.deformation_ci95_mm = s.deformation_ci95_mm;
    e.deformation_true_mm = mean2(t.left.deformation_mm, t.right.deformation_mm);
    e.stiffness_n_per_mm = s.smoothed_stiffness_n_per_mm;
    e.stiffness_true_n_per_mm = mean2(t.left.stiffness_n_per_mm, t.right.stiffness_n_per_mm);
    e.stiffness_ci95 = 1.959963984540054 * s.stiffness_sigma_n_per_mm;
    e.stiffness_resolved_true_n_per_mm = resolved_static_stiffness(tube, e.deformation_true_mm);
    run.steps.push_back(e);
  }
  return run;
}

GraspRun grasp_once(const Tube& tube, unsigned seed, bool force_target, double fraction) {
  Live live(mock_config(tube, seed));
  const vision::StereoPipeline pipeline(*live.driver.calibration());
  const StiffnessProfile profile = sweep_and_sense(live.driver, pipeline, nullptr);
  const SpaModel& model = default_srt_m3064_model();
  const GraspPlanner planner(profile, plan_limits(model));
  GraspRun out;
  out.force_target = force_target;
  // A target inside the plannable range: fraction of the way from the 10 kPa value to the reach.
  const GraspPrediction lo = planner.predict(planner.plannable_min_pressure_kpa());
  const GraspPrediction hi = planner.predict(planner.plannable_max_pressure_kpa());
  out.target = force_target
                   ? lo.force_n + fraction * (hi.force_n - lo.force_n)
                   : lo.deformation_mm + fraction * (hi.deformation_mm - lo.deformation_mm);
  const GraspPrediction plan =
      force_target ? planner.for_force(out.target) : planner.for_deformation(out.target);
  procedures::GraspLoopPlan loop;
  loop.pressure_kpa = plan.pressure_kpa;
  loop.gap_mm = profile.gap_mm;
  procedures::LoopTarget t;
  t.kind = force_target ? TargetKind::kForce : TargetKind::kDeformation;
  t.value = out.target;
  loop.closed_loop = t;
  procedures::ActuationOwner owner(live.driver);
  const procedures::GraspExecution run =
      owner.perform("accuracy grasp", "op-grasp", {}, [&](procedures::Motion& m) {
        return procedures::run_grasp(m, loop, model, &pipeline, &planner);
      });
  const drivers::MockTruth truth = live.driver.truth();
  out.reached_true = force_target ? mean2(truth.left.force_n, truth.right.force_n)
                                  : mean2(truth.left.deformation_mm, truth.right.deformation_mm);
  out.iterations = static_cast<int>(run.iterations.size());
  out.converged = run.outcome == procedures::GraspOutcome::kConverged;
  return out;
}

double resolved_static_stiffness(const Tube& tube, double x0, double h) {
  const std::function<double(double)> backbone = drivers::mock_static_curve(mock_config(tube, 1));
  // Normal equations of F = c0 + c1 u + c2 u^2, u = x - x0 (Cramer's rule, 3x3).
  double s[5] = {0, 0, 0, 0, 0}, b[3] = {0, 0, 0};
  for (double x = std::max(0.0, x0 - h); x <= x0 + h + 1e-9; x += 0.01) {
    const double u = x - x0, y = backbone(x);
    double p = 1.0;
    for (int k = 0; k < 5; ++k, p *= u) {
      s[k] += p;
    }
    b[0] += y, b[1] += y * u, b[2] += y * u * u;
  }
  const auto det = [](double a, double b2, double c, double d2, double e, double f2, double g,
                      double h2, double i) {
    return a * (e * i - f2 * h2) - b2 * (d2 * i - f2 * g) + c * (d2 * h2 - e * g);
  };
  const double m = det(s[0], s[1], s[2], s[1], s[2], s[3], s[2], s[3], s[4]);
  const double m1 = det(s[0], b[0], s[2], s[1], b[1], s[3], s[2], b[2], s[4]);
  return m1 / m;
}

std::vector<StiffnessTemplate> mock_templates() {
  std::vector<StiffnessTemplate> out;
  for (const Tube& t : study_tubes()) {
    out.push_back(drivers::simulated_compression_test(mock_config(t, 1)));
  }
  return out;
}

Spread spread_of(std::vector<double> v) {
  Spread s;
  s.n = v.size();
  if (v.empty()) {
    return s;
  }
  for (double& x : v) {
    x = std::fabs(x);
  }
  std::sort(v.begin(), v.end());
  const auto q = [&](double p) {
    const double pos = p * static_cast<double>(v.size() - 1);
    const auto i = static_cast<std::size_t>(pos);
    const double f = pos - static_cast<double>(i);
    return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
  };
  s.median = q(0.5);
  s.p95 = q(0.95);
  return s;
}

}  // namespace spg::accuracy
