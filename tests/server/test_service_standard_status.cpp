// The standard error details: every refused call carries a google.rpc.Status in
// grpc-status-details-bin (grpc::Status::error_details() on the client) that agrees with the call's
// code and message and with the spg-error-bin detail; decoded here with nothing but the google.rpc
// messages.
#include <string>

#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"
#include "service_fixture.hpp"

namespace spg::server::testing {
namespace {

using grpc::StatusCode;

struct Decoded {
  google::rpc::Status status;
  google::rpc::ErrorInfo info;
  google::rpc::BadRequest bad;
  v1::ErrorDetail detail;
  int infos = 0, bads = 0, details = 0;
};

Decoded decode(const grpc::Status& s) {
  Decoded d;
  EXPECT_TRUE(d.status.ParseFromString(s.error_details())) << "no parseable google.rpc.Status";
  for (const auto& any : d.status.details()) {
    if (any.UnpackTo(&d.info))
      ++d.infos;
    else if (any.UnpackTo(&d.bad))
      ++d.bads;
    else if (any.UnpackTo(&d.detail))
      ++d.details;
    else
      ADD_FAILURE() << "unexpected detail " << any.type_url();
  }
  return d;
}

TEST_F(ServiceTest, StandardStatusNamesReasonFieldAndRange) {
  v1::SenseStiffnessRequest high;
  high.add_pressures_kpa(50);
  high.add_pressures_kpa(150);
  v1::SenseStiffnessResponse r;
  auto c = ctx();
  const grpc::Status s = stub_->SenseStiffness(c.get(), high, &r);
  ASSERT_EQ(s.error_code(), StatusCode::OUT_OF_RANGE);
  const Decoded d = decode(s);
  EXPECT_EQ(d.status.code(), 11);  // google.rpc.Code OUT_OF_RANGE
  EXPECT_EQ(d.status.message(), s.error_message());
  ASSERT_EQ(d.infos, 1);
  EXPECT_EQ(d.info.reason(), "PRESSURE_OUT_OF_RANGE");
  EXPECT_EQ(d.info.domain(), "spg");
  EXPECT_EQ(d.info.metadata().at("field"), "pressures_kpa");
  EXPECT_EQ(d.info.metadata().at("range_hi"), "100");
  ASSERT_EQ(d.bads, 1);
  ASSERT_EQ(d.bad.field_violations_size(), 1);
  EXPECT_EQ(d.bad.field_violations(0).field(), "pressures_kpa");
  EXPECT_EQ(d.bad.field_violations(0).description(), s.error_message());
  ASSERT_EQ(d.details, 1);  // our own detail, the same as in spg-error-bin
  EXPECT_EQ(d.detail.SerializeAsString(), detail_of(*c).SerializeAsString());
  EXPECT_DOUBLE_EQ(d.detail.range().hi(), 100.0);
}

TEST_F(ServiceTest, StandardStatusWithoutAFieldHasNoBadRequest) {
  v1::GetProfileRequest req;
  req.set_id("profile-99");
  v1::StiffnessProfile p;
  auto c = ctx();
  const grpc::Status s = stub_->GetProfile(c.get(), req, &p);
  ASSERT_EQ(s.error_code(), StatusCode::NOT_FOUND);
  const Decoded d = decode(s);
  EXPECT_EQ(d.status.code(), 5);  // NOT_FOUND
  ASSERT_EQ(d.infos, 1);
  EXPECT_EQ(d.info.reason(), "PROFILE_NOT_FOUND");
  EXPECT_TRUE(d.info.metadata().empty());
  EXPECT_EQ(d.bads, 0);
  EXPECT_EQ(d.details, 1);
}

}  // namespace
}  // namespace spg::server::testing
