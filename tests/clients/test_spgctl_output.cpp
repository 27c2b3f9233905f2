// spgctl's printers: proto3 JSON with proto field names and defaults, tables, error lines,
// template column selection.
#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "app.hpp"
#include "format.hpp"
#include "output.hpp"
#include "spg/test/files.hpp"

namespace {

using spg::ctl::to_json;

spg::v1::SenseStiffnessResponse sample_sense() {
  spg::v1::SenseStiffnessResponse r;
  auto* p = r.mutable_profile();
  p->set_id("profile-7");
  p->set_gap_mm(1.4);
  p->set_object_width_mm(20.9);
  auto* rest = p->add_steps();  // every default: pressure 0, not accepted
  rest->set_reason("NO_CONTACT");
  rest->set_deflection_mm(NAN);
  auto* s = p->add_steps();
  s->set_pressure_kpa(40);
  s->set_deflection_mm(3.5);
  s->set_stiffness_n_per_mm(0.25);
  s->set_accepted(true);
  auto* c = p->mutable_classification();
  c->set_label("medium");
  c->set_score(0.9);
  c->add_ranking()->set_label("medium");
  return r;
}

TEST(SpgctlJson, UsesProtoFieldNamesAndPrintsDefaults) {
  const std::string json = to_json(sample_sense());
  for (const char* key : {"\"gap_mm\"", "\"object_width_mm\"", "\"symmetric_deflection_mm\"",
                          "\"left_deflection_mm\"", "\"stiffness_n_per_mm\"", "\"accepted\"",
                          "\"reason\"", "\"ranking\"", "\"label\"", "\"score\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  }
  EXPECT_EQ(json.find("stiffnessNPerMm"), std::string::npos);
  EXPECT_EQ(json.find("gapMm"), std::string::npos);
  // The rest step's defaults are printed, not dropped.
  EXPECT_NE(json.find("\"pressure_kpa\": 0"), std::string::npos) << json;
  EXPECT_NE(json.find("\"accepted\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"deflection_mm\": \"NaN\""), std::string::npos) << json;
  // An unset enum is printed by name.
  EXPECT_NE(json.find("\"deflection_source\": \"DEFLECTION_SOURCE_UNSPECIFIED\""),
            std::string::npos)
      << json;
}

TEST(SpgctlJson, RoundTripsThroughTheProtoParser) {
  const auto original = sample_sense();
  spg::v1::SenseStiffnessResponse parsed;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(to_json(original), &parsed).ok());
  // NaN != NaN, so compare the NaN field apart and clear it.
  EXPECT_TRUE(std::isnan(parsed.profile().steps(0).deflection_mm()));
  auto expected = original;
  expected.mutable_profile()->mutable_steps(0)->set_deflection_mm(0);
  parsed.mutable_profile()->mutable_steps(0)->set_deflection_mm(0);
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(expected, parsed));
}

TEST(SpgctlJson, GraspOutcomeByName) {
  spg::v1::GraspResponse r;
  r.set_outcome(spg::v1::GRASP_OUTCOME_CONVERGED);
  r.mutable_plan()->set_pressure_kpa(42.5);
  const std::string json = to_json(r);
  EXPECT_NE(json.find("\"outcome\": \"GRASP_OUTCOME_CONVERGED\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"predicted_force_n\": 0"), std::string::npos) << json;
  EXPECT_NE(json.find("\"measured_deformation_mm\": 0"), std::string::npos) << json;
}

TEST(SpgctlTable, AlignsNumbersRightAndTextLeft) {
  spg::ctl::Table t({"id", "value"});
  t.add({"a", "1.5"});
  t.add({"long-id", "-10.25"});
  std::ostringstream out;
  t.print(out);
  EXPECT_EQ(out.str(),
            "id        value\n"
            "a           1.5\n"
            "long-id  -10.25\n");
}

TEST(SpgctlTable, NumbersAndMissingValues) {
  EXPECT_EQ(spg::ctl::num(1.23456, 2), "1.23");
  EXPECT_EQ(spg::ctl::num(-0.5, 1), "-0.5");
  EXPECT_EQ(spg::ctl::num(NAN), "-");
  EXPECT_EQ(spg::ctl::num(INFINITY), "-");
}

TEST(SpgctlErrors, DescribeFoldsTheReasonPrefixIn) {
  spg::v1::ErrorDetail detail;
  detail.set_reason("TARGET_UNREACHABLE");
  const spg::client::RpcError e(grpc::StatusCode::OUT_OF_RANGE,
                                "[TARGET_UNREACHABLE] target force 50 N is outside 0..1.95 N",
                                detail);
  EXPECT_EQ(spg::client::describe(e),
            "OUT_OF_RANGE: TARGET_UNREACHABLE: target force 50 N is outside 0..1.95 N");
  // Without the trailer the reason is still shown once.
  const spg::client::RpcError bare(grpc::StatusCode::ABORTED, "[MOTION_IN_PROGRESS] busy", {});
  EXPECT_EQ(spg::client::describe(bare), "ABORTED: MOTION_IN_PROGRESS: busy");
  detail.set_field("target_force_n");
  const spg::client::RpcError with_field(
      grpc::StatusCode::OUT_OF_RANGE, "[TARGET_UNREACHABLE] force 50 N is beyond 0..2 N", detail);
  EXPECT_EQ(spg::client::describe(with_field),
            "OUT_OF_RANGE: TARGET_UNREACHABLE: force 50 N is beyond 0..2 N (field target_force_n)");
  const spg::client::RpcError plain(grpc::StatusCode::UNAVAILABLE, "connection refused", {});
  EXPECT_EQ(spg::client::describe(plain), "UNAVAILABLE: connection refused");
}

TEST(SpgctlTemplates, SelectsOneColumnOfACompressionTable) {
  const std::string csv =
      "# comment\n"
      "delta_o_mm,thin_n,slim_n\n"
      "0.1,0.007,0.018\n"
      "0.2,0.018,0.036\n";
  EXPECT_EQ(spg::ctl::select_template_column(csv, "slim"),
            "delta_o_mm,slim_n\n0.1,0.018\n0.2,0.036\n");
  EXPECT_THROW(spg::ctl::select_template_column(csv, "thick"), spg::ctl::UsageError);
  EXPECT_EQ(spg::ctl::select_template_column("d,f_n\n1,2\n", "mine"), "d,mine_n\n1,2\n");
}

TEST(SpgctlTemplates, StudyTableColumnsMatchTheFile) {
  const std::string text = spg::test::read_data("compression_tests.csv");
  const std::string medium = spg::ctl::select_template_column(text, "medium");
  // Hand check against the table: first data row is 0.1 mm -> 0.006 N for medium.
  EXPECT_EQ(medium.rfind("delta_o_mm,medium_n\n0.1,0.006\n", 0), 0u) << medium.substr(0, 80);
}

}  // namespace

TEST(SpgctlClassification, PrintsTheProbabilities) {
  spg::v1::Classification c;
  c.set_label("slim");
  c.set_score(0.7);
  c.set_margin(0.05);
  c.set_probability(0.5);
  c.set_probability_steps(9);
  for (const char* label : {"slim", "thin"}) {
    auto* r = c.add_ranking();
    r->set_label(label);
    r->set_score(0.7);
    r->set_probability(0.5);
    r->set_rms_force_n(0.0123);
  }
  std::ostringstream out;
  spg::ctl::print_classification(out, c);
  EXPECT_NE(out.str().find("probability 0.500 (9 steps)"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("rms_force_n"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("0.0123"), std::string::npos) << out.str();
  // A profile stored before the probabilities: no probability printed, "-" in the table.
  spg::v1::Classification old;
  old.set_label("slim");
  old.add_ranking()->set_label("slim");
  std::ostringstream shown;
  spg::ctl::print_classification(shown, old);
  EXPECT_EQ(shown.str().find("probability 0"), std::string::npos) << shown.str();
  EXPECT_NE(shown.str().find(" -"), std::string::npos) << shown.str();
}
