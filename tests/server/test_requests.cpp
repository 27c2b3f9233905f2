// The request converters of server/api at their documented count limits (docs/api.md, "Limits"):
// a rig grid of exactly 1000 values per axis converts; one more is refused naming the field.
// (Over a channel the same refusal is checked in test_service_counts.cpp; a 1000-point rig run
// itself would take minutes on the mock, so the at-limit case is checked here.) The sense mode
// converts compatibly: a request without it is the step sweep.
#include <gtest/gtest.h>

#include <variant>

#include "spg/api/requests.hpp"
#include "spg/core/error.hpp"
#include "spg/v1/gripper.pb.h"

namespace spg::api {
namespace {

// 2^-7 mm steps: every grid value and the stop are exact in binary, so the count is exact too.
constexpr double kStep = 0.0078125;

v1::FitSPAModelRequest rig_request(int deflections, int pressures) {
  v1::FitSPAModelRequest r;
  auto* g = r.mutable_rig_grid();
  g->set_deflection_start_mm(0.0);
  g->set_deflection_stop_mm(kStep * (deflections - 1));
  g->set_deflection_step_mm(kStep);
  g->set_pressure_start_kpa(10.0);
  g->set_pressure_stop_kpa(10.0 + 0.5 * (pressures - 1));
  g->set_pressure_step_kpa(0.5);
  return r;
}

std::string field_of_refusal(const v1::FitSPAModelRequest& r) {
  try {
    (void)to_command(r);
  } catch (const InvalidField& e) {
    EXPECT_EQ(e.reason(), "GRID_TOO_LARGE") << e.what();
    return e.field();
  }
  ADD_FAILURE() << "not refused";
  return "";
}

TEST(Requests, RigGridOfExactlyTheLimitConverts) {
  const auto command =
      to_command(rig_request(static_cast<int>(kMaxGridValues), static_cast<int>(kMaxGridValues)));
  const auto& grid = std::get<domain::RigGrid>(command.source);
  ASSERT_EQ(grid.deflections_mm.size(), kMaxGridValues);
  ASSERT_EQ(grid.pressures_kpa.size(), kMaxGridValues);
  EXPECT_DOUBLE_EQ(grid.deflections_mm.back(), kStep * 999);
  EXPECT_DOUBLE_EQ(grid.pressures_kpa.back(), 10.0 + 0.5 * 999);
}

TEST(Requests, RigGridOneAboveTheLimitIsRefusedNamingTheAxis) {
  const int n = static_cast<int>(kMaxGridValues);
  EXPECT_EQ(field_of_refusal(rig_request(n + 1, 2)), "rig_grid.deflection_step_mm");
  EXPECT_EQ(field_of_refusal(rig_request(2, n + 1)), "rig_grid.pressure_step_kpa");
}

TEST(Requests, SenseModeDefaultsToStepsAndCarriesTheRampRate) {
  v1::SenseStiffnessRequest r;
  domain::SenseCommand c = to_command(r);  // a request of before the field: today's behaviour
  EXPECT_EQ(c.mode, domain::SenseMode::kSteps);
  EXPECT_FALSE(c.ramp_rate_kpa_per_s.has_value());
  r.set_mode(v1::SENSE_MODE_STEPS);
  EXPECT_EQ(to_command(r).mode, domain::SenseMode::kSteps);
  r.set_mode(v1::SENSE_MODE_RAMP);
  r.set_ramp_rate_kpa_per_s(12.5);
  c = to_command(r);
  EXPECT_EQ(c.mode, domain::SenseMode::kRamp);
  EXPECT_EQ(c.ramp_rate_kpa_per_s, 12.5);
  r.set_ramp_rate_kpa_per_s(-3.0);  // converted as given: the domain refuses it (INVALID_PLAN)
  EXPECT_EQ(to_command(r).ramp_rate_kpa_per_s, -3.0);
}

}  // namespace
}  // namespace spg::api
