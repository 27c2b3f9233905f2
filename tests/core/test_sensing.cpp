// Stiffness sensing on the study's sweeps, on synthetic objects, per side, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "spg/core/error.hpp"
#include "spg/core/model_lack_of_fit.hpp"
#include "spg/core/sensing.hpp"
#include "sweeps.hpp"
#include "test_data.hpp"

namespace spg {
namespace {

std::string fp_reason(const SensingInput& in, const GripperModel& m, const SensingOptions& o = {}) {
  try {
    sense_stiffness(in, m, o);
  } catch (const Error& e) {
    return e.reason();
  }
  return "<no throw>";
}

/// A linear spring of stiffness k behind gap G squeezed by the model's line at each calibrated
/// pressure: a d + b = k (d - G)  =>  d = (b + k G) / (k - a).
SensingInput linear_object(const SpaModel& m, double k, double gap) {
  SensingInput in;
  in.left_gap_mm = in.right_gap_mm = gap;
  SweepSample rest;
  rest.pressure_kpa = 0;
  rest.symmetric_deflection_mm = 0;
  in.samples.push_back(rest);
  for (const auto& l : m.lines()) {
    SweepSample s;
    s.pressure_kpa = l.pressure_kpa;
    s.symmetric_deflection_mm = (l.intercept_n + k * gap) / (k - l.slope_n_per_mm);
    in.samples.push_back(s);
  }
  return in;
}

}  // namespace

TEST(Sensing, ThinSampleStiffnessMatchesTheStudy) {
  const SpaModel pub = test::published_model();
  const StiffnessProfile p = sense_stiffness(test::published_sweep("thin"), test::symmetric(pub));
  std::printf("thin, published model, G = %.3f mm\n", p.gap_mm);
  std::printf("  P kPa  delta_S  reason        delta_O    F_O   k_local  k_smooth +-1s\n");
  for (const auto& s : p.steps) {
    std::printf("  %5g  %6.3f  %-12s  %6.3f  %6.3f  %7.4f  %7.4f %.4f\n", s.pressure_kpa,
                s.deflection_mm, s.accepted ? "ok" : s.reason.c_str(), s.deformation_mm, s.force_n,
                s.stiffness_n_per_mm, s.smoothed_stiffness_n_per_mm, s.stiffness_sigma_n_per_mm);
  }
  // Method rules: 0 kPa no contact, 100 kPa (10.034 mm) outside the model, contact point added.
  EXPECT_EQ(p.steps.front().reason, "NO_CONTACT");
  EXPECT_EQ(p.steps.back().reason, "OUT_OF_MODEL");
  ASSERT_EQ(p.curve.size(), 10u);  // contact + 10..90 kPa
  EXPECT_EQ(p.curve[0].deformation_mm, 0.0);
  EXPECT_EQ(p.curve[0].force_n, 0.0);
  // Hand computation at 10 kPa: delta_O = 2.856 - 1.439, F = -0.04 * 2.856 + 0.249.
  EXPECT_NEAR(p.curve[1].deformation_mm, 1.417, 1e-9);
  EXPECT_NEAR(p.curve[1].force_n, 0.13476, 1e-9);
  // The study: 96 N/m near contact falling to 57 N/m. Reproduced by the local finite-difference
  // slope between consecutive curve points from the contact point on.
  EXPECT_NEAR(p.curve[1].local_stiffness_n_per_mm, 0.095, 0.002);
  EXPECT_NEAR(p.curve[2].local_stiffness_n_per_mm, 0.056, 0.002);
  EXPECT_NEAR(p.steps[1].stiffness_n_per_mm, 0.095, 0.002);
  std::printf("k near contact %.4f N/mm (study 0.096), next %.4f N/mm (study 0.057)\n",
              p.curve[1].local_stiffness_n_per_mm, p.curve[2].local_stiffness_n_per_mm);
}

TEST(Sensing, AllSamplesSenseWithBothModels) {
  for (const SpaModel& m : {test::published_model(), default_srt_m3064_model()}) {
    for (const auto& name : test::sample_names()) {
      const StiffnessProfile p = sense_stiffness(test::published_sweep(name), test::symmetric(m));
      std::printf("%-6s %-26s:", name.c_str(), m.name().c_str());
      for (const auto& c : p.curve) {
        std::printf(" (%.2f,%.3f)", c.deformation_mm, c.force_n);
      }
      std::printf("\n");
      for (std::size_t i = 1; i < p.curve.size(); ++i) {
        EXPECT_GE(p.curve[i].deformation_mm, p.curve[i - 1].deformation_mm);
        EXPECT_TRUE(std::isfinite(p.curve[i].stiffness_n_per_mm));
        EXPECT_TRUE(std::isfinite(p.curve[i].stiffness_sigma_n_per_mm));
      }
    }
  }
}

TEST(Sensing, LinearObjectGivesItsStiffnessEverywhere) {
  const SpaModel pub = test::published_model();
  const double k = 0.3, gap = 1.3;
  const StiffnessProfile p = sense_stiffness(linear_object(pub, k, gap), test::symmetric(pub));
  ASSERT_EQ(p.curve.size(), 11u);
  for (const auto& c : p.curve) {
    EXPECT_NEAR(c.force_n, k * c.deformation_mm, 1e-9);
    EXPECT_NEAR(c.local_stiffness_n_per_mm, k, 1e-9);
    EXPECT_NEAR(c.stiffness_n_per_mm, k, 1e-9);
    // The published model has no bounds: sigma comes from the deflection sigma only.
    EXPECT_GT(c.deformation_mm == 0.0 ? 1.0 : c.stiffness_sigma_n_per_mm, 0.0);
  }
}

TEST(Sensing, ForceUncertaintyCombinesPredictionIntervalAndDeflectionSigma) {
  const SpaModel& m = default_srt_m3064_model();
  SensingInput in = test::published_sweep("slim");
  in.samples[3].deflection_sigma_mm = 0.2;  // 30 kPa
  SensingOptions o;
  o.default_deflection_sigma_mm = 0.05;
  o.vision = {0.0, 0.0, 0.0, 0.0};  // the per-step deflection and the model only
  SensingOptions first = o;
  first.replicas = 0;
  const StiffnessProfile p = sense_stiffness(in, test::symmetric(m), first);
  const StiffnessProfile mc = sense_stiffness(in, test::symmetric(m), o);
  for (std::size_t i = 0; i < p.steps.size(); ++i) {
    const ProfileStep& s = p.steps[i];
    if (!s.accepted) {
      continue;
    }
    // First order: the model's prediction interval (not the mean line's band) and a sigma. The
    // symmetric deflection averages both tips' per-step errors: sigma / sqrt(2).
    const double sigma = s.pressure_kpa == 30 ? 0.2 : 0.05;
    const double pi_line = m.force_pi95_n(s.deflection_mm, s.pressure_kpa);
    EXPECT_GT(pi_line, m.force_ci95_n(s.deflection_mm, s.pressure_kpa));
    // ... and what the line's interval does not see: the calibration's per-pressure systematic
    // and the extrapolation beyond the line's calibrated deflections.
    const double pi = std::hypot(
        pi_line, 1.959964 * std::hypot(between_pressure_sigma_n(m, s.deflection_mm),
                                       extrapolation_sigma_n(m, s.deflection_mm, s.pressure_kpa)));
    const double a = m.line_at(s.pressure_kpa).slope_n_per_mm;
    const double expect = std::sqrt(pi * pi + std::pow(1.959964 * a * sigma, 2));
    EXPECT_NEAR(s.force_ci95_n, expect, 1e-6) << s.pressure_kpa;
    // The Monte Carlo (400 replicas: ~4 % sampling error of a sd) agrees where the first order
    // is exact; its a sigma term is sigma / sqrt(2) (two tips), so it lies between.
    const double lo = std::sqrt(pi * pi + std::pow(1.959964 * a * sigma / std::sqrt(2.0), 2));
    EXPECT_GT(mc.steps[i].force_ci95_n, 0.85 * lo) << s.pressure_kpa;
    EXPECT_LT(mc.steps[i].force_ci95_n, 1.15 * expect) << s.pressure_kpa;
  }
  // The rest tips are shared by every deflection and the gap: they widen the force intervals but
  // cancel in the deformation (a tip's position minus the edge's).
  SensingOptions rest = o;
  rest.vision.rest_mm = 0.2;
  const StiffnessProfile shared = sense_stiffness(in, test::symmetric(m), rest);
  int wider = 0, accepted = 0;
  for (std::size_t i = 0; i < shared.steps.size(); ++i) {
    if (!shared.steps[i].accepted || !mc.steps[i].accepted) {
      continue;
    }
    ++accepted;
    // Same seed, same draws: only the rest term differs.
    wider += shared.steps[i].force_ci95_n > mc.steps[i].force_ci95_n;
    EXPECT_NEAR(shared.steps[i].deformation_ci95_mm, mc.steps[i].deformation_ci95_mm,
                0.15 * mc.steps[i].deformation_ci95_mm);
  }
  EXPECT_EQ(wider, accepted);
  // A larger deflection sigma everywhere gives a larger stiffness uncertainty.
  SensingOptions big = o;
  big.vision = {};
  big.default_deflection_sigma_mm = 0.3;
  const StiffnessProfile q =
      sense_stiffness(test::published_sweep("slim"), test::symmetric(m), big);
  const StiffnessProfile r = sense_stiffness(test::published_sweep("slim"), test::symmetric(m), o);
  for (std::size_t i = 1; i < q.curve.size(); ++i) {
    EXPECT_GT(q.curve[i].stiffness_sigma_n_per_mm, r.curve[i].stiffness_sigma_n_per_mm);
  }
}

TEST(Sensing, PerSideUsesEachSideAndReportsTheMismatch) {
  const SpaModel pub = test::published_model();
  std::vector<SpaLine> weaker = pub.lines();
  for (auto& l : weaker) {
    l.intercept_n *= 0.9;  // the right SPA pushes 10 % less
  }
  const GripperModel gm{pub, SpaModel(weaker, "weaker")};
  SensingInput in;
  in.left_gap_mm = 1.2;
  in.right_gap_mm = 1.6;
  SweepSample s;
  s.pressure_kpa = 40;
  s.left_deflection_mm = 3.0;
  s.right_deflection_mm = 2.5;
  in.samples.push_back(s);
  s.pressure_kpa = 60;
  s.left_deflection_mm = 4.0;
  s.right_deflection_mm = 1.5;  // right tip inside its rest gap: the object slid toward it
  in.samples.push_back(s);
  s.pressure_kpa = 20;
  s.left_deflection_mm = 1.3;  // 0.1 mm past its gap, the right 0.2 mm short of its own
  s.right_deflection_mm = 1.4;
  in.samples.push_back(s);
  SensingOptions o;
  o.source = DeflectionSource::kPerSide;
  const StiffnessProfile p = sense_stiffness(in, gm, o);
  ASSERT_EQ(p.steps.size(), 3u);               // sorted by pressure: 20, 40, 60 kPa
  EXPECT_EQ(p.steps[0].reason, "NO_CONTACT");  // mean deformation -0.05 mm
  const ProfileStep& st = p.steps[1];
  ASSERT_TRUE(st.accepted);
  const double fl = -0.032 * 3.0 + 0.876;
  const double fr = -0.032 * 2.5 + 0.876 * 0.9;
  EXPECT_NEAR(st.left_force_n, fl, 1e-12);
  EXPECT_NEAR(st.right_force_n, fr, 1e-12);
  EXPECT_NEAR(st.force_mismatch_n, std::fabs(fl - fr), 1e-12);
  EXPECT_NEAR(st.force_n, 0.5 * (fl + fr), 1e-12);
  EXPECT_NEAR(st.deformation_mm, 0.5 * ((3.0 - 1.2) + (2.5 - 1.6)), 1e-12);
  // Contact on the two together (a free object): the mean deformation is positive.
  const ProfileStep& s60 = p.steps[2];
  ASSERT_TRUE(s60.accepted);
  const SpaLine l60 = pub.line_at(60);
  const double fl60 = l60.slope_n_per_mm * 4.0 + l60.intercept_n;
  const double fr60 = l60.slope_n_per_mm * 1.5 + 0.9 * l60.intercept_n;
  EXPECT_NEAR(s60.deformation_mm, 0.5 * ((4.0 - 1.2) + (1.5 - 1.6)), 1e-12);
  EXPECT_NEAR(s60.left_force_n, fl60, 1e-12);
  EXPECT_NEAR(s60.right_force_n, fr60, 1e-12);
  EXPECT_NEAR(p.max_force_mismatch_n, std::max(std::fabs(fl - fr), std::fabs(fl60 - fr60)), 1e-12);
  std::printf("per side 40 kPa: F_L %.4f F_R %.4f mismatch %.4f N\n", st.left_force_n,
              st.right_force_n, st.force_mismatch_n);
  // Per side without per-side deflections: the step says why.
  in.samples[0].right_deflection_mm = kNaN;
  in.samples[1].right_deflection_mm = kNaN;
  EXPECT_EQ(fp_reason(in, gm, o), "NO_CONTACT");  // 40, 60 kPa NO_DEFLECTION, 20 kPa NO_CONTACT
}

TEST(Sensing, UnsortedInputAndInvalidFrames) {
  const GripperModel gm = test::symmetric(test::published_model());
  SensingInput in = test::published_sweep("medium");
  const StiffnessProfile sorted = sense_stiffness(in, gm);
  std::reverse(in.samples.begin(), in.samples.end());
  in.samples[2].valid = false;  // 80 kPa after reversal
  in.samples[2].reason = "TIP_NOT_FOUND";
  const StiffnessProfile p = sense_stiffness(in, gm);
  ASSERT_EQ(p.steps.size(), sorted.steps.size());
  for (std::size_t i = 0; i < p.steps.size(); ++i) {
    EXPECT_EQ(p.steps[i].pressure_kpa, sorted.steps[i].pressure_kpa);
    if (p.steps[i].pressure_kpa == 80) {
      EXPECT_FALSE(p.steps[i].accepted);
      EXPECT_EQ(p.steps[i].reason, "TIP_NOT_FOUND");
    } else {
      EXPECT_EQ(p.steps[i].reason, sorted.steps[i].reason);
      if (sorted.steps[i].accepted) {
        EXPECT_EQ(p.steps[i].force_n, sorted.steps[i].force_n);
      }
    }
  }
  EXPECT_EQ(p.curve.size() + 1, sorted.curve.size());
}

TEST(Sensing, BadInputHasStableReasons) {
  const GripperModel gm = test::symmetric(test::published_model());
  const SensingInput good = test::published_sweep("thick");
  SensingInput in = good;
  in.samples.clear();
  EXPECT_EQ(fp_reason(in, gm), "EMPTY_SWEEP");
  in = good;
  for (auto& s : in.samples) {
    s.symmetric_deflection_mm = 0.5;  // never beyond G = 1.403
  }
  EXPECT_EQ(fp_reason(in, gm), "NO_CONTACT");
  in = good;
  in.left_gap_mm = in.right_gap_mm = kNaN;
  EXPECT_EQ(fp_reason(in, gm), "GAP_MISSING");
  in = good;
  in.left_gap_mm = -1;
  EXPECT_EQ(fp_reason(in, gm), "NEGATIVE_GAP");
  in = good;
  in.samples[3].pressure_kpa = kNaN;
  EXPECT_EQ(fp_reason(in, gm), "NON_FINITE");
  in = good;
  in.samples[3].pressure_kpa = -5;
  EXPECT_EQ(fp_reason(in, gm), "NEGATIVE_PRESSURE");
  in = good;
  in.samples[3].pressure_kpa = 20;
  EXPECT_EQ(fp_reason(in, gm), "DUPLICATE_PRESSURE");
  EXPECT_EQ(fp_reason(good, GripperModel{}), "NO_MODEL");
  SensingOptions o;
  o.smoothing_half_width_mm = 0;
  EXPECT_EQ(fp_reason(good, gm, o), "INVALID_OPTIONS");
  in = good;
  in.samples[4].symmetric_deflection_mm = kNaN;
  const StiffnessProfile p = sense_stiffness(in, gm);
  EXPECT_EQ(p.steps[4].reason, "NO_DEFLECTION");
}

TEST(Sensing, ModelLackOfFitTermsByHand) {
  // Ten lines of equal slope whose intercepts follow a straight line in pressure plus +-10 mN
  // alternating, without bands: each triple's pseudo-residual is 0.5 (d_(i-1) + d_(i+1)) - d_i =
  // -+20 mN, weight 1 / (0.25 + 0.25 + 1) = 2/3, so sigma^2 = 2/3 * 0.02^2: 16.33 mN.
  std::vector<SpaLine> lines;
  for (int i = 0; i < 10; ++i) {
    SpaLine l;
    l.pressure_kpa = 10.0 * (i + 1);
    l.slope_n_per_mm = -0.03;
    l.intercept_n = 0.2 * (i + 1) + (i % 2 == 0 ? 0.01 : -0.01);
    l.rmse_n = 0.01;
    l.points_used = 41;
    l.mean_deflection_mm = 4.0;
    lines.push_back(l);
  }
  SpaModel alternating(lines);
  EXPECT_NEAR(between_pressure_sigma_n(alternating, 3.0), std::sqrt(2.0 / 3.0) * 0.02, 1e-9);
  // Without the offsets (a dependence linear in pressure) nothing is left.
  for (SpaLine& l : lines) {
    l.intercept_n = 0.2 * l.pressure_kpa / 10.0;
  }
  EXPECT_NEAR(between_pressure_sigma_n(SpaModel(lines), 3.0), 0.0, 1e-12);
  // Extrapolation: span 2 x 4 mm = 8 mm; at 9 mm, c = 6 sqrt(5) 0.01 / 64, c (8 * 1 + 1).
  const SpaModel m(lines);
  EXPECT_EQ(extrapolation_sigma_n(m, 7.9, 50.0), 0.0);
  EXPECT_NEAR(extrapolation_sigma_n(m, 9.0, 50.0), 6.0 * std::sqrt(5.0) * 0.01 / 64.0 * 9.0, 1e-12);
}

}  // namespace spg
