#include <gtest/gtest.h>

#include <stdexcept>

#include "google/rpc/error_details.pb.h"
#include "spg/api/status.hpp"

namespace spg::api {
namespace {

StatusInfo map(const std::exception_ptr& e, bool deadline = false) {
  return status_from_exception(e, deadline);
}

TEST(Status, EachLeafHasItsCanonicalCode) {
  using C = grpc::StatusCode;
  EXPECT_EQ(map(std::make_exception_ptr(InvalidArgument("R", "m"))).code, C::INVALID_ARGUMENT);
  EXPECT_EQ(map(std::make_exception_ptr(OutOfRange("R", "m", 0, 1))).code, C::OUT_OF_RANGE);
  EXPECT_EQ(map(std::make_exception_ptr(NotFound("R", "m"))).code, C::NOT_FOUND);
  EXPECT_EQ(map(std::make_exception_ptr(FailedPrecondition("R", "m"))).code,
            C::FAILED_PRECONDITION);
  EXPECT_EQ(map(std::make_exception_ptr(Aborted("R", "m"))).code, C::ABORTED);
  EXPECT_EQ(map(std::make_exception_ptr(Unavailable("R", "m"))).code, C::UNAVAILABLE);
  EXPECT_EQ(map(std::make_exception_ptr(Cancelled("R", "m"))).code, C::CANCELLED);
  EXPECT_EQ(map(std::make_exception_ptr(Cancelled("R", "m")), true).code, C::DEADLINE_EXCEEDED);
  EXPECT_EQ(map(std::make_exception_ptr(Error("R", "m"))).code, C::INTERNAL);
  EXPECT_EQ(map(std::make_exception_ptr(std::runtime_error("x"))).code, C::INTERNAL);
  EXPECT_EQ(map(std::make_exception_ptr(42)).code, C::INTERNAL);
}

TEST(Status, DetailCarriesReasonFieldAndRange) {
  const auto info = map(std::make_exception_ptr(
      FieldOutOfRange("target_force_n", "TARGET_UNREACHABLE", "too much", 0.0, 1.9)));
  EXPECT_EQ(info.code, grpc::StatusCode::OUT_OF_RANGE);
  EXPECT_EQ(info.message, "[TARGET_UNREACHABLE] too much");
  EXPECT_EQ(info.detail.reason(), "TARGET_UNREACHABLE");
  EXPECT_EQ(info.detail.domain(), "spg.v1");
  EXPECT_EQ(info.detail.field(), "target_force_n");
  ASSERT_TRUE(info.detail.has_range());
  EXPECT_DOUBLE_EQ(info.detail.range().hi(), 1.9);

  const auto inv = map(std::make_exception_ptr(InvalidField("pressures_kpa", "NOT_FINITE", "NaN")));
  EXPECT_EQ(inv.code, grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(inv.detail.field(), "pressures_kpa");
  EXPECT_FALSE(inv.detail.has_range());
}

TEST(Status, AbortedNamesTheRunningOperation) {
  const auto info = map(std::make_exception_ptr(MotionInProgress("SenseStiffness", "op-3")));
  EXPECT_EQ(info.code, grpc::StatusCode::ABORTED);
  EXPECT_EQ(info.detail.reason(), "MOTION_IN_PROGRESS");
  EXPECT_EQ(info.detail.running_operation(), "SenseStiffness");
  EXPECT_EQ(info.detail.running_operation_id(), "op-3");
  EXPECT_NE(info.message.find("SenseStiffness"), std::string::npos);
}

TEST(Status, RunRpcReturnsOkOrTheMappedStatus) {
  EXPECT_TRUE(run_rpc(nullptr, [] {}).ok());
  const grpc::Status s = run_rpc(nullptr, [] { throw NotFound("PROFILE_NOT_FOUND", "no p"); });
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(s.error_message(), "[PROFILE_NOT_FOUND] no p");
}

TEST(Status, StandardStatusCarriesTheSameFacts) {
  const auto info = map(std::make_exception_ptr(
      FieldOutOfRange("target_force_n", "TARGET_UNREACHABLE", "too much", 0.0, 1.95)));
  const google::rpc::Status st = standard_status(info);
  EXPECT_EQ(st.code(), 11);
  EXPECT_EQ(st.message(), "[TARGET_UNREACHABLE] too much");
  ASSERT_EQ(st.details_size(), 3);
  google::rpc::ErrorInfo ei;
  ASSERT_TRUE(st.details(0).UnpackTo(&ei));
  EXPECT_EQ(st.details(0).type_url(), "type.googleapis.com/google.rpc.ErrorInfo");
  EXPECT_EQ(ei.reason(), "TARGET_UNREACHABLE");
  EXPECT_EQ(ei.domain(), "spg");
  EXPECT_EQ(ei.metadata().at("field"), "target_force_n");
  EXPECT_EQ(ei.metadata().at("range_lo"), "0");
  EXPECT_EQ(ei.metadata().at("range_hi"), "1.95");
  google::rpc::BadRequest bad;
  ASSERT_TRUE(st.details(1).UnpackTo(&bad));
  ASSERT_EQ(bad.field_violations_size(), 1);
  EXPECT_EQ(bad.field_violations(0).field(), "target_force_n");
  v1::ErrorDetail detail;
  ASSERT_TRUE(st.details(2).UnpackTo(&detail));
  EXPECT_EQ(detail.SerializeAsString(), info.detail.SerializeAsString());

  const auto busy =
      standard_status(map(std::make_exception_ptr(MotionInProgress("Grasp", "op-9"))));
  ASSERT_EQ(busy.details_size(), 2);  // no field: no BadRequest
  ASSERT_TRUE(busy.details(0).UnpackTo(&ei));
  EXPECT_EQ(ei.metadata().at("running_operation"), "Grasp");
  EXPECT_EQ(ei.metadata().at("running_operation_id"), "op-9");
  EXPECT_EQ(ei.metadata().count("field"), 0u);
}

TEST(Status, GrpcStatusCarriesTheStandardDetails) {
  const grpc::Status s = run_rpc(nullptr, [] { throw NotFound("PROFILE_NOT_FOUND", "no p"); });
  google::rpc::Status st;
  ASSERT_TRUE(st.ParseFromString(s.error_details()));
  EXPECT_EQ(st.code(), 5);
  EXPECT_EQ(st.message(), s.error_message());
}

}  // namespace
}  // namespace spg::api
