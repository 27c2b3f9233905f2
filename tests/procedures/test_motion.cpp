// The one actuation path: Stop during each procedure (sweep, settle, rig calibration, closed-loop
// grasp) and a failure inside each vent through the Motion, against the mock's ground truth (the
// pressure the simulated regulator was last commanded). No gRPC, no daemon.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "mock_setup.hpp"
#include "spg/core/sensing.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/procedures/grasp_loop.hpp"
#include "spg/procedures/motion.hpp"
#include "spg/procedures/rig.hpp"
#include "spg/procedures/settle.hpp"
#include "spg/procedures/sweep.hpp"
#include "spg/vision/pipeline.hpp"

using namespace spg;
using namespace spg::procedures;
using drivers::MockConfig;
using drivers::MockDriver;

namespace {

std::unique_ptr<MockDriver> active_mock(double time_scale = 50.0) {
  return test::active_mock(time_scale, 3);
}
using test::reason_of;

/// The pressure the regulator was last commanded, and that the owner reports.
void expect_vented(const MockDriver& d, const ActuationOwner& owner) {
  EXPECT_DOUBLE_EQ(d.truth().commanded_kpa, 0.0);
  const ActuationSnapshot s = owner.snapshot();
  EXPECT_DOUBLE_EQ(s.commanded_pressure_kpa, 0.0);
  EXPECT_FALSE(s.holding);
  EXPECT_TRUE(s.operation.empty()) << s.operation;
}

SweepPlan short_sweep() {
  SweepPlan plan;
  plan.pressures_kpa = {0, 20, 40, 60, 80};
  return plan;
}

/// A profile for the closed loop: a sweep of the mock's medium tube.
StiffnessProfile medium_profile(MockDriver& d, const vision::StereoPipeline& pipeline) {
  ActuationOwner owner(d);
  SweepPlan plan;
  const SweepResult r =
      owner.perform("sweep", "op-0", {}, [&](Motion& m) { return run_sweep(m, pipeline, plan); });
  const SpaModel& model = d.model();
  return sense_stiffness(r.input, GripperModel{model, model});
}

GraspLoopPlan closed_loop_plan(double target_n, double gap_mm) {
  GraspLoopPlan plan;
  plan.pressure_kpa = 40.0;
  plan.gap_mm = gap_mm;
  LoopTarget t;
  t.kind = TargetKind::kForce;
  t.value = target_n;
  t.max_iterations = 8;
  t.options.tolerance_n = 1e-6;  // never converged: the loop runs all its iterations
  plan.closed_loop = t;
  return plan;
}

}  // namespace

// ---- Stop ---------------------------------------------------------------------------------------

TEST(Stop, DuringEachPhaseOfASweepVentsAndReportsStopped) {
  // The pressure falls after the vent: whatever the sweep then sees (a sag, a settle that never
  // comes), the failure is STOPPED, never PRESSURE_SAG.
  for (const std::string phase : {"settle", "capture", "measured", "release"}) {
    auto d = active_mock();
    const vision::StereoPipeline pipeline(*d->calibration());
    ActuationOwner owner(*d);
    std::string interrupted;
    const std::string reason = reason_of([&] {
      owner.perform("SenseStiffness", "op-1", {}, [&](Motion& m) {
        return run_sweep(m, pipeline, short_sweep(), [&](const SweepProgress& p) {
          if (p.step == 2 && p.phase == phase && interrupted.empty()) interrupted = owner.stop();
        });
      });
    });
    EXPECT_EQ(reason, "STOPPED") << phase;
    EXPECT_EQ(interrupted, "SenseStiffness") << phase;
    expect_vented(*d, owner);
  }
}

TEST(Stop, DuringSettleVentsAndReportsStopped) {
  auto d = active_mock(1.0);  // real time: the settle to 80 kPa takes about a second
  ActuationOwner owner(*d);
  std::atomic<bool> done{false};
  std::string interrupted;
  std::thread stopper([&] {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!done && owner.snapshot().commanded_pressure_kpa == 0.0 &&
           std::chrono::steady_clock::now() < give_up)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    interrupted = owner.stop();
  });
  const std::string reason = reason_of([&] {
    owner.perform("Settle", "op-1", {}, [&](Motion& m) {
      settle_at(m, 80.0, SettleRule{});
      m.hold();
    });
  });
  done = true;
  stopper.join();
  EXPECT_EQ(reason, "STOPPED");
  EXPECT_EQ(interrupted, "Settle");
  expect_vented(*d, owner);
}

TEST(Stop, DuringRigCalibrationVentsAndReportsStopped) {
  auto d = active_mock(200.0);
  ActuationOwner owner(*d);
  RigCalibrationPlan plan;
  plan.pressures_kpa = {30, 60};
  const std::string reason = reason_of([&] {
    owner.perform("FitSPAModel", "op-1", {}, [&](Motion& m) {
      return run_rig_calibration(m, plan, [&](const RigProgress& p) {
        if (p.point == 45) owner.stop();
      });
    });
  });
  EXPECT_EQ(reason, "STOPPED");
  expect_vented(*d, owner);
}

TEST(Stop, DuringAClosedLoopGraspVentsAndReportsStopped) {
  auto d = active_mock();
  const vision::StereoPipeline pipeline(*d->calibration());
  const StiffnessProfile profile = medium_profile(*d, pipeline);
  const GraspPlanner planner(profile);
  ActuationOwner owner(*d);
  int readings = 0;
  const std::string reason = reason_of([&] {
    owner.perform("Grasp", "op-1", {}, [&](Motion& m) {
      return run_grasp(m, closed_loop_plan(1.0, profile.gap_mm), d->model(), &pipeline, &planner,
                       [&](const TipReading&) {
                         if (++readings == 3) owner.stop();
                       });
    });
  });
  EXPECT_EQ(reason, "STOPPED");
  EXPECT_EQ(readings, 3);
  expect_vented(*d, owner);
}

TEST(Stop, AfterTheLastSettleOfAnOpenLoopGraspTheGraspIsNotHeld) {
  // The race of a Stop with the end of a grasp: the Stop lands after the pressure settled but
  // before the grasp is handed over. The grasp must fail STOPPED, not report itself held at 0 kPa.
  auto d = active_mock();
  const vision::StereoPipeline pipeline(*d->calibration());
  ActuationOwner owner(*d);
  GraspLoopPlan plan;
  plan.pressure_kpa = 50.0;
  const std::string reason = reason_of([&] {
    owner.perform("Grasp", "op-1", {}, [&](Motion& m) {
      return run_grasp(m, plan, d->model(), &pipeline, nullptr,
                       [&](const TipReading&) { owner.stop(); });
    });
  });
  EXPECT_EQ(reason, "STOPPED");
  expect_vented(*d, owner);
}

TEST(Stop, NoCommandReachesTheRegulatorAfterAStop) {
  auto d = active_mock();
  ActuationOwner owner(*d);
  Motion m = owner.begin("Grasp", "op-1");
  m.command_pressure_kpa(30.0);
  EXPECT_DOUBLE_EQ(d->truth().commanded_kpa, 30.0);
  EXPECT_EQ(owner.stop(), "Grasp");
  EXPECT_EQ(reason_of([&] { m.command_pressure_kpa(60.0); }), "STOPPED");
  EXPECT_EQ(reason_of([&] { m.rig_move_to_mm(1.0); }), "STOPPED");
  EXPECT_EQ(reason_of([&] { m.hold(); }), "STOPPED");
  EXPECT_DOUBLE_EQ(d->truth().commanded_kpa, 0.0);
}

// ---- Failures -----------------------------------------------------------------------------------

TEST(Failure, InsideASweepVents) {
  auto d = active_mock();
  const vision::StereoPipeline pipeline(*d->calibration());
  ActuationOwner owner(*d);
  const std::string reason = reason_of([&] {
    owner.perform("SenseStiffness", "op-1", {}, [&](Motion& m) {
      return run_sweep(m, pipeline, short_sweep(), [&](const SweepProgress& p) {
        if (p.step == 2 && p.phase == "capture") d->inject(drivers::MockFault::kLeak, 20.0);
      });
    });
  });
  EXPECT_EQ(reason, "PRESSURE_SAG");
  expect_vented(*d, owner);
}

TEST(Failure, InsideASettleVents) {
  auto d = active_mock();
  d->inject(drivers::MockFault::kSensorStuck);
  ActuationOwner owner(*d);
  const std::string reason = reason_of([&] {
    owner.perform("Settle", "op-1", {}, [&](Motion& m) { settle_at(m, 70.0, SettleRule{}); });
  });
  EXPECT_EQ(reason, "PRESSURE_SENSOR_STUCK");
  expect_vented(*d, owner);
}

TEST(Failure, InsideARigCalibrationVents) {
  auto d = active_mock(200.0);
  d->inject(drivers::MockFault::kRigStall, 3.0);
  ActuationOwner owner(*d);
  RigCalibrationPlan plan;
  plan.pressures_kpa = {40};
  const std::string reason = reason_of([&] {
    owner.perform("FitSPAModel", "op-1", {},
                  [&](Motion& m) { return run_rig_calibration(m, plan); });
  });
  EXPECT_EQ(reason, "RIG_STALLED");
  expect_vented(*d, owner);
}

TEST(Failure, InsideAClosedLoopGraspVents) {
  auto d = active_mock();
  const vision::StereoPipeline pipeline(*d->calibration());
  const StiffnessProfile profile = medium_profile(*d, pipeline);
  const GraspPlanner planner(profile);
  ActuationOwner owner(*d);
  int readings = 0;
  const std::string reason = reason_of([&] {
    owner.perform("Grasp", "op-1", {}, [&](Motion& m) {
      return run_grasp(m, closed_loop_plan(1.0, profile.gap_mm), d->model(), &pipeline, &planner,
                       [&](const TipReading&) {
                         if (++readings == 2) d->inject(drivers::MockFault::kCameraLost);
                       });
    });
  });
  EXPECT_EQ(reason, "CAMERA_LOST");
  d->clear_faults();
  expect_vented(*d, owner);
}

// ---- Hand-over and exclusion --------------------------------------------------------------------

TEST(Motion, AHeldGraspKeepsItsPressureUntilTheNextMotion) {
  auto d = active_mock();
  const vision::StereoPipeline pipeline(*d->calibration());
  ActuationOwner owner(*d);
  GraspLoopPlan plan;
  plan.pressure_kpa = 45.0;
  const GraspExecution run = owner.perform("Grasp", "op-1", {}, [&](Motion& m) {
    return run_grasp(m, plan, d->model(), &pipeline, nullptr);
  });
  EXPECT_EQ(run.outcome, GraspOutcome::kApplied);
  EXPECT_DOUBLE_EQ(d->truth().commanded_kpa, 45.0);
  EXPECT_TRUE(owner.snapshot().holding);
  EXPECT_TRUE(owner.snapshot().operation.empty());
  {
    Motion next = owner.begin("Release", "op-2");
    EXPECT_FALSE(owner.snapshot().holding);
  }  // ends without hold: vents
  expect_vented(*d, owner);
}

TEST(Motion, ASecondMotionIsRefusedNamingTheFirst) {
  auto d = active_mock();
  ActuationOwner owner(*d);
  Motion first = owner.begin("SenseStiffness", "op-7");
  try {
    owner.begin("Grasp", "op-8");
    FAIL() << "a second motion began";
  } catch (const MotionInProgress& e) {
    EXPECT_EQ(e.operation(), "SenseStiffness");
    EXPECT_EQ(e.operation_id(), "op-7");
  }
}

TEST(Motion, CancelByTheCallerVentsAndIsCancelled) {
  auto d = active_mock();
  const vision::StereoPipeline pipeline(*d->calibration());
  ActuationOwner owner(*d);
  int polls = 0;
  const std::string reason = reason_of([&] {
    owner.perform(
        "SenseStiffness", "op-1", [&] { return ++polls > 60; },
        [&](Motion& m) { return run_sweep(m, pipeline, short_sweep()); });
  });
  EXPECT_EQ(reason, "CANCELLED");
  expect_vented(*d, owner);
}

// Several threads drive one owner at once (run under the tsan preset too): begin, command, hold,
// Stop and snapshots interleave; afterwards no motion is left and the regulator is vented.
TEST(Motion, ConcurrentMotionsStopsAndReadsStayConsistent) {
  auto d = active_mock(1000.0);
  ActuationOwner owner(*d);
  std::atomic<int> ran{0}, refused{0}, stopped{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 3; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 200; ++i) {
        try {
          owner.perform("Work", "op-" + std::to_string(t), {}, [&](Motion& m) {
            m.command_pressure_kpa(10.0 + t);
            m.set_progress(static_cast<std::uint32_t>(i), 200);
            if (i % 3 == 0) m.hold();
          });
          ++ran;
        } catch (const MotionInProgress&) {
          ++refused;
        } catch (const Aborted&) {
          ++stopped;
        }
      }
    });
  }
  threads.emplace_back([&] {
    for (int i = 0; i < 200; ++i) {
      owner.stop();
      (void)owner.snapshot();
    }
  });
  for (auto& th : threads) th.join();
  owner.stop();
  EXPECT_EQ(ran + refused + stopped, 600);
  EXPECT_GT(ran, 0);
  expect_vented(*d, owner);
}
