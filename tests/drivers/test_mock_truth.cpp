// The mock's truth is independent of what sensing inverts (issue 11, section 1): the fingers
// follow a surface fitted to the raw calibration table, the objects creep and have hysteresis,
// the pipeline's calibration is perturbed, and templates come from a simulated compression test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "procedure_shim.hpp"
#include "spg/core/study_tables.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/test/study.hpp"

using namespace spg;
using namespace spg::drivers;

namespace {

MockConfig stepped(MockObject object) {
  MockConfig c;
  c.time_scale = 1e4;
  c.clock = MockClockMode::kStepped;
  c.object = object;
  return c;
}

/// Mean of both sides' deformation after holding `kpa` for `hold_s` from the current state.
double deformation_after(MockDriver& d, double kpa, double hold_s) {
  EXPECT_TRUE(d.set_pressure_kpa(test_key(), kpa).ok);
  d.sleep_for_s(hold_s);
  const MockTruth t = d.truth();
  return 0.5 * (t.left.deformation_mm + t.right.deformation_mm);
}

}  // namespace

TEST(MockTruth, FingerSurfaceFollowsTheRawCalibrationNotTheLines) {
  // The rig measures the mock's fingers (no load cell noise) on Table 4's grid.
  MockConfig c = stepped(MockObject::kNone);
  c.load_cell_noise_n = 0.0;
  c.load_cell_resolution_n = 0.0;
  MockDriver d(c);
  ASSERT_TRUE(d.configure().ok);
  ASSERT_TRUE(d.activate().ok);
  const std::vector<CalibrationPoint> rig =
      run_rig_calibration(d, RigCalibrationPlan{}, [] { return false; });
  const std::vector<CalibrationPoint> table = parse_calibration_csv(study_calibration_csv());
  const SpaModel& lines = default_srt_m3064_model();
  // Against the raw table: the surface describes it about as well as the ten lines (which have
  // 20 parameters against its 11), and it is not the lines: it differs from them by more than a
  // load cell resolution at most grid points.
  double sse_surface = 0.0, sse_lines = 0.0, diff_lines = 0.0;
  int n = 0, differ = 0;
  for (const auto& t : table) {
    if (t.force_n <= 0.0) continue;
    for (const auto& r : rig) {
      if (r.pressure_kpa != t.pressure_kpa || std::fabs(r.deflection_mm - t.deflection_mm) > 1e-9)
        continue;
      if (r.force_n <= 0.0) continue;
      const double line = lines.force_n(t.deflection_mm, t.pressure_kpa);
      // The table's two known defects (tests/data/PROVENANCE.md) are outliers of both fits.
      if (std::fabs(t.force_n - line) > 0.08) continue;
      sse_surface += (r.force_n - t.force_n) * (r.force_n - t.force_n);
      sse_lines += (line - t.force_n) * (line - t.force_n);
      diff_lines += (r.force_n - line) * (r.force_n - line);
      differ += std::fabs(r.force_n - line) > 0.001;
      ++n;
    }
  }
  ASSERT_GT(n, 350);
  const double rms_surface = std::sqrt(sse_surface / n), rms_lines = std::sqrt(sse_lines / n);
  std::printf(
      "  %d raw points: RMS residual surface %.4f N, lines %.4f N; surface - lines RMS "
      "%.4f N, %d points differ by > 1 mN\n",
      n, rms_surface, rms_lines, std::sqrt(diff_lines / n), differ);
  EXPECT_LT(rms_surface, 2.0 * rms_lines);
  EXPECT_GT(differ, n / 2);
}

TEST(MockTruth, FingerSurfaceIsPhysicalBelowTheCalibratedPressures) {
  MockDriver d(stepped(MockObject::kNone));
  ASSERT_TRUE(d.configure().ok);
  // Zero force at zero pressure: the free tip rests at 0 mm; the free deflection grows with
  // pressure, continuously through the lowest calibrated pressure.
  EXPECT_NEAR(d.solve_side(true, 0.0).deflection_mm, 0.0, 1e-6);
  double last = 0.0;
  for (double p = 1.0; p <= 15.0; p += 1.0) {  // at 20 kPa the free tip reaches the midline
    const double free = d.solve_side(true, p).deflection_mm;
    EXPECT_GT(free, last) << p;
    last = free;
  }
  const double below = d.solve_side(true, 9.999).deflection_mm;
  const double at = d.solve_side(true, 10.0).deflection_mm;
  EXPECT_NEAR(below, at, 0.01);
}

TEST(MockTruth, ObjectCreepsTowardItsStaticCurveAndUnloadsOnAnother) {
  MockDriver d(stepped(MockObject::kMedium));
  ASSERT_TRUE(d.configure().ok);
  ASSERT_TRUE(d.activate().ok);
  const MockSideTruth relaxed = d.solve_side(true, 50.0);  // static: the compression curve
  const double early = deformation_after(d, 50.0, 0.5);
  const double later = deformation_after(d, 50.0, 2.0);
  const double settled = deformation_after(d, 50.0, 30.0);
  std::printf(
      "  medium at 50 kPa: deformation %.4f (0.5 s) %.4f (2.5 s) %.4f (32.5 s), static "
      "%.4f mm\n",
      early, later, settled, relaxed.deformation_mm);
  EXPECT_LT(early, later);
  EXPECT_LT(later, settled);
  EXPECT_NEAR(settled, relaxed.deformation_mm, 0.002);
  // Hysteresis: at 30 kPa after 80 kPa the tube, unloaded, gives less force for its deformation:
  // the tips sit deeper than on a fresh loading to 30 kPa (both relaxed).
  const double unloaded = (deformation_after(d, 80.0, 30.0), deformation_after(d, 30.0, 30.0));
  deformation_after(d, 0.0, 30.0);
  const double loaded = deformation_after(d, 30.0, 30.0);
  std::printf("  medium at 30 kPa: deformation %.4f loading, %.4f after 80 kPa\n", loaded,
              unloaded);
  EXPECT_NEAR(loaded, d.solve_side(true, 30.0).deformation_mm, 0.002);
  EXPECT_GT(unloaded, loaded + 0.02);
}

TEST(MockTruth, PipelineCalibrationIsPerturbedByRealisticAmounts) {
  MockConfig c = stepped(MockObject::kMedium);
  MockDriver d(c);
  ASSERT_TRUE(d.configure().ok);
  const vision::StereoCalibration got = *d.calibration(), truth = d.true_calibration();
  const double df = got.K1(0, 0) / truth.K1(0, 0) - 1.0;
  const double dc = got.K1(0, 2) - truth.K1(0, 2);
  const double db = got.T[0] / truth.T[0] - 1.0;
  std::printf("  seed %u: focal %+.3f %%, cx %+.2f px, baseline %+.3f %%\n", c.seed, 100 * df, dc,
              100 * db);
  EXPECT_NE(df, 0.0);
  EXPECT_LT(std::fabs(df), 0.015);  // 5 sigma of 0.3 %
  EXPECT_LT(std::fabs(dc), 7.5);    // 5 sigma of 1.5 px
  EXPECT_LT(std::fabs(db), 0.015);
  c.calibration_error = 0.0;
  MockDriver exact(c);
  ASSERT_TRUE(exact.configure().ok);
  EXPECT_EQ(exact.calibration()->K1(0, 0), truth.K1(0, 0));
  EXPECT_EQ(exact.calibration()->T[0], truth.T[0]);
}

TEST(MockTruth, CompressionTestTemplateIsMeasuredFromTheMock) {
  const test::Curve table = test::compression_curve("medium");
  MockConfig c = stepped(MockObject::kMedium);
  c.object_creep = 0.0;
  c.load_cell_noise_n = 0.0;
  c.load_cell_resolution_n = 0.0;
  const StiffnessTemplate exact = simulated_compression_test(c);
  ASSERT_EQ(exact.points.size(), 60u);
  EXPECT_EQ(exact.label, "medium");
  // Without creep and noise the stage reads the mock's static curve, which is the table smoothed
  // (within 0.02 N of it, tested below).
  const auto backbone = mock_static_curve(c);
  for (const auto& p : exact.points) {
    EXPECT_NEAR(p.force_n, backbone(p.deformation_mm), 1e-12);
    EXPECT_NEAR(p.force_n, table.at(p.deformation_mm), 0.02);
  }
  // With creep and noise (the defaults) the stepwise test reads above the static curve, by less
  // than the creep's share.
  const StiffnessTemplate measured = simulated_compression_test(stepped(MockObject::kMedium));
  int above = 0;
  for (const auto& p : measured.points) {
    const double f = table.at(p.deformation_mm);
    above += p.force_n > f;
    EXPECT_LT(p.force_n, f * 1.15 + 0.01) << p.deformation_mm;
  }
  EXPECT_GT(above, 50);
}

namespace {

const char* kTubes[] = {"thin", "slim", "medium", "thick"};
const MockObject kTubeObjects[] = {MockObject::kThin, MockObject::kSlim, MockObject::kMedium,
                                   MockObject::kThick};

}  // namespace

TEST(MockTruth, UnsmoothedTubeIsTheTableWithARunningMaximum) {
  for (int t = 0; t < 4; ++t) {
    MockConfig c = stepped(kTubeObjects[t]);
    c.tube_smoothing_mm = 0.0;
    const auto backbone = mock_static_curve(c);
    const test::Curve table = test::compression_curve(kTubes[t]);
    double running_max = 0.0;
    for (size_t i = 0; i < table.x.size(); ++i) {
      running_max = std::max(running_max, table.y[i]);
      EXPECT_NEAR(backbone(table.x[i]), running_max, 1e-12) << kTubes[t];
    }
    EXPECT_EQ(backbone(0.0), 0.0);
  }
}

// The default tube is the table (with its running maximum) smoothed: as close to it as the study's
// load cell reads (about 5 mN), non-decreasing, 0 at 0, and with a continuous stiffness, where the
// table interpolated linearly has a slope that jumps at every 0.1 mm reading.
TEST(MockTruth, SmoothedTubeStaysWithinTheLoadCellsAccuracyOfTheTable) {
  for (int t = 0; t < 4; ++t) {
    MockConfig c = stepped(kTubeObjects[t]);
    const auto smooth = mock_static_curve(c);
    c.tube_smoothing_mm = 0.0;
    const auto linear = mock_static_curve(c);
    const test::Curve table = test::compression_curve(kTubes[t]);
    double sq = 0.0, worst = 0.0, running_max = 0.0;
    for (size_t i = 0; i < table.x.size(); ++i) {
      running_max = std::max(running_max, table.y[i]);  // the thin tube's last reading dips
      const double e = smooth(table.x[i]) - running_max;
      sq += e * e;
      worst = std::max(worst, std::fabs(e));
    }
    const double rms = std::sqrt(sq / static_cast<double>(table.x.size()));
    std::printf("  %s: smoothed - table rms %.4f N, max %.4f N\n", kTubes[t], rms, worst);
    EXPECT_LT(rms, 0.0065) << kTubes[t];
    EXPECT_LT(worst, 0.03) << kTubes[t];
    EXPECT_EQ(smooth(0.0), 0.0);
    // Slope jumps across each reading (0.1 .. 7 mm): finite differences 1e-4 mm either side.
    const double h = 1e-4;
    double jump = 0.0, jump_linear = 0.0, previous = 0.0;
    for (int k = 1; k <= 70; ++k) {
      const double x = 0.1 * k;
      const auto slope = [](const std::function<double(double)>& f, double a, double b) {
        return (f(b) - f(a)) / (b - a);
      };
      jump = std::max(jump, std::fabs(slope(smooth, x, x + h) - slope(smooth, x - h, x)));
      jump_linear =
          std::max(jump_linear, std::fabs(slope(linear, x, x + h) - slope(linear, x - h, x)));
    }
    std::printf("  %s: largest slope jump at a reading %.4f N/mm (table linearly: %.3f)\n",
                kTubes[t], jump, jump_linear);
    EXPECT_LT(jump, 0.01) << kTubes[t];
    EXPECT_GT(jump_linear, 0.2) << kTubes[t];
    for (double x = 0.0; x <= 8.0; x += 0.005) {
      const double f = smooth(x);
      EXPECT_GE(f, previous - 1e-12) << kTubes[t] << " at " << x;
      previous = f;
    }
  }
}

// The truth's stiffness is the slope of the static curve at the true deformation.
TEST(MockTruth, TruthStiffnessIsTheSlopeOfTheStaticCurve) {
  MockConfig c = stepped(MockObject::kSlim);
  c.object_creep = 0.0;
  MockDriver d(c);
  ASSERT_TRUE(d.configure().ok);
  ASSERT_TRUE(d.activate().ok);
  const auto backbone = mock_static_curve(c);
  for (double kpa : {20.0, 50.0, 80.0}) {
    deformation_after(d, kpa, 5.0);
    const MockSideTruth s = d.truth().left;
    ASSERT_TRUE(s.touching);
    const double h = 1e-4, x = s.deformation_mm;
    const double slope = (backbone(x + h) - backbone(x - h)) / (2 * h);
    EXPECT_NEAR(s.stiffness_n_per_mm, slope, 1e-5) << kpa;
  }
}
