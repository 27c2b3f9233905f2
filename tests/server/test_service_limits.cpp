// Bounded work and bounded answers, over a real channel: the defects outside testing found (an
// oversized request echoed into every later GetState, data stored behind a client error, unbounded
// names, aliases of ids), each refused with its reason while changing nothing; and the documented
// limits, at the limit and just above (docs/api.md, "Limits").
#include <sstream>
#include <string>

#include "service_fixture.hpp"

namespace spg::server::testing {
namespace {

using grpc::StatusCode;

/// Every stored item (ids, names, active flag, template labels), to compare around a failure.
std::string stored(v1::Gripper::Stub& stub) {
  std::ostringstream os;
  grpc::ClientContext c1, c2, c3;
  v1::ListModelsResponse m;
  v1::ListProfilesResponse p;
  v1::ListTemplatesResponse t;
  EXPECT_TRUE(stub.ListModels(&c1, {}, &m).ok());
  EXPECT_TRUE(stub.ListProfiles(&c2, {}, &p).ok());
  EXPECT_TRUE(stub.ListTemplates(&c3, {}, &t).ok());
  for (const auto& x : m.models()) os << x.id() << x.name() << x.active() << ";";
  for (const auto& x : p.profiles()) os << x.id() << ";";
  for (const auto& x : t.templates()) os << x.label() << x.points_size() << ";";
  return os.str();
}

std::string table_header() { return "delta_s_mm,pressure_kpa,force_n\n"; }

TEST_F(ServiceTest, AnOversizedBadTableIsRefusedAndGetStateStaysSmall) {
  // Just under gRPC's default 4 MB: one row whose force is a 3.9 MB unparsable field.
  v1::FitSPAModelRequest req;
  req.set_table_csv(table_header() + "1.0,50," + std::string(3900000, 'x') + "\n");
  const std::string before = stored(*stub_);
  v1::FitSPAModelResponse resp;
  auto c = ctx();
  const grpc::Status s = stub_->FitSPAModel(c.get(), req, &resp);
  EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT) << s.error_message().substr(0, 200);
  EXPECT_EQ(detail_of(*c).reason(), "TOO_LARGE");  // a line beyond 4096 characters
  EXPECT_EQ(detail_of(*c).field(), "table_csv");
  EXPECT_LE(s.error_message().size(), 1024u);
  // The table is refused at the wire (it never became an operation); every later read still
  // works for a default client.
  const v1::GripperState st = state();
  EXPECT_LE(st.last_error().size(), 1024u);
  v1::ListOperationsResponse ops;
  auto c2 = ctx();
  ASSERT_TRUE(stub_->ListOperations(c2.get(), {}, &ops).ok());
  for (const auto& op : ops.operations()) EXPECT_LE(op.message().size(), 1024u);
  EXPECT_EQ(stored(*stub_), before);
  // The same oversized text as a name of a stored item that does not exist: the domain's error
  // echoes it, bounded, into last_error and the operation log.
  v1::SetActiveModelRequest act;
  act.set_id("model-" + std::string(3900000, '9'));
  v1::SpaModel m;
  auto c3 = ctx();
  const grpc::Status s3 = stub_->SetActiveModel(c3.get(), act, &m);
  EXPECT_EQ(s3.error_code(), StatusCode::INVALID_ARGUMENT);  // ids are names: at most 256 bytes
  EXPECT_EQ(detail_of(*c3).reason(), "TOO_LONG");
  EXPECT_LE(state().last_error().size(), 1024u);
}

TEST_F(ServiceTest, AHugeTableOfDuplicatesIsRefusedAndNothingIsActivated) {
  std::string csv = table_header();
  while (csv.size() < 3900000) csv += "1.0,50,0.5\n";
  v1::FitSPAModelRequest req;
  req.set_table_csv(csv);
  req.set_activate(true);
  const std::string before = stored(*stub_);
  v1::FitSPAModelResponse resp;
  auto c = ctx();
  const grpc::Status s = stub_->FitSPAModel(c.get(), req, &resp);
  EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(detail_of(*c).reason(), "TOO_LARGE");
  EXPECT_EQ(stored(*stub_), before);
  EXPECT_EQ(state().active_model_id(), "model-1");
}

TEST_F(ServiceTest, TableSizeLimitAtAndAbove) {
  // At the limit (65536 points): accepted, and the answer stays small (1000 rejected points kept).
  v1::FitSPAModelRequest req;
  auto* t = req.mutable_table();
  for (int i = 0; i < 65536; ++i) {
    auto* p = t->add_points();
    p->set_deflection_mm(0.5 * (i % 10));
    p->set_pressure_kpa(50.0);
    p->set_force_n(i % 10 < 8 ? 1.5 - 0.03 * 0.5 * (i % 10) : 0.0);  // 2 of 10 are no contact
  }
  v1::FitSPAModelResponse resp;
  auto c = ctx();
  const grpc::Status s = stub_->FitSPAModel(c.get(), req, &resp);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(resp.model().rejected_points_size(), 1000);
  EXPECT_GT(resp.model().rejected_points_omitted(), 60000u);  // duplicates and no-contact rows
  EXPECT_LT(resp.ByteSizeLong(), 512u * 1024u);
  // Just above: refused, nothing stored.
  t->add_points()->set_deflection_mm(1.0);
  const std::string before = stored(*stub_);
  auto c2 = ctx();
  EXPECT_EQ(stub_->FitSPAModel(c2.get(), req, &resp).error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(detail_of(*c2).reason(), "TOO_LARGE");
  EXPECT_EQ(stored(*stub_), before);
}

TEST_F(ServiceTest, NamesAreBoundedAtTheLimitAndAbove) {
  const std::string table =
      read_text(std::string(SPG_TEST_DATA) + "/spa_calibration_srt_m3064.csv");
  v1::FitSPAModelRequest req;
  req.set_table_csv(table);
  req.set_name(std::string(256, 'n'));
  v1::FitSPAModelResponse resp;
  auto c = ctx();
  ASSERT_TRUE(stub_->FitSPAModel(c.get(), req, &resp).ok());
  EXPECT_EQ(resp.model().name().size(), 256u);
  req.set_name(std::string(257, 'n'));
  const std::string before = stored(*stub_);
  auto c2 = ctx();
  EXPECT_EQ(stub_->FitSPAModel(c2.get(), req, &resp).error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(detail_of(*c2).reason(), "TOO_LONG");
  EXPECT_EQ(detail_of(*c2).field(), "name");
  EXPECT_EQ(stored(*stub_), before);
}

TEST_F(ServiceTest, OnlyCanonicalIdsActivateAModel) {
  const std::string table =
      read_text(std::string(SPG_TEST_DATA) + "/spa_calibration_srt_m3064.csv");
  v1::FitSPAModelRequest fit;
  fit.set_table_csv(table);
  v1::FitSPAModelResponse fitted;
  auto c = ctx();
  ASSERT_TRUE(stub_->FitSPAModel(c.get(), fit, &fitted).ok());
  ASSERT_EQ(fitted.model().id(), "model-2");
  v1::SetActiveModelRequest req;
  req.set_id("model-0002");
  v1::SpaModel m;
  auto c2 = ctx();
  EXPECT_EQ(stub_->SetActiveModel(c2.get(), req, &m).error_code(), StatusCode::NOT_FOUND);
  EXPECT_EQ(state().active_model_id(), "model-1");
  v1::ListModelsResponse models;
  auto c3 = ctx();
  ASSERT_TRUE(stub_->ListModels(c3.get(), {}, &models).ok());
  for (const auto& x : models.models()) EXPECT_EQ(x.active(), x.id() == "model-1") << x.id();
}

TEST_F(ServiceTest, ListingsArePagedAndDeleteFreesTheList) {
  const std::string table =
      read_text(std::string(SPG_TEST_DATA) + "/spa_calibration_srt_m3064.csv");
  for (int i = 0; i < 3; ++i) {
    v1::FitSPAModelRequest fit;
    fit.set_table_csv(table);
    v1::FitSPAModelResponse r;
    auto c = ctx();
    ASSERT_TRUE(stub_->FitSPAModel(c.get(), fit, &r).ok());
  }
  v1::ListModelsRequest page;
  page.set_page_size(3);
  v1::ListModelsResponse first;
  auto c1 = ctx();
  ASSERT_TRUE(stub_->ListModels(c1.get(), page, &first).ok());
  ASSERT_EQ(first.models_size(), 3);
  EXPECT_EQ(first.models(0).id(), "model-4");
  ASSERT_FALSE(first.next_page_token().empty());
  page.set_page_token(first.next_page_token());
  v1::ListModelsResponse second;
  auto c2 = ctx();
  ASSERT_TRUE(stub_->ListModels(c2.get(), page, &second).ok());
  ASSERT_EQ(second.models_size(), 1);
  EXPECT_EQ(second.models(0).id(), "model-1");
  EXPECT_TRUE(second.next_page_token().empty());

  v1::DeleteModelRequest del;
  del.set_id("model-1");  // the active one
  google::protobuf::Empty empty;
  auto c3 = ctx();
  EXPECT_EQ(stub_->DeleteModel(c3.get(), del, &empty).error_code(),
            StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(detail_of(*c3).reason(), "MODEL_ACTIVE");
  del.set_id("model-3");
  auto c4 = ctx();
  ASSERT_TRUE(stub_->DeleteModel(c4.get(), del, &empty).ok());
  v1::GetModelRequest get;
  get.set_id("model-3");
  v1::SpaModel gone;
  auto c5 = ctx();
  EXPECT_EQ(stub_->GetModel(c5.get(), get, &gone).error_code(), StatusCode::NOT_FOUND);

  v1::DeleteTemplateRequest dt;
  dt.set_label("thin");
  auto c6 = ctx();
  ASSERT_TRUE(stub_->DeleteTemplate(c6.get(), dt, &empty).ok());
  auto c7 = ctx();
  EXPECT_EQ(stub_->DeleteTemplate(c7.get(), dt, &empty).error_code(), StatusCode::NOT_FOUND);
}

TEST_F(ServiceTest, TemplatesWithNegativeForcesAreRefused) {
  v1::ImportTemplateRequest req;
  req.set_table_csv("delta_o_mm,weird_n\n0.5,0.1\n1.0,-1e300\n");
  const std::string before = stored(*stub_);
  v1::ImportTemplateResponse resp;
  auto c = ctx();
  EXPECT_EQ(stub_->ImportTemplate(c.get(), req, &resp).error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(detail_of(*c).reason(), "NEGATIVE_FORCE");
  EXPECT_EQ(stored(*stub_), before);
}

TEST_F(ServiceTest, OutlierThresholdBelowTheMinimumIsRefused) {
  // A tiny outlier_t made the outlier loop quadratic; below 2 it is refused before any work.
  v1::FitSPAModelRequest req;
  req.set_table_csv(read_text(std::string(SPG_TEST_DATA) + "/spa_calibration_srt_m3064.csv"));
  req.set_outlier_t(1e-6);
  v1::FitSPAModelResponse resp;
  auto c = ctx();
  EXPECT_EQ(stub_->FitSPAModel(c.get(), req, &resp).error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(detail_of(*c).reason(), "INVALID_OPTIONS");
  req.set_outlier_t(2.0);  // the minimum itself is accepted
  auto c2 = ctx();
  EXPECT_TRUE(stub_->FitSPAModel(c2.get(), req, &resp).ok());
}

}  // namespace
}  // namespace spg::server::testing
