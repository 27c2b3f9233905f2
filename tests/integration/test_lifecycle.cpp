// The daemon's life around the calls: first start, bad configs, one motion at a time (ABORTED),
// a deadline that expires mid-sweep, SIGTERM mid-sweep, and a restart on the same storage.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <thread>

#include "daemon.hpp"
#include "spg/client/client.hpp"

namespace spg::test {
namespace {

using namespace std::chrono_literals;
using client::RpcError;

// A slow mock (5 simulated seconds per real second, a full sweep ~20 s): far longer than any
// call below needs to see it running.
constexpr double kSlow = 5.0;

/// Polls GetState (bounded: at most ~30 s) until `pred` holds; returns the last state.
template <class Pred>
v1::GripperState wait_state(const client::Client& c, Pred pred) {
  v1::GripperState s;
  for (int i = 0; i < 3000; ++i) {
    s = c.get_state().state();
    if (pred(s)) return s;
    std::this_thread::sleep_for(10ms);
  }
  ADD_FAILURE() << "state never reached: " << s.ShortDebugString();
  return s;
}

bool busy(const v1::GripperState& s) { return s.kind() == v1::GRIPPER_STATE_KIND_BUSY; }
bool not_busy(const v1::GripperState& s) { return s.kind() != v1::GRIPPER_STATE_KIND_BUSY; }

/// A motion running on its own thread; remembers how it ended.
class Background {
 public:
  explicit Background(const std::function<void()>& call)
      : thread_([this, call] {
          try {
            call();
            ok_ = true;
          } catch (const RpcError& e) {
            code_ = e.code();
          }
        }) {}
  ~Background() { join(); }
  void join() {
    if (thread_.joinable()) thread_.join();
  }
  bool ok() const { return ok_; }
  grpc::StatusCode code() const { return code_; }

 private:
  std::atomic<bool> ok_{false};
  std::atomic<grpc::StatusCode> code_{grpc::StatusCode::OK};
  std::thread thread_;
};

v1::SenseStiffnessRequest short_sweep() {
  v1::SenseStiffnessRequest r;
  for (double p : {0.0, 30.0, 60.0}) r.add_pressures_kpa(p);
  return r;
}

TEST(Lifecycle, FirstStartHasTheShippedModelAndTheMocksMeasuredTemplates) {
  TempDir dir("spg-first");
  Daemon daemon(dir.path());
  const client::Client c({daemon.address(), 30s});
  const auto models = c.list_models();
  ASSERT_EQ(models.models_size(), 1);
  EXPECT_TRUE(models.models(0).active());
  EXPECT_EQ(models.models(0).source(), "builtin");
  EXPECT_EQ(models.models(0).lines_size(), 10);
  std::vector<std::string> labels;
  const auto templates_list = c.list_templates();
  for (const auto& t : templates_list.templates()) labels.push_back(t.label());
  std::sort(labels.begin(), labels.end());
  EXPECT_EQ(labels, (std::vector<std::string>{"medium", "slim", "thick", "thin"}));
  // On the mock the seeded templates are the mock's tubes measured by its own simulated
  // compression test (docs/daemon.md), not the study's Table 18 that defines those tubes: medium
  // at 2.5 mm is near Table 18's 1.763 N (the tube is that table) but not a copy of it.
  const auto medium = c.get_template("medium");
  EXPECT_EQ(medium.source(), "mock_compression_test");
  bool found = false;
  for (const auto& p : medium.points()) {
    if (std::fabs(p.deformation_mm() - 2.5) < 1e-9) {
      found = true;
      EXPECT_NEAR(p.force_n(), 1.763, 0.05);
      EXPECT_NE(p.force_n(), 1.763);
    }
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(c.get_state().state().kind(), v1::GRIPPER_STATE_KIND_IDLE);
  EXPECT_EQ(daemon.stop(), 0);
}

TEST(Lifecycle, BadConfigStopsStartupNamingTheKey) {
  TempDir dir("spg-badcfg");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"driver.object", "driver:\n  kind: mock\n  object: marshmallow\n"},
      {"listen_port", "listen_port: 5\n"},
      {"listen", "listen: 127.0.0.1:99999\n"},
      {"safety.max_pressure_kpa", "safety:\n  max_pressure_kpa: 1000\n"}};
  for (const auto& [key, yaml] : cases) {
    const auto config = dir.path() / "bad.yaml";
    write_file(config, "storage:\n  path: " + (dir.path() / "x.db").string() + "\n" + yaml);
    const auto r = run_process({spgd_path(), "--config", config.string(), "--address-file",
                                (dir.path() / "addr").string()},
                               dir.path(), std::chrono::seconds(30));
    EXPECT_FALSE(r.timed_out) << key;
    EXPECT_NE(r.exit_code, 0) << key;
    EXPECT_NE((r.err + r.out).find(key), std::string::npos) << key << ": " << r.err << r.out;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "addr")) << key;
  }
}

TEST(Lifecycle, ASecondMotionIsAbortedWhileReadsGoOn) {
  TempDir dir("spg-abort");
  Daemon daemon(dir.path(), DaemonOptions::for_object("medium", kSlow));
  const client::Client c({daemon.address(), 120s});
  Background sweep([&] { c.sense(); });
  const auto running = wait_state(c, busy);
  EXPECT_EQ(running.operation(), "SenseStiffness");

  for (int which = 0; which < 3; ++which) {
    try {
      if (which == 0) c.sense(short_sweep());
      if (which == 1) {
        v1::GraspRequest g;
        g.set_target_pressure_kpa(30);
        c.grasp(g);
      }
      if (which == 2) c.release();
      ADD_FAILURE() << "motion " << which << " was not refused";
    } catch (const RpcError& e) {
      EXPECT_EQ(e.code(), grpc::StatusCode::ABORTED) << e.what();
      EXPECT_EQ(e.detail().running_operation(), "SenseStiffness") << e.what();
      EXPECT_EQ(e.detail().running_operation_id(), running.operation_id());
    }
  }
  // Reads are not blocked by the running sweep.
  EXPECT_EQ(c.get_info().driver_kind(), "mock");
  EXPECT_EQ(c.list_models().models_size(), 1);

  const auto stopped = c.stop();
  sweep.join();
  if (stopped.interrupted_operation().empty()) {
    EXPECT_TRUE(sweep.ok()) << "nothing interrupted, so the sweep must have finished";
  } else {
    EXPECT_EQ(stopped.interrupted_operation(), "SenseStiffness");
    EXPECT_FALSE(sweep.ok());
    EXPECT_EQ(sweep.code(), grpc::StatusCode::ABORTED);
    EXPECT_TRUE(c.list_profiles().profiles().empty()) << "an interrupted sweep stores nothing";
  }
  const auto after = wait_state(c, not_busy);
  EXPECT_EQ(after.kind(), v1::GRIPPER_STATE_KIND_IDLE);
  EXPECT_NEAR(after.commanded_pressure_kpa(), 0.0, 1e-9);
  // Ready for the next motion.
  EXPECT_EQ(c.sense(short_sweep()).profile().steps_size(), 3);
}

TEST(Lifecycle, ADeadlineMidSweepStopsItAndTheNextCallSucceeds) {
  TempDir dir("spg-deadline");
  Daemon daemon(dir.path(), DaemonOptions::for_object("medium", kSlow));
  const client::Client c({daemon.address(), 120s});
  try {
    c.with_timeout(1500ms).sense();
    ADD_FAILURE() << "a full slow sweep finished within its 1.5 s deadline";
  } catch (const RpcError& e) {
    EXPECT_EQ(e.code(), grpc::StatusCode::DEADLINE_EXCEEDED) << e.what();
  }
  const auto after = wait_state(c, not_busy);
  EXPECT_EQ(after.kind(), v1::GRIPPER_STATE_KIND_IDLE);
  EXPECT_NEAR(after.commanded_pressure_kpa(), 0.0, 1e-9) << "vented";
  EXPECT_TRUE(c.list_profiles().profiles().empty());
  // The sweep had started: the log holds it, ended as cancelled by its deadline.
  bool logged = false;
  const auto operations_list = c.list_operations();
  for (const auto& op : operations_list.operations()) {
    if (op.name() != "SenseStiffness") continue;
    logged = true;
    EXPECT_TRUE(op.status_code() == "DEADLINE_EXCEEDED" || op.status_code() == "CANCELLED")
        << op.ShortDebugString();
  }
  EXPECT_TRUE(logged);
  const auto next = c.sense(short_sweep());
  EXPECT_EQ(next.profile().steps_size(), 3);
  EXPECT_EQ(c.list_profiles().profiles_size(), 1);
}

TEST(Lifecycle, SigtermMidSweepVentsExitsCleanlyAndStoresNothing) {
  TempDir dir("spg-sigterm");
  Daemon daemon(dir.path(), DaemonOptions::for_object("medium", kSlow));
  {
    const client::Client c({daemon.address(), 120s});
    Background sweep([&] { c.sense(); });
    wait_state(c, busy);
    EXPECT_EQ(daemon.stop(), 0) << daemon.log();
    sweep.join();
    EXPECT_FALSE(sweep.ok());
  }
  daemon.restart();
  const client::Client c({daemon.address(), 120s});
  const auto state = c.get_state().state();
  EXPECT_EQ(state.kind(), v1::GRIPPER_STATE_KIND_IDLE);
  EXPECT_TRUE(c.list_profiles().profiles().empty());
  EXPECT_EQ(c.list_models().models_size(), 1);
}

TEST(Lifecycle, ARestartInTheMiddleKeepsTheStoredData) {
  TempDir dir("spg-restart");
  Daemon daemon(dir.path());
  std::string models_before, profiles_before, templates_before, active_before, profile_id;
  std::vector<std::string> ops_before;
  {
    const client::Client c({daemon.address(), 60s});
    v1::FitSPAModelRequest fit;
    fit.set_table_csv(read_data("spa_calibration_srt_m3064.csv"));
    fit.set_activate(true);
    active_before = c.fit_model(fit).model().id();
    v1::ImportTemplateRequest t;
    t.set_table_csv("delta_o_mm,mytube_n\n0.5,0.1\n1.0,0.3\n2.0,0.8\n");
    ASSERT_EQ(c.import_template(t).templates_size(), 1);
    profile_id = c.sense().profile().id();
    models_before = c.list_models().SerializeAsString();
    profiles_before = c.list_profiles().SerializeAsString();
    templates_before = c.list_templates().SerializeAsString();
    const auto operations_list = c.list_operations();
    for (const auto& op : operations_list.operations()) ops_before.push_back(op.id());
  }
  EXPECT_EQ(daemon.stop(), 0) << daemon.log();
  daemon.restart();
  const client::Client c({daemon.address(), 60s});
  EXPECT_EQ(c.list_models().SerializeAsString(), models_before);
  EXPECT_EQ(c.list_profiles().SerializeAsString(), profiles_before);
  EXPECT_EQ(c.list_templates().SerializeAsString(), templates_before);
  const auto state = c.get_state().state();
  EXPECT_EQ(state.active_model_id(), active_before);
  EXPECT_EQ(state.latest_profile_id(), profile_id);
  std::vector<std::string> ops_after;
  const auto operations_list = c.list_operations();
  for (const auto& op : operations_list.operations()) ops_after.push_back(op.id());
  for (const auto& id : ops_before) {
    EXPECT_NE(std::find(ops_after.begin(), ops_after.end(), id), ops_after.end()) << id;
  }
  // The job goes on from the stored profile.
  v1::GraspRequest g;
  g.set_target_deformation_mm(1.0);
  const auto grasp = c.grasp(g);
  EXPECT_EQ(grasp.profile_id(), profile_id);
  EXPECT_EQ(grasp.outcome(), v1::GRASP_OUTCOME_APPLIED);
  c.release();
}

}  // namespace
}  // namespace spg::test
