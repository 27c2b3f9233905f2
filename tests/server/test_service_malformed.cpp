// Requests that are not a valid message (garbage bytes, a string field that is not UTF-8) are bad
// input: INVALID_ARGUMENT, "[MALFORMED_REQUEST] ..." and the ErrorDetail trailer, like every other
// refusal (issue 14, defect 9). Sent as raw bytes with the generic stub.
#include <string>

#include "google/rpc/error_details.pb.h"
#include "raw_call.hpp"
#include "service_fixture.hpp"

namespace spg::server::testing {
namespace {

using grpc::StatusCode;

using test::RawReply;

class MalformedTest : public ServiceTest {
 protected:
  RawReply raw_call(const std::string& method, const std::string& request) {
    return test::raw_call(
        grpc::CreateChannel(daemon_->address(), grpc::InsecureChannelCredentials()), method, {},
        request);
  }

  void expect_malformed(const RawReply& r) {
    EXPECT_EQ(r.status.error_code(), StatusCode::INVALID_ARGUMENT) << r.status.error_message();
    EXPECT_EQ(r.status.error_message().rfind("[MALFORMED_REQUEST] ", 0), 0u)
        << r.status.error_message();
    EXPECT_EQ(r.detail.reason(), "MALFORMED_REQUEST");
    EXPECT_EQ(r.detail.domain(), "spg.v1");
    // The standard details agree (google.rpc.Status, first detail google.rpc.ErrorInfo).
    google::rpc::Status standard;
    google::rpc::ErrorInfo info;
    ASSERT_TRUE(standard.ParseFromString(r.status.error_details()));
    ASSERT_GE(standard.details_size(), 1);
    ASSERT_TRUE(standard.details(0).UnpackTo(&info));
    EXPECT_EQ(info.reason(), "MALFORMED_REQUEST");
    EXPECT_EQ(info.domain(), "spg");
  }

  int model_count() {
    v1::ListModelsResponse models;
    auto c = ctx();
    EXPECT_TRUE(stub_->ListModels(c.get(), {}, &models).ok());
    return models.models_size();
  }
};

// Field 1 (table_csv), length-delimited, 2 bytes: "\xC3\x28" is not UTF-8.
const std::string kNonUtf8Csv("\x0a\x02\xc3\x28", 4);
// A tag with wire type 7 (none exists) and a length running past the end.
const std::string kGarbage("\xff\xff\xff\xff\x0f\x0a\x7f", 7);

TEST_F(MalformedTest, ValidBytesThroughTheSameChannelAreServed) {
  v1::GetModelRequest q;  // empty id = the active model
  const RawReply r = raw_call("GetModel", q.SerializeAsString());
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  v1::SpaModel m;
  ASSERT_TRUE(m.ParseFromString(r.response));
  EXPECT_EQ(m.source(), "builtin");
}

TEST_F(MalformedTest, GarbageBytesAreInvalidArgument) {
  expect_malformed(raw_call("FitSPAModel", kGarbage));
  expect_malformed(raw_call("ListModels", kGarbage));
  expect_malformed(raw_call("Grasp", kGarbage));
  EXPECT_EQ(model_count(), 1);
}

TEST_F(MalformedTest, NonUtf8StringFieldIsInvalidArgument) {
  const RawReply r = raw_call("FitSPAModel", kNonUtf8Csv);
  expect_malformed(r);
  EXPECT_NE(r.status.error_message().find("spg.v1.FitSPAModelRequest"), std::string::npos)
      << r.status.error_message();
  // GetModelRequest.id is field 1 as well.
  expect_malformed(raw_call("GetModel", kNonUtf8Csv));
  expect_malformed(raw_call("DeleteTemplate", kNonUtf8Csv));
  EXPECT_EQ(model_count(), 1);
}

TEST_F(MalformedTest, MotionRequestsThatDoNotParseMoveNothing) {
  expect_malformed(raw_call("SenseStiffness", kGarbage));
  EXPECT_EQ(state().kind(), v1::GRIPPER_STATE_KIND_IDLE);
  v1::ListProfilesResponse profiles;
  auto c = ctx();
  ASSERT_TRUE(stub_->ListProfiles(c.get(), {}, &profiles).ok());
  EXPECT_EQ(profiles.profiles_size(), 0);
}

}  // namespace
}  // namespace spg::server::testing
