// Count limits over a real channel (docs/api.md, "Limits"): frames per step, templates per import,
// the rig grid and the page size, each at the limit (accepted) and just above (refused with its
// reason, nothing stored, nothing moved; or, for the page size, capped).
#include <sstream>
#include <string>

#include "service_fixture.hpp"
#include "spg/api/requests.hpp"
#include "spg/storage/storage.hpp"

namespace spg::server::testing {
namespace {

using grpc::StatusCode;

/// A compression table of `n` templates labelled t<first>..t<first+n-1>, two rows each.
std::string templates_csv(int first, int n) {
  std::ostringstream head, row1, row2;
  head << "delta_o_mm";
  row1 << "0.5";
  row2 << "1.0";
  for (int i = first; i < first + n; ++i) {
    head << ",t" << i << "_n";
    row1 << "," << 0.01 * (1 + i % 7);
    row2 << "," << 0.03 * (1 + i % 7);
  }
  return head.str() + "\n" + row1.str() + "\n" + row2.str() + "\n";
}

std::size_t template_count(v1::Gripper::Stub& stub, std::uint32_t page_size,
                           const std::string& token, std::string* next) {
  v1::ListTemplatesRequest q;
  q.set_page_size(page_size);
  q.set_page_token(token);
  v1::ListTemplatesResponse r;
  grpc::ClientContext c;
  EXPECT_TRUE(stub.ListTemplates(&c, q, &r).ok());
  if (next != nullptr) *next = r.next_page_token();
  return static_cast<std::size_t>(r.templates_size());
}

TEST_F(ServiceTest, FramesPerStepAtTheLimitSensesAndAboveIsRefusedBeforeMoving) {
  v1::SenseStiffnessRequest req;
  for (double p : {0.0, 40.0, 80.0}) req.add_pressures_kpa(p);
  req.set_frames_per_step(101);
  v1::SenseStiffnessResponse resp;
  auto c1 = ctx();
  EXPECT_EQ(stub_->SenseStiffness(c1.get(), req, &resp).error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(detail_of(*c1).reason(), "TOO_MANY_FRAMES");
  EXPECT_EQ(detail_of(*c1).field(), "frames_per_step");
  EXPECT_EQ(state().commanded_pressure_kpa(), 0.0);  // refused before any motion

  req.set_frames_per_step(100);
  auto c2 = ctx();
  const grpc::Status ok = stub_->SenseStiffness(c2.get(), req, &resp);
  ASSERT_TRUE(ok.ok()) << ok.error_message();
  EXPECT_EQ(resp.profile().steps_size(), 3);  // 0 (the rest frame), 40 and 80 kPa
}

TEST_F(ServiceTest, TemplatesPerImportAtTheLimitAndAbove) {
  v1::ImportTemplateRequest req;
  req.set_table_csv(templates_csv(0, 101));
  const std::size_t before = template_count(*stub_, 1000, "", nullptr);
  v1::ImportTemplateResponse resp;
  auto c1 = ctx();
  EXPECT_EQ(stub_->ImportTemplate(c1.get(), req, &resp).error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(detail_of(*c1).reason(), "TOO_MANY_TEMPLATES");
  EXPECT_EQ(template_count(*stub_, 1000, "", nullptr), before);

  req.set_table_csv(templates_csv(0, 100));
  auto c2 = ctx();
  const grpc::Status ok = stub_->ImportTemplate(c2.get(), req, &resp);
  ASSERT_TRUE(ok.ok()) << ok.error_message();
  EXPECT_EQ(template_count(*stub_, 1000, "", nullptr), before + 100);
}

TEST_F(ServiceTest, ARigGridAboveTheLimitIsRefusedAndNothingMoves) {
  v1::FitSPAModelRequest req;
  auto* g = req.mutable_rig_grid();
  g->set_deflection_start_mm(0.0);
  g->set_deflection_stop_mm(0.0078125 * api::kMaxGridValues);  // 1001 values
  g->set_deflection_step_mm(0.0078125);
  g->set_pressure_start_kpa(10.0);
  g->set_pressure_stop_kpa(20.0);
  g->set_pressure_step_kpa(10.0);
  v1::FitSPAModelResponse resp;
  auto c = ctx();
  EXPECT_EQ(stub_->FitSPAModel(c.get(), req, &resp).error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(detail_of(*c).reason(), "GRID_TOO_LARGE");
  EXPECT_EQ(detail_of(*c).field(), "rig_grid.deflection_step_mm");
  EXPECT_EQ(state().commanded_pressure_kpa(), 0.0);
}

TEST_F(ServiceTest, APageHoldsAtMostTheMaximumAndTheRestFollows) {
  // 1100 templates stored in 11 imports of 100 (the most one import may carry).
  const std::size_t before = template_count(*stub_, 1000, "", nullptr);
  for (int batch = 0; batch < 11; ++batch) {
    v1::ImportTemplateRequest req;
    req.set_table_csv(templates_csv(batch * 100, 100));
    v1::ImportTemplateResponse resp;
    auto c = ctx();
    ASSERT_TRUE(stub_->ImportTemplate(c.get(), req, &resp).ok());
  }
  const std::size_t total = before + 1100;
  constexpr std::size_t kMax = storage::kMaxPageSize;
  std::string next;
  EXPECT_EQ(template_count(*stub_, kMax, "", &next), kMax);  // at the maximum
  EXPECT_FALSE(next.empty());
  EXPECT_EQ(template_count(*stub_, kMax + 1, "", &next), kMax);  // above: capped, not refused
  ASSERT_FALSE(next.empty());
  EXPECT_EQ(template_count(*stub_, kMax + 1, next, &next), total - kMax);
  EXPECT_TRUE(next.empty());
}

}  // namespace
}  // namespace spg::server::testing
