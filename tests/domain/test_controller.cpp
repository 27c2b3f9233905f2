// The domain service on its own: a Controller over the mock driver and an in-memory storage, called
// with domain commands. No gRPC, no protobuf in sight: what the handlers do is convert only.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <thread>

#include "domain_setup.hpp"
#include "spg/core/classify.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/domain/controller.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/test/files.hpp"

using namespace spg;
using namespace spg::domain;

namespace {

using spg::test::read_data;

/// Records what the domain reports (from any thread, as a real sink must take it); may act on a
/// progress event (e.g. Stop).
struct RecordingSink final : EventSink {
  std::mutex mutex;
  std::vector<std::string> events;
  std::function<void()> on_progress;
  void operation(OpEvent kind, const std::string&, const std::string& name, const std::string&,
                 std::uint32_t, std::uint32_t, const std::string& reason) noexcept override {
    static const char* names[] = {"started", "progress", "completed", "failed", "cancelled"};
    if (kind != OpEvent::kProgress) {
      std::lock_guard<std::mutex> lock(mutex);
      events.push_back(name + " " + names[static_cast<int>(kind)] +
                       (reason.empty() ? "" : " " + reason));
    }
    if (kind == OpEvent::kProgress && on_progress) on_progress();
  }
  void profile(const StiffnessProfile&, const std::string& id,
               const std::string& label) noexcept override {
    std::lock_guard<std::mutex> lock(mutex);
    events.push_back("profile " + id + " " + label);
  }
};

class DomainTest : public ::testing::Test {
 protected:
  void SetUp() override {
    drivers::MockConfig c;
    c.time_scale = 100.0;
    c.seed = 5;
    driver_ = test_setup::active_stepped_mock(c);
    storage_ = test_setup::seeded_storage(true);
    ctl_ = std::make_unique<Controller>(Settings{}, *storage_, *driver_, &sink_);
  }

  /// Every stored item, to compare before and after a failed call.
  std::string snapshot() const {
    std::ostringstream os;
    for (const auto& m : storage_->list_models({}).items) os << m.id << m.name << m.active << ";";
    for (const auto& p : storage_->list_profiles({}).items) os << p.id << ";";
    for (const auto& t : storage_->all_templates()) os << t.tmpl.label << t.tmpl.points.size();
    return os.str();
  }
  std::string last_op_status() const {
    const auto ops = storage_->list_operations({1, ""}).items;
    return ops.empty() ? "" : ops[0].name + " " + ops[0].status_code + " " + ops[0].reason;
  }

  RecordingSink sink_;
  std::unique_ptr<drivers::MockDriver> driver_;
  std::unique_ptr<storage::Storage> storage_;
  std::unique_ptr<Controller> ctl_;
};

template <class F>
std::string reason_of(F&& body) {
  try {
    body();
  } catch (const spg::Error& e) {
    return e.reason();
  }
  return "NO_ERROR";
}

}  // namespace

TEST_F(DomainTest, SenseStoresAClassifiedProfileAndReportsIt) {
  const SenseOutcome out = ctl_->sense(SenseCommand{}, {});
  EXPECT_EQ(out.profile.id, "profile-1");
  EXPECT_EQ(out.profile.model_id, "model-1");
  EXPECT_EQ(out.profile.classification.label, "medium");  // the mock holds the medium tube
  EXPECT_EQ(storage_->latest_profile_id(), out.profile.id);
  EXPECT_EQ(ctl_->state().latest_profile_id, out.profile.id);
  EXPECT_EQ(ctl_->state().kind, StateKind::kIdle);
  EXPECT_DOUBLE_EQ(driver_->truth().commanded_kpa, 0.0);
  EXPECT_EQ(last_op_status(), "SenseStiffness OK ");
  ASSERT_GE(sink_.events.size(), 3u);
  EXPECT_EQ(sink_.events.front(), "SenseStiffness started");
  EXPECT_EQ(sink_.events[1], "profile profile-1 medium");
}

TEST_F(DomainTest, GraspPlansHoldsAndReleaseVents) {
  ctl_->sense(SenseCommand{}, {});
  GraspCommand plan_only;
  plan_only.target = ForceTarget{1.0};
  plan_only.dry_run = true;
  const GraspResult plan = ctl_->grasp(plan_only, {});
  EXPECT_EQ(plan.outcome, GraspOutcome::kPlanned);
  EXPECT_GT(plan.plan.pressure_kpa, 10.0);
  EXPECT_DOUBLE_EQ(driver_->truth().commanded_kpa, 0.0);  // a dry run moves nothing
  // Its log row is written once, complete, under the id the result names.
  const auto logged = storage_->list_operations({1, ""}).items;
  ASSERT_EQ(logged.size(), 1u);
  EXPECT_EQ(logged[0].id, plan.operation_id);
  EXPECT_EQ(last_op_status(), "Grasp OK ");
  EXPECT_TRUE(logged[0].end_unix_ms.has_value());

  GraspCommand open;
  open.target = ForceTarget{1.0};
  const GraspResult held = ctl_->grasp(open, {});
  EXPECT_EQ(held.outcome, GraspOutcome::kApplied);
  EXPECT_DOUBLE_EQ(driver_->truth().commanded_kpa, held.applied_pressure_kpa);
  EXPECT_EQ(ctl_->state().kind, StateKind::kHolding);
  // The mock's truth: the open-loop force lands near the target (the study's open loop).
  EXPECT_NEAR(driver_->truth().left.force_n, 1.0, 0.25);

  const ReleaseResult r = ctl_->release({});
  EXPECT_NEAR(r.pressure_kpa, 0.0, 0.5);
  EXPECT_EQ(ctl_->state().kind, StateKind::kIdle);
  EXPECT_DOUBLE_EQ(driver_->truth().commanded_kpa, 0.0);
}

TEST_F(DomainTest, AFailedSenseStoresNothingAndSaysWhy) {
  const std::string before = snapshot();
  driver_->inject(drivers::MockFault::kLeak, 30.0);
  EXPECT_EQ(reason_of([&] { ctl_->sense(SenseCommand{}, {}); }), "PRESSURE_SAG");
  EXPECT_EQ(snapshot(), before);
  EXPECT_EQ(last_op_status(), "SenseStiffness UNAVAILABLE PRESSURE_SAG");
  EXPECT_NE(ctl_->state().last_error.find("[PRESSURE_SAG]"), std::string::npos);
  EXPECT_DOUBLE_EQ(driver_->truth().commanded_kpa, 0.0);
}

TEST_F(DomainTest, StopDuringASweepIsStoppedNotALeak) {
  const std::string before = snapshot();
  int progress = 0;
  std::string interrupted;
  sink_.on_progress = [&] {
    if (++progress == 4) interrupted = ctl_->stop({}).interrupted_operation;
  };
  EXPECT_EQ(reason_of([&] { ctl_->sense(SenseCommand{}, {}); }), "STOPPED");
  EXPECT_EQ(interrupted, "SenseStiffness");
  EXPECT_EQ(snapshot(), before);
  const auto ops = storage_->list_operations({2, ""}).items;
  ASSERT_EQ(ops.size(), 2u);
  EXPECT_EQ(ops[0].name + " " + ops[0].status_code, "Stop OK");  // newest first
  EXPECT_EQ(ops[1].name + " " + ops[1].status_code + " " + ops[1].reason,
            "SenseStiffness ABORTED STOPPED");
  EXPECT_DOUBLE_EQ(driver_->truth().commanded_kpa, 0.0);
}

TEST_F(DomainTest, RampSenseStoresADenseProfileInLessDriverTime) {
  const int64_t t0 = driver_->now_ns();
  const SenseOutcome steps = ctl_->sense(SenseCommand{}, {});
  const double steps_s = static_cast<double>(driver_->now_ns() - t0) * 1e-9;
  SenseCommand c;
  c.mode = SenseMode::kRamp;
  const int64_t t1 = driver_->now_ns();
  const SenseOutcome ramp = ctl_->sense(c, {});
  const double ramp_s = static_cast<double>(driver_->now_ns() - t1) * 1e-9;
  EXPECT_EQ(steps.profile.profile.steps.size(), 11u);
  EXPECT_EQ(ramp.profile.profile.steps.size(), 101u);      // 0..100 kPa in 1 kPa points
  EXPECT_EQ(ramp.profile.classification.label, "medium");  // the mock holds the medium tube
  EXPECT_LT(ramp_s, steps_s / 3.0);                        // the mock's simulated clock
  EXPECT_EQ(last_op_status(), "SenseStiffness OK ");
  EXPECT_DOUBLE_EQ(driver_->truth().commanded_kpa, 0.0);
}

TEST_F(DomainTest, RampRateIsCheckedBeforeAnythingMoves) {
  const std::string before = snapshot();
  for (double rate : {-1.0, std::nan(""), 50.5}) {
    SenseCommand c;
    c.mode = SenseMode::kRamp;
    c.ramp_rate_kpa_per_s = rate;
    const int64_t t0 = driver_->now_ns();
    EXPECT_EQ(reason_of([&] { ctl_->sense(c, {}); }), "INVALID_PLAN") << rate;
    EXPECT_EQ(driver_->now_ns(), t0);
    EXPECT_EQ(last_op_status(), "SenseStiffness INVALID_ARGUMENT INVALID_PLAN");
  }
  EXPECT_EQ(snapshot(), before);
  SenseCommand steps;  // the steps ignore the rate
  steps.ramp_rate_kpa_per_s = -1.0;
  steps.pressures_kpa = {0, 50, 100};
  EXPECT_NO_THROW(ctl_->sense(steps, {}));
}

TEST_F(DomainTest, StopDuringARampIsStopped) {
  const std::string before = snapshot();
  int progress = 0;
  std::string interrupted;
  sink_.on_progress = [&] {
    if (++progress == 40) interrupted = ctl_->stop({}).interrupted_operation;
  };
  SenseCommand c;
  c.mode = SenseMode::kRamp;
  EXPECT_EQ(reason_of([&] { ctl_->sense(c, {}); }), "STOPPED");
  EXPECT_EQ(interrupted, "SenseStiffness");
  EXPECT_EQ(snapshot(), before);
  const auto ops = storage_->list_operations({2, ""}).items;
  ASSERT_EQ(ops.size(), 2u);
  EXPECT_EQ(ops[1].name + " " + ops[1].status_code + " " + ops[1].reason,
            "SenseStiffness ABORTED STOPPED");
  EXPECT_DOUBLE_EQ(driver_->truth().commanded_kpa, 0.0);
}

TEST_F(DomainTest, FitFromATableStoresAndActivates) {
  const auto points = parse_calibration_csv(read_data("spa_calibration_srt_m3064.csv"));
  FitCommand fit;
  fit.source = points;
  fit.activate = true;
  fit.name = "rig day 1";
  const FitOutcome out = ctl_->fit_model(fit, {});
  EXPECT_EQ(out.model.id, "model-2");
  EXPECT_TRUE(out.model.active);
  EXPECT_EQ(out.model.model.lines().size(), 10u);
  EXPECT_EQ(ctl_->state().left_active_model_id, "model-2");
  // The study's table holds 9 zero-force rows at 10 kPa and 2 outliers (docs/model.md).
  EXPECT_EQ(out.model.rejected.size(), 11u);
}

TEST_F(DomainTest, ACancelledFitStoresNothing) {
  const std::string before = snapshot();
  FitCommand fit;
  fit.source = parse_calibration_csv(read_data("spa_calibration_srt_m3064.csv"));
  CallContext gone;
  gone.cancelled = [] { return true; };
  EXPECT_EQ(reason_of([&] { ctl_->fit_model(fit, gone); }), "CANCELLED");
  EXPECT_EQ(snapshot(), before);
  EXPECT_EQ(last_op_status(), "FitSPAModel CANCELLED CANCELLED");
}

TEST_F(DomainTest, StoredRejectedPointsAreBounded) {
  // 3000 zero-force rows are rejected (NO_CONTACT) but only kMaxStoredRejected are kept.
  std::vector<CalibrationPoint> points;
  for (int i = 0; i < 3000; ++i) points.push_back({0.001 * i, 40.0, 0.0});
  for (int i = 0; i < 10; ++i) points.push_back({0.5 * i, 40.0, 1.0 - 0.05 * i});
  FitCommand fit;
  fit.source = points;
  const FitOutcome out = ctl_->fit_model(fit, {});
  EXPECT_EQ(out.model.rejected.size(), kMaxStoredRejected);
  EXPECT_EQ(out.model.rejected_omitted, 3000u - kMaxStoredRejected);
  EXPECT_EQ(storage_->get_model(out.model.id).rejected_omitted, 3000u - kMaxStoredRejected);
}

TEST_F(DomainTest, ErrorsEchoingHugeInputAreBounded) {
  const std::string huge(1 << 20, 'x');
  EXPECT_EQ(reason_of([&] { ctl_->set_active_model("model-" + huge, FingerSide::kBoth, {}); }),
            "MODEL_NOT_FOUND");
  const GripperStatus s = ctl_->state();
  EXPECT_LE(s.last_error.size(), kMaxErrorMessageBytes);
  EXPECT_EQ(s.last_error.rfind("[MODEL_NOT_FOUND]", 0), 0u) << s.last_error.substr(0, 80);
  const auto op = storage_->list_operations({1, ""}).items.at(0);
  EXPECT_LE(op.message.size(), kMaxErrorMessageBytes);
}

TEST_F(DomainTest, SettleParametersAreBounded) {
  SenseCommand c;
  c.settle_timeout_ms = 4294967295u;
  EXPECT_EQ(reason_of([&] { ctl_->sense(c, {}); }), "SETTLE_OUT_OF_RANGE");
  c = {};
  c.settle_consecutive_reads = 2147483647u;
  EXPECT_EQ(reason_of([&] { ctl_->sense(c, {}); }), "SETTLE_OUT_OF_RANGE");
  c.settle_consecutive_reads = 1000u;  // the limit itself is accepted (checked, not run)
  c.pressures_kpa = {0, 10, 10};
  EXPECT_EQ(reason_of([&] { ctl_->sense(c, {}); }), "DUPLICATE_PRESSURE");
  EXPECT_DOUBLE_EQ(driver_->truth().commanded_kpa, 0.0);
}

TEST_F(DomainTest, DeleteKeepsTheActiveModel) {
  EXPECT_EQ(reason_of([&] { ctl_->delete_model("model-1", {}); }), "MODEL_ACTIVE");
  EXPECT_EQ(ctl_->get_model("").id, "model-1");
  ctl_->delete_template("thin", {});
  EXPECT_EQ(reason_of([&] { ctl_->get_template("thin"); }), "TEMPLATE_NOT_FOUND");
}

// The domain driven from several threads at once (run under the tsan preset too): reads while a
// sweep runs, a second motion refused, a Stop that ends it.
TEST_F(DomainTest, ConcurrentReadsMotionsAndStop) {
  std::atomic<bool> running{true};
  std::atomic<int> reads{0}, refused{0};
  std::thread reader([&] {
    while (running) {
      (void)ctl_->state();
      (void)ctl_->latest_measurement();
      ++reads;
    }
  });
  std::string sense_reason;
  std::thread sweeper([&] { sense_reason = reason_of([&] { ctl_->sense(SenseCommand{}, {}); }); });
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (ctl_->state().kind != StateKind::kBusy && std::chrono::steady_clock::now() < give_up)
    std::this_thread::yield();
  for (int i = 0; i < 5; ++i) {
    GraspCommand raw;
    raw.target = PressureTarget{20.0};
    if (reason_of([&] { ctl_->grasp(raw, {}); }) == "MOTION_IN_PROGRESS") ++refused;
  }
  ctl_->stop({});
  sweeper.join();
  running = false;
  reader.join();
  EXPECT_EQ(refused, 5);
  EXPECT_EQ(sense_reason, "STOPPED");
  EXPECT_GT(reads, 0);
  EXPECT_EQ(ctl_->state().kind, StateKind::kIdle);
  EXPECT_DOUBLE_EQ(driver_->truth().commanded_kpa, 0.0);
}

// A dry run's log row is written behind the call (Storage::record_operation): it is in the log
// for the next read at once, and a clean stop (the controller, then the storage, destroyed)
// leaves every dry run's row in the file.
TEST(DomainOplog, DryRunRowsAreReadAtOnceAndSurviveACleanStop) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("spg_domain_oplog_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "spgd.db").string();
  std::vector<std::string> ids;
  {
    drivers::MockConfig c;
    c.time_scale = 100.0;
    auto driver = test_setup::active_stepped_mock(c);
    auto storage = test_setup::seeded_storage(false, path);
    Controller ctl(Settings{}, *storage, *driver, nullptr);
    GraspCommand plan;
    plan.target = PressureTarget{20.0};
    plan.dry_run = true;
    for (int i = 0; i < 3; ++i) {
      ids.push_back(ctl.grasp(plan, {}).operation_id);
      EXPECT_EQ(ctl.list_operations({1, ""}).items.at(0).id, ids.back());
    }
    ids.push_back(ctl.grasp(plan, {}).operation_id);  // not read before the stop
  }
  storage::Storage reopened(path);
  const auto ops = reopened.list_operations({}).items;
  ASSERT_EQ(ops.size(), ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    EXPECT_EQ(ops[ids.size() - 1 - i].id, ids[i]);
    EXPECT_EQ(ops[i].name + " " + ops[i].status_code, "Grasp OK");
  }
  std::filesystem::remove_all(dir);
}
