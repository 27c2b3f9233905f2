// A model per finger (issue 11) in the domain: SetActiveModel per side, a fit for one side, the
// rig refused for the finger it does not block before anything moves, sensing with each side's
// model.
#include <gtest/gtest.h>

#include <cmath>

#include "domain_setup.hpp"
#include "spg/core/error.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/domain/controller.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/test/files.hpp"

using namespace spg;
using namespace spg::domain;

namespace {

using spg::test::read_data;

class FingerModelsDomain : public ::testing::Test {
 protected:
  void start(const std::string& rig_side) {
    drivers::MockConfig c;
    c.time_scale = 100.0;
    c.seed = 5;
    c.rig_side = rig_side;
    driver_ = test_setup::active_stepped_mock(c);
    storage_ = test_setup::seeded_storage(true);
    ctl_ = std::make_unique<Controller>(Settings{}, *storage_, *driver_, nullptr);
  }
  std::string last_op_status() const {
    const auto ops = storage_->list_operations({1, ""}).items;
    return ops.empty() ? "" : ops[0].name + " " + ops[0].status_code + " " + ops[0].reason;
  }
  StoredModel fit_table(FingerSide side, const std::string& name) {
    FitCommand fit;
    fit.source = parse_calibration_csv(read_data("spa_calibration_srt_m3064.csv"));
    fit.activate = true;
    fit.name = name;
    fit.side = side;
    return ctl_->fit_model(fit, {}).model;
  }
  std::unique_ptr<drivers::MockDriver> driver_;
  std::unique_ptr<storage::Storage> storage_;
  std::unique_ptr<Controller> ctl_;
};

TEST_F(FingerModelsDomain, SetActiveModelWithASideChangesOnlyThatFinger) {
  start("left");
  // Seeded: the built-in model-1 serves both fingers.
  EXPECT_EQ(ctl_->state().left_active_model_id, "model-1");
  EXPECT_EQ(ctl_->state().right_active_model_id, "model-1");
  FitCommand fit;
  fit.source = parse_calibration_csv(read_data("spa_calibration_srt_m3064.csv"));
  fit.activate = false;
  const std::string id = ctl_->fit_model(fit, {}).model.id;  // model-2, not active
  EXPECT_EQ(id, "model-2");

  EXPECT_TRUE(ctl_->set_active_model(id, FingerSide::kRight, {}).active);
  auto s = ctl_->state();
  EXPECT_EQ(s.left_active_model_id, "model-1");
  EXPECT_EQ(s.right_active_model_id, "model-2");
  EXPECT_TRUE(ctl_->get_model("model-1").active);  // still the left finger's
  EXPECT_TRUE(ctl_->get_model("model-2").active);
  // A model active on either finger cannot be deleted.
  EXPECT_THROW(ctl_->delete_model("model-1", {}), FailedPrecondition);
  EXPECT_THROW(ctl_->delete_model("model-2", {}), FailedPrecondition);

  ctl_->set_active_model("model-1", FingerSide::kBoth, {});
  s = ctl_->state();
  EXPECT_EQ(s.left_active_model_id, "model-1");
  EXPECT_EQ(s.right_active_model_id, "model-1");
  EXPECT_FALSE(ctl_->get_model("model-2").active);
  EXPECT_NO_THROW(ctl_->delete_model("model-2", {}));
}

TEST_F(FingerModelsDomain, ATableFitMayBeForEitherSideAndActivatesOnlyThatSide) {
  start("left");
  const StoredModel right = fit_table(FingerSide::kRight, "right table");
  auto s = ctl_->state();
  EXPECT_EQ(s.left_active_model_id, "model-1");
  EXPECT_EQ(s.right_active_model_id, right.id);
  const StoredModel left = fit_table(FingerSide::kLeft, "left table");
  s = ctl_->state();
  EXPECT_EQ(s.left_active_model_id, left.id);
  EXPECT_EQ(s.right_active_model_id, right.id);
  const StoredModel both = fit_table(FingerSide::kBoth, "both");
  s = ctl_->state();
  EXPECT_EQ(s.left_active_model_id, both.id);
  EXPECT_EQ(s.right_active_model_id, both.id);
}

TEST_F(FingerModelsDomain, ARigFitForTheFingerTheRigDoesNotBlockIsRefusedBeforeAnythingMoves) {
  for (const std::string rig : {"left", "right"}) {
    SCOPED_TRACE("rig_side " + rig);
    start(rig);
    const auto models_before = storage_->list_models({}).items.size();
    FitCommand fit;
    fit.source = RigGrid{{0.0, 2.0, 4.0}, {20.0, 40.0}};
    fit.activate = true;
    fit.side = rig == "left" ? FingerSide::kRight : FingerSide::kLeft;
    try {
      ctl_->fit_model(fit, {});
      ADD_FAILURE() << "a rig fit for the unblocked finger was run";
    } catch (const FailedPrecondition& e) {
      EXPECT_EQ(e.reason(), "RIG_SIDE_UNREACHABLE");
      EXPECT_NE(std::string(e.what()).find("blocks the " + rig + " finger"), std::string::npos)
          << e.what();
    }
    EXPECT_EQ(last_op_status(), "FitSPAModel FAILED_PRECONDITION RIG_SIDE_UNREACHABLE");
    // Nothing moved: no pressure was ever commanded, the stage never engaged.
    const drivers::MockTruth t = driver_->truth();
    EXPECT_DOUBLE_EQ(t.commanded_kpa, 0.0);
    EXPECT_TRUE(std::isnan(t.rig_position_mm));
    EXPECT_EQ(storage_->list_models({}).items.size(), models_before);
    EXPECT_EQ(ctl_->state().left_active_model_id, "model-1");
    EXPECT_EQ(ctl_->state().right_active_model_id, "model-1");

    // The rig's own side, and "both" (the behaviour before per-finger models), run.
    fit.side = rig == "left" ? FingerSide::kLeft : FingerSide::kRight;
    const StoredModel m = ctl_->fit_model(fit, {}).model;
    EXPECT_EQ(m.source, "rig");
    const auto s = ctl_->state();
    EXPECT_EQ(rig == "left" ? s.left_active_model_id : s.right_active_model_id, m.id);
    EXPECT_EQ(rig == "left" ? s.right_active_model_id : s.left_active_model_id, "model-1");
    fit.side = FingerSide::kBoth;
    const StoredModel b = ctl_->fit_model(fit, {}).model;
    EXPECT_EQ(ctl_->state().left_active_model_id, b.id);
    EXPECT_EQ(ctl_->state().right_active_model_id, b.id);
  }
}

TEST_F(FingerModelsDomain, SensingNamesBothModelsWhenTheFingersDiffer) {
  start("left");
  const StoredModel right = fit_table(FingerSide::kRight, "right table");
  SenseCommand sense;
  sense.pressures_kpa = {0, 40, 60, 80};
  const auto out = ctl_->sense(sense, {});
  EXPECT_EQ(out.profile.model_id, "model-1," + right.id);
  ctl_->set_active_model(right.id, FingerSide::kBoth, {});
  EXPECT_EQ(ctl_->sense(sense, {}).profile.model_id, right.id);
}

TEST_F(FingerModelsDomain, GraspRefusesFingerModelsWithoutACommonPressure) {
  start("left");
  // The right finger calibrated only at 110 and 120 kPa, the left (built-in) at 10..100 kPa.
  FitCommand fit;
  std::vector<CalibrationPoint> points;
  for (double p : {110.0, 120.0})
    for (double d : {1.0, 2.0, 3.0, 4.0}) points.push_back({d, p, 1.0 + 0.1 * d + 0.001 * p});
  fit.source = points;
  fit.activate = true;
  fit.side = FingerSide::kRight;
  ctl_->fit_model(fit, {});
  GraspCommand grasp;
  grasp.target = PressureTarget{30.0};
  grasp.dry_run = true;
  try {
    ctl_->grasp(grasp, {});
    ADD_FAILURE() << "planned with models that share no pressure";
  } catch (const FailedPrecondition& e) {
    EXPECT_EQ(e.reason(), "NO_COMMON_PRESSURE") << e.what();
  }
  EXPECT_DOUBLE_EQ(driver_->truth().commanded_kpa, 0.0);
}

}  // namespace
