// Sensing the study's four tubes on the mock through run_sweep + spg::sense_stiffness recovers each
// tube's compression-test force curve (the table the mock's object follows) and the gap.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>

#include "procedure_shim.hpp"
#include "spg/core/sensing.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/test/csv.hpp"
#include "spg/test/study.hpp"

using namespace spg;
using namespace spg::drivers;

namespace {

/// A default sweep (0..100 kPa) on an active mock, with the mock's truth at each capture.
struct TrackedSweep {
  SweepResult sweep;
  std::map<double, MockTruth> truth;
};

TrackedSweep sweep_with_truth(MockDriver& d) {
  const vision::StereoPipeline pipeline(*d.calibration());
  TrackedSweep t;
  t.sweep = run_sweep(
      d, pipeline, SweepPlan{}, [] { return false; },
      [&](const SweepProgress& p) {
        if (p.phase == "capture") t.truth[p.pressure_kpa] = d.truth();
      });
  return t;
}

struct Case {
  std::string name;
  MockObject object;
  double max_median_error;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class SenseTubes : public testing::TestWithParam<Case> {};

}  // namespace

TEST_P(SenseTubes, RecoversTheCompressionCurveAndGap) {
  const Case& tc = GetParam();
  // The sample's measured width and gap from the study (samples.csv).
  const test::CsvTable samples = test::read_data_csv("samples.csv");
  const size_t row = samples.find_row("sample", tc.name);
  const double width = samples.number(row, "measured_od_mm");
  const double gap = samples.number(row, "gap_mm");
  ASSERT_GT(width, 0.0);
  const test::Curve table = test::compression_curve(tc.name);  // from (0, 0) on

  MockConfig c;  // default noise: 0.1 kPa pressure, 0.1 px pixels
  c.time_scale = 50.0;
  c.clock = MockClockMode::kStepped;
  c.object = tc.object;
  c.object_width_mm = width;
  c.gap_mm = gap;
  c.seed = 7;
  MockDriver d(c);
  ASSERT_TRUE(d.configure().ok);
  ASSERT_TRUE(d.activate().ok);
  const TrackedSweep tracked = sweep_with_truth(d);
  const SweepResult& sweep = tracked.sweep;
  const std::map<double, MockTruth>& truth = tracked.truth;
  const GripperModel model{default_srt_m3064_model(), default_srt_m3064_model()};
  const StiffnessProfile profile = sense_stiffness(sweep.input, model);

  std::cout << std::fixed << std::setprecision(3) << "  " << tc.name << ": width " << width
            << " mm, gap true " << gap << " sensed " << profile.gap_mm << " (left "
            << profile.left_gap_mm << ", right " << profile.right_gap_mm << ") mm, source "
            << sweep.gap_source << "\n"
            << "    P kPa | defl true  meas | defo mm | F sensed  F table | rel err | step\n";
  std::vector<double> errors;
  double covered_lo = 1e9, covered_hi = -1e9;
  for (const auto& p : profile.curve) {
    if (p.deformation_mm > 0.0) {
      covered_lo = std::min(covered_lo, p.deformation_mm);
      covered_hi = std::max(covered_hi, p.deformation_mm);
    }
  }
  for (const ProfileStep& s : profile.steps) {
    const MockTruth& t = truth.at(s.pressure_kpa);
    const double f_table = table.at(s.deformation_mm);
    double rel = std::numeric_limits<double>::quiet_NaN();
    if (s.accepted && s.deformation_mm >= 0.1 && std::isfinite(f_table)) {
      rel = std::abs(s.force_n - f_table) / f_table;
      errors.push_back(rel);
    }
    std::cout << "    " << std::setw(5) << s.pressure_kpa << " | " << std::setw(6)
              << 0.5 * (t.left.deflection_mm + t.right.deflection_mm) << " " << std::setw(6)
              << s.deflection_mm << " | " << std::setw(7) << s.deformation_mm << " | "
              << std::setw(7) << s.force_n << " " << std::setw(7) << f_table << " | "
              << std::setw(7) << rel << " | " << (s.accepted ? "ok" : s.reason) << "\n";
  }
  ASSERT_GE(errors.size(), 3u) << "too few covered steps to judge";
  std::sort(errors.begin(), errors.end());
  const double median = errors.size() % 2
                            ? errors[errors.size() / 2]
                            : 0.5 * (errors[errors.size() / 2 - 1] + errors[errors.size() / 2]);
  std::cout << "    covered deformation " << covered_lo << ".." << covered_hi << " mm, "
            << errors.size() << " steps compared, median relative force error " << 100.0 * median
            << " % (limit " << 100.0 * tc.max_median_error << " %)\n";
  EXPECT_LE(median, tc.max_median_error);
  EXPECT_NEAR(profile.gap_mm, gap, 0.05);
}

INSTANTIATE_TEST_SUITE_P(StudyTubes, SenseTubes,
                         // Limits with the independent truth (surface fingers, creeping tubes,
                         // 0.3 px, perturbed calibration), measured 5.2, 5.3, 6.5 and 8.8 %:
                         // the tube is captured ~1.5 s after settling, before it has relaxed to
                         // its compression curve (rho 0.15, tau 2 s), so the sensed force lies
                         // above the table. With the lines and no creep they were 5 % and 10 %.
                         testing::Values(Case{"thin", MockObject::kThin, 0.10},
                                         Case{"slim", MockObject::kSlim, 0.10},
                                         Case{"medium", MockObject::kMedium, 0.10},
                                         Case{"thick", MockObject::kThick, 0.12}),
                         [](const testing::TestParamInfo<Case>& i) { return i.param.name; });

// Two SPAs that behave differently (left 15 % stronger): the per-side path with per-side models
// recovers each side's deflection and force. The object is free, so it slides toward the weaker
// right finger until both forces are equal; the mean deformation is still the object's.
TEST(SenseAsymmetric, PerSideDeflectionAndForceWithPerSideModels) {
  MockConfig c;
  c.time_scale = 50.0;
  c.clock = MockClockMode::kStepped;
  c.object = MockObject::kMedium;
  c.left_force_scale = 1.15;
  MockDriver d(c);
  ASSERT_TRUE(d.configure().ok);
  ASSERT_TRUE(d.activate().ok);
  const TrackedSweep tracked = sweep_with_truth(d);
  const SweepResult& sweep = tracked.sweep;
  const std::map<double, MockTruth>& truth = tracked.truth;
  std::vector<SpaLine> left_lines = default_srt_m3064_model().lines();
  for (SpaLine& l : left_lines) {
    l.slope_n_per_mm *= 1.15;
    l.intercept_n *= 1.15;
  }
  const GripperModel model{SpaModel(left_lines, "left x1.15"), default_srt_m3064_model()};
  SensingOptions options;
  options.source = DeflectionSource::kPerSide;
  const StiffnessProfile profile = sense_stiffness(sweep.input, model, options);
  std::cout << std::fixed << std::setprecision(3)
            << "    P kPa | left defl true meas  F true  sensed | right defl true meas  F true  "
               "sensed\n";
  std::vector<double> errors;
  for (const ProfileStep& s : profile.steps) {
    if (!s.accepted) {
      // Past 70 kPa the object has pushed the weaker finger open past its rest (a deflection
      // below 0 mm): the model cannot say its force there.
      std::cout << "    " << std::setw(5) << s.pressure_kpa << " | rejected " << s.reason
                << ", right deflection true " << truth.at(s.pressure_kpa).right.deflection_mm
                << "\n";
      if (s.reason == "OUT_OF_MODEL") {
        EXPECT_LT(truth.at(s.pressure_kpa).right.deflection_mm, 0.15);
      }
      continue;
    }
    const MockTruth& t = truth.at(s.pressure_kpa);
    std::cout << "    " << std::setw(5) << s.pressure_kpa << " | " << t.left.deflection_mm << " "
              << s.left_deflection_mm << " " << t.left.force_n << " " << s.left_force_n << " | "
              << t.right.deflection_mm << " " << s.right_deflection_mm << " " << t.right.force_n
              << " " << s.right_force_n << "\n";
    EXPECT_GT(t.left.deflection_mm, t.right.deflection_mm);
    // Per side 0.15 mm: measured up to 0.111 mm with 0.3 px noise and the perturbed calibration
    // (a lateral shift of the principal point moves the sides in opposite directions); 0.05 mm
    // held with 0.1 px and the exact calibration.
    EXPECT_NEAR(s.left_deflection_mm, t.left.deflection_mm, 0.15);
    EXPECT_NEAR(s.right_deflection_mm, t.right.deflection_mm, 0.15);
    EXPECT_GT(t.object_shift_mm, 0.1);
    EXPECT_NEAR(t.left.force_n, t.right.force_n, 1e-6);
    EXPECT_NEAR(s.deformation_mm, 0.5 * (t.left.deformation_mm + t.right.deformation_mm), 0.15);
    errors.push_back(std::abs(s.left_force_n - t.left.force_n) / t.left.force_n);
    errors.push_back(std::abs(s.right_force_n - t.right.force_n) / t.right.force_n);
  }
  ASSERT_GE(errors.size(), 10u);
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2];
  std::cout << "    per-side median relative force error " << 100 * median << " %\n";
  EXPECT_LE(median, 0.05);
}
