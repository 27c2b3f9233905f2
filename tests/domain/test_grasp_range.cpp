// Every plan can be executed (issue 11, section 3): a target that needs a pressure below the SPA
// model's calibrated range is refused at planning time with the plannable range, never aborted
// mid-motion; deflections beyond the calibrated range are flagged as extrapolation.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "domain_setup.hpp"
#include "spg/core/classify.hpp"
#include "spg/core/error.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/core/study_tables.hpp"
#include "spg/domain/controller.hpp"
#include "spg/drivers/mock.hpp"

using namespace spg;
using namespace spg::domain;

namespace {

/// A Controller on the stepped mock holding the given tube, with the built-in model.
class GraspRange : public ::testing::Test {
 protected:
  void start(drivers::MockObject object) {
    drivers::MockConfig c;
    c.time_scale = 100.0;
    c.seed = 11;
    c.object = object;
    driver_ = test_setup::active_stepped_mock(c);
    storage_ = test_setup::seeded_storage(true);
    ctl_ = std::make_unique<Controller>(Settings{}, *storage_, *driver_, nullptr);
    profile_ = ctl_->sense(SenseCommand{}, {}).profile;
  }
  /// The profile's prediction at the model's lowest pressure, straight from the stored steps
  /// (the accepted step at 10 kPa): the smallest target a plan can reach.
  const ProfileStep& step_at(double kpa) const {
    for (const auto& s : profile_.profile.steps)
      if (s.pressure_kpa == kpa) return s;
    throw std::logic_error("no step");
  }
  std::string last_op() const {
    const auto ops = storage_->list_operations({1, ""}).items;
    return ops.empty() ? "" : ops[0].name + " " + ops[0].status_code + " " + ops[0].reason;
  }

  std::unique_ptr<drivers::MockDriver> driver_;
  std::unique_ptr<storage::Storage> storage_;
  std::unique_ptr<Controller> ctl_;
  StoredProfile profile_;
};

GraspCommand command(GraspTarget target, bool dry_run, bool closed_loop) {
  GraspCommand c;
  c.target = target;
  c.dry_run = dry_run;
  c.closed_loop = closed_loop;
  return c;
}

}  // namespace

TEST_F(GraspRange, ThickTubeLowTargetsAreRefusedAtPlanningTime) {
  start(drivers::MockObject::kThick);
  const ProfileStep& first = step_at(10.0);
  ASSERT_TRUE(first.accepted);
  // The case of the issue: 0.1 mm on the thick tube needs about 4 kPa, below the model's 10 kPa.
  ASSERT_GT(first.deformation_mm, 0.1);
  const std::vector<GraspCommand> refused = {
      command(DeformationTarget{0.1}, true, false),
      command(DeformationTarget{0.1}, false, true),
      command(ForceTarget{0.05}, false, true),
      command(ForceTarget{0.05}, false, false),
  };
  for (const auto& c : refused) {
    try {
      ctl_->grasp(c, {});
      ADD_FAILURE() << "planned a pressure the model cannot evaluate";
    } catch (const FieldOutOfRange& e) {
      EXPECT_EQ(e.reason(), "TARGET_BELOW_MODEL_RANGE") << e.what();
      EXPECT_NE(std::string(e.what()).find("10..100 kPa"), std::string::npos) << e.what();
      // The lowest plannable target is the profile's value at 10 kPa.
      const bool force = std::holds_alternative<ForceTarget>(c.target);
      EXPECT_NEAR(e.lo(), force ? first.force_n : first.deformation_mm, 1e-9);
    }
    EXPECT_EQ(last_op(), "Grasp OUT_OF_RANGE TARGET_BELOW_MODEL_RANGE");
    EXPECT_DOUBLE_EQ(driver_->truth().commanded_kpa, 0.0);  // nothing moved
  }
}

TEST_F(GraspRange, ThickTubeSmallestPlannableTargetsRunInClosedLoop) {
  start(drivers::MockObject::kThick);
  const ProfileStep& first = step_at(10.0);
  for (const GraspTarget& t : {GraspTarget{DeformationTarget{first.deformation_mm + 0.02}},
                               GraspTarget{ForceTarget{first.force_n + 0.01}}}) {
    const GraspResult plan = ctl_->grasp(command(t, true, false), {});
    EXPECT_GE(plan.plan.pressure_kpa, 10.0);
    const GraspResult r = ctl_->grasp(command(t, false, true), {});
    EXPECT_TRUE(r.outcome == GraspOutcome::kConverged || r.outcome == GraspOutcome::kNotConverged);
    ASSERT_FALSE(r.iterations.empty());
    for (const auto& it : r.iterations) EXPECT_GE(it.applied_pressure_kpa, 10.0);
    EXPECT_EQ(last_op(), "Grasp OK ");
    ctl_->release({});
  }
}

TEST_F(GraspRange, DeflectionBeyondTheCalibratedRangeIsFlagged) {
  start(drivers::MockObject::kThin);
  // The thin tube deflects the tips beyond Table 4's 8 mm at high pressure.
  const double calibrated = default_srt_m3064_model().calibrated_deflection_mm();
  const GraspResult high = ctl_->grasp(command(ForceTarget{0.9 * 1.0}, true, false), {});
  double reach = 0.0;  // the profile's largest deformation: the planner's reach
  for (const auto& s : profile_.profile.steps)
    if (s.accepted) reach = std::max(reach, s.deformation_mm);
  const GraspResult top = ctl_->grasp(command(DeformationTarget{reach}, true, false), {});
  for (const GraspResult* g : {&high, &top}) {
    EXPECT_NEAR(g->plan.deflection_mm, profile_.profile.gap_mm + g->plan.deformation_mm, 1e-12);
    EXPECT_EQ(g->plan.extrapolated, g->plan.deflection_mm > calibrated);
  }
  EXPECT_TRUE(top.plan.extrapolated) << top.plan.deflection_mm;
  // In closed loop the measured steps are flagged the same way, and nothing aborts.
  const GraspResult run =
      ctl_->grasp(command(DeformationTarget{top.plan.deformation_mm}, false, true), {});
  ASSERT_FALSE(run.iterations.empty());
  bool any = false;
  for (const auto& it : run.iterations) {
    EXPECT_EQ(it.extrapolated, it.measured_deflection_mm > calibrated);
    any = any || it.extrapolated;
  }
  EXPECT_TRUE(any);
  EXPECT_EQ(last_op(), "Grasp OK ");
}
