// The control lease through the service, on an injected lease clock (no timed assertions):
// contention names the holder, an expired lease keeps the grasp but refuses new motions until a
// client acquires the lease, Stop needs no lease, GetState reports holder and expiry, an admin
// takes the lease.
#include <atomic>

#include "fixture.hpp"
#include "spg/v1/gripper.grpc.pb.h"

namespace spg::security_test {
namespace {

using grpc::StatusCode;
using std::chrono::milliseconds;

class LeaseServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto c = base_config(dir_.path());
    c.auth.token_file = Pki::get().path("tokens.txt");
    c.leases.enabled = true;
    c.leases.timeout_s = 10.0;
    server::DaemonHooks hooks;
    hooks.lease_clock = [this] {
      return std::chrono::steady_clock::time_point(milliseconds(fake_ms_.load()));
    };
    daemon_ = std::make_unique<server::Daemon>(c, hooks);
    ch_ = plain_channel(daemon_->address());
  }
  void advance(milliseconds by) { fake_ms_ += by.count(); }

  v1::Lease acquire(const std::string& who) {
    v1::AcquireLeaseResponse r;
    const Reply reply = call(ch_, "AcquireLease", as(who), v1::AcquireLeaseRequest{}, &r);
    EXPECT_TRUE(reply.status.ok()) << reply.status.error_message();
    return r.lease();
  }
  Reply grasp(const std::string& who, const std::string& lease, double kpa) {
    v1::GraspRequest q;
    q.set_target_pressure_kpa(kpa);
    v1::GraspResponse r;
    return call(ch_, "Grasp", as(who, lease), q, &r);
  }
  v1::GripperState state() {
    v1::GetStateResponse r;
    EXPECT_TRUE(call(ch_, "GetState", as("observer-1"), v1::GetStateRequest{}, &r).status.ok());
    return r.state();
  }

  std::atomic<std::int64_t> fake_ms_{1'000'000};
  TempFolder dir_;
  std::unique_ptr<server::Daemon> daemon_;
  std::shared_ptr<grpc::Channel> ch_;
};

TEST_F(LeaseServiceTest, ContentionNamesTheHolder) {
  const v1::Lease lease = acquire("operator-1");
  EXPECT_EQ(lease.holder(), "operator-1");
  EXPECT_EQ(lease.id().size(), 32u);
  EXPECT_EQ(lease.timeout_ms(), 10000u);
  // The other operator: no lease, the holder's lease id, or acquiring it.
  for (const Reply& r : {grasp("operator-2", "", 20), grasp("operator-2", lease.id(), 20)}) {
    EXPECT_EQ(r.status.error_code(), StatusCode::FAILED_PRECONDITION);
    EXPECT_NE(r.status.error_message().find("'operator-1'"), std::string::npos)
        << r.status.error_message();
  }
  v1::AcquireLeaseResponse other;
  const Reply held = call(ch_, "AcquireLease", as("operator-2"), v1::AcquireLeaseRequest{}, &other);
  EXPECT_EQ(held.status.error_code(), StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(held.detail.reason(), "LEASE_HELD");
  EXPECT_NE(held.status.error_message().find("'operator-1'"), std::string::npos);
  // The holder moves; after it returns the lease the other one acquires it.
  EXPECT_TRUE(grasp("operator-1", lease.id(), 20).status.ok());
  v1::ReturnLeaseRequest back;
  back.set_lease_id(lease.id());
  v1::ReturnLeaseResponse none;
  EXPECT_TRUE(call(ch_, "ReturnLease", as("operator-1"), back, &none).status.ok());
  EXPECT_EQ(grasp("operator-1", lease.id(), 20).detail.reason(), "LEASE_REQUIRED");
  const v1::Lease second = acquire("operator-2");
  EXPECT_TRUE(grasp("operator-2", second.id(), 20).status.ok());
}

TEST_F(LeaseServiceTest, ExpiryWhileHoldingKeepsTheGraspRefusesMotions) {
  const v1::Lease lease = acquire("operator-1");
  ASSERT_TRUE(grasp("operator-1", lease.id(), 30).status.ok());
  const v1::GripperState held = state();
  ASSERT_EQ(held.kind(), v1::GRIPPER_STATE_KIND_HOLDING);

  // Retained in time, the lease lives past its first timeout.
  advance(milliseconds(9000));
  v1::RetainLeaseRequest retain;
  retain.set_lease_id(lease.id());
  v1::RetainLeaseResponse kept;
  ASSERT_TRUE(call(ch_, "RetainLease", as("operator-1"), retain, &kept).status.ok());
  advance(milliseconds(9000));
  EXPECT_FALSE(state().lease().expired());

  // Not retained: expired. The grasp stays held, no motion and no retain is accepted.
  advance(milliseconds(1001));
  const v1::GripperState after = state();
  EXPECT_TRUE(after.lease().expired());
  EXPECT_EQ(after.lease().holder(), "operator-1");
  EXPECT_EQ(after.kind(), v1::GRIPPER_STATE_KIND_HOLDING);
  EXPECT_DOUBLE_EQ(after.commanded_pressure_kpa(), held.commanded_pressure_kpa());
  const Reply moved = grasp("operator-1", lease.id(), 40);
  EXPECT_EQ(moved.status.error_code(), StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(moved.detail.reason(), "LEASE_EXPIRED");
  v1::ReleaseResponse rel;
  EXPECT_EQ(call(ch_, "Release", as("operator-1", lease.id()), v1::ReleaseRequest{}, &rel)
                .detail.reason(),
            "LEASE_EXPIRED");
  EXPECT_EQ(call(ch_, "RetainLease", as("operator-1"), retain, &kept).detail.reason(),
            "LEASE_EXPIRED");
  EXPECT_EQ(state().kind(), v1::GRIPPER_STATE_KIND_HOLDING);

  // A client acquires the lease; then it may release.
  const v1::Lease next = acquire("operator-2");
  EXPECT_TRUE(
      call(ch_, "Release", as("operator-2", next.id()), v1::ReleaseRequest{}, &rel).status.ok());
  EXPECT_NE(state().kind(), v1::GRIPPER_STATE_KIND_HOLDING);
}

TEST_F(LeaseServiceTest, StopNeedsNoLease) {
  const v1::Lease lease = acquire("operator-1");
  ASSERT_TRUE(grasp("operator-1", lease.id(), 30).status.ok());
  v1::StopResponse stopped;
  // Another operator without the lease, and after the lease expired: Stop works.
  EXPECT_TRUE(call(ch_, "Stop", as("operator-2"), v1::StopRequest{}, &stopped).status.ok());
  EXPECT_NE(state().kind(), v1::GRIPPER_STATE_KIND_HOLDING);
  advance(milliseconds(60000));
  EXPECT_TRUE(call(ch_, "Stop", as("operator-2"), v1::StopRequest{}, &stopped).status.ok());
  // An observer is not an operator.
  EXPECT_EQ(call(ch_, "Stop", as("observer-1"), v1::StopRequest{}, &stopped).status.error_code(),
            StatusCode::PERMISSION_DENIED);
}

TEST_F(LeaseServiceTest, GetStateReportsHolderAndExpiry) {
  EXPECT_TRUE(state().lease().enabled());
  EXPECT_TRUE(state().lease().holder().empty());
  const auto before = std::chrono::system_clock::now();
  acquire("operator-1");
  advance(milliseconds(4000));
  const v1::GripperState s = state();
  const auto after = std::chrono::system_clock::now();
  EXPECT_EQ(s.lease().holder(), "operator-1");
  EXPECT_FALSE(s.lease().expired());
  // 6 s of the 10 s remain on the lease clock: the expiry is 6 s after the report.
  const auto expire = std::chrono::system_clock::time_point(
      std::chrono::seconds(s.lease().expire_time().seconds()) +
      std::chrono::nanoseconds(s.lease().expire_time().nanos()));
  EXPECT_GE(expire, before + std::chrono::seconds(6) - milliseconds(1));
  EXPECT_LE(expire, after + std::chrono::seconds(6) + milliseconds(1));
}

TEST_F(LeaseServiceTest, AdminTakesTheLease) {
  const v1::Lease lease = acquire("operator-1");
  v1::TakeLeaseResponse taken;
  v1::TakeLeaseRequest take;
  EXPECT_EQ(call(ch_, "TakeLease", as("operator-2"), take, &taken).status.error_code(),
            StatusCode::PERMISSION_DENIED);
  ASSERT_TRUE(call(ch_, "TakeLease", as("admin-1"), take, &taken).status.ok());
  EXPECT_EQ(taken.previous_holder(), "operator-1");
  EXPECT_EQ(taken.lease().holder(), "admin-1");
  EXPECT_EQ(grasp("operator-1", lease.id(), 20).detail.reason(), "LEASE_NOT_HELD");
  EXPECT_TRUE(grasp("admin-1", taken.lease().id(), 20).status.ok());
}

}  // namespace
}  // namespace spg::security_test
