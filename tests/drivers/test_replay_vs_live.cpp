// A replay recording made once from rendered frames of a known scene (the tip pixels written in
// the replay format) gives, through the replay driver, the same deflections as the live mock path.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>

#include "procedure_shim.hpp"
#include "spg/drivers/factory.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/drivers/replay.hpp"
#include "spg/test/files.hpp"
#include "spg/vision/calibration.hpp"

using namespace spg;
using namespace spg::drivers;

TEST(ReplayVsLive, SameDeflectionsAsTheLiveRenderedPath) {
  MockConfig c;
  c.time_scale = 50.0;
  c.clock = MockClockMode::kStepped;
  c.camera = MockCamera::kImages;
  c.object = MockObject::kSlim;
  c.occlusion_deformation_mm = 1e9;  // keep every step visible for the comparison
  MockDriver live(c);
  ASSERT_TRUE(live.configure().ok);
  ASSERT_TRUE(live.activate().ok);
  const vision::StereoPipeline pipeline(*live.calibration());
  SweepPlan plan;
  plan.pressures_kpa = {20, 40, 60, 80, 100};
  plan.rest_frames = 1;
  {
    Result<Frame> f = live.capture();
    ASSERT_TRUE(f.ok() && f.value.images);
    const vision::FrameMeasurement m = pipeline.measure(*f.value.images);
    ASSERT_TRUE(m.valid) << m.reason << " " << m.detail;
    ASSERT_TRUE(m.has_object) << "rest frame without object edges: " << m.object_reason << " "
                              << m.object_detail;
  }
  std::map<double, MockTruth> truth;
  const SweepResult a = run_sweep(
      live, pipeline, plan, [] { return false; },
      [&](const SweepProgress& p) {
        if (p.phase == "capture") truth[p.pressure_kpa] = live.truth();
      });
  ASSERT_TRUE(a.rest.valid) << a.rest.reason;
  // The recording: the rest frame as the 0 kPa row, then every step's detected tip/edge pixels.
  std::vector<ReplayStep> rec;
  rec.push_back({0.0, a.rest.observation, {}, {}});
  for (const SweepFrame& f : a.frames) {
    ASSERT_TRUE(f.valid) << f.pressure_kpa << " kPa: " << f.reason << " " << f.detail;
    rec.push_back({f.pressure_kpa, f.measurement.observation, {}, {}});
  }
  const std::string dir = testing::TempDir();
  test::write_file(dir + "/replay_live.csv", write_replay_csv(rec, "rendered slim tube sweep"));
  test::write_file(dir + "/replay_live_cal.yaml",
                   vision::calibration_to_string(*live.calibration()));
  auto replay = make_driver("replay", {{"recording", dir + "/replay_live.csv"},
                                       {"calibration_file", dir + "/replay_live_cal.yaml"}});
  ASSERT_TRUE(replay->configure().ok);
  ASSERT_TRUE(replay->activate().ok);
  const vision::StereoPipeline replay_pipeline(*replay->calibration());
  const SweepResult b = run_sweep(*replay, replay_pipeline, plan, [] { return false; });
  ASSERT_EQ(a.frames.size(), b.frames.size());
  std::cout << std::fixed << std::setprecision(5)
            << "  P kPa | true defl | live left  right  sym | replay left  right  sym\n";
  for (size_t i = 0; i < a.frames.size(); ++i) {
    const vision::SideDeflection& x = a.frames[i].deflection;
    const vision::SideDeflection& y = b.frames[i].deflection;
    const MockTruth& t = truth[a.frames[i].pressure_kpa];
    std::cout << "  " << std::setw(5) << a.frames[i].pressure_kpa << " | " << t.left.deflection_mm
              << " | " << x.left_mm << " " << x.right_mm << " " << x.symmetric_mm << " | "
              << y.left_mm << " " << y.right_mm << " " << y.symmetric_mm << "\n";
    ASSERT_TRUE(b.frames[i].valid) << b.frames[i].reason;
    EXPECT_NEAR(y.left_mm, x.left_mm, 1e-5);
    EXPECT_NEAR(y.right_mm, x.right_mm, 1e-5);
    EXPECT_NEAR(y.symmetric_mm, x.symmetric_mm, 1e-5);
    // And both are the truth, to the renderer's accuracy.
    // 0.08 mm: measured up to 0.058 mm with the perturbed calibration the pipeline gets (0.05
    // held with the exact one).
    EXPECT_NEAR(x.left_mm, t.left.deflection_mm, 0.08);
    EXPECT_NEAR(x.right_mm, t.right.deflection_mm, 0.08);
  }
  EXPECT_NEAR(b.input.left_gap_mm, a.input.left_gap_mm, 1e-5);
  EXPECT_NEAR(b.input.right_gap_mm, a.input.right_gap_mm, 1e-5);
  std::cout << "  gaps live " << a.input.left_gap_mm << " / " << a.input.right_gap_mm << " replay "
            << b.input.left_gap_mm << " / " << b.input.right_gap_mm << " true " << c.gap_mm
            << " mm\n";
}
