// The lease manager on an injected clock: acquire, contention, retain, expiry, return, take.
#include <gtest/gtest.h>

#include <set>

#include "spg/access/lease.hpp"
#include "spg/core/error.hpp"

namespace spg::access {
namespace {

using std::chrono::milliseconds;

class LeaseTest : public ::testing::Test {
 protected:
  LeaseManager leases{milliseconds(10000), [this] { return now_; }};
  std::chrono::steady_clock::time_point now_{std::chrono::hours(1)};
  void advance(int ms) { now_ += milliseconds(ms); }

  /// The reason of the FailedPrecondition that fn throws ("" if it does not throw one).
  template <typename Fn>
  static std::string refusal(Fn&& fn, std::string* message = nullptr) {
    try {
      fn();
    } catch (const FailedPrecondition& e) {
      if (message) *message = e.what();
      return e.reason();
    }
    return "";
  }
};

TEST_F(LeaseTest, OneHolderAtATimeNamedInEveryRefusal) {
  const Lease a = leases.acquire("alice");
  EXPECT_EQ(a.holder, "alice");
  EXPECT_EQ(a.remaining, milliseconds(10000));
  std::string msg;
  EXPECT_EQ(refusal([&] { leases.acquire("bob"); }, &msg), "LEASE_HELD");
  EXPECT_NE(msg.find("'alice'"), std::string::npos) << msg;
  EXPECT_EQ(refusal([&] { leases.acquire("alice"); }), "LEASE_HELD");  // also the holder
  EXPECT_EQ(refusal([&] { leases.require("alice", a.id); }), "");
  EXPECT_EQ(refusal([&] { leases.require("bob", a.id); }, &msg), "LEASE_NOT_HELD");
  EXPECT_NE(msg.find("'alice'"), std::string::npos) << msg;
  EXPECT_EQ(refusal([&] { leases.require("alice", "0123"); }), "LEASE_NOT_HELD");
  EXPECT_EQ(refusal([&] { leases.require("bob", ""); }, &msg), "LEASE_REQUIRED");
  EXPECT_NE(msg.find("'alice'"), std::string::npos) << msg;
}

TEST_F(LeaseTest, RetainExtendsExpiryEndsIt) {
  const Lease a = leases.acquire("alice");
  advance(9999);
  EXPECT_EQ(leases.status().remaining, milliseconds(1));
  EXPECT_EQ(leases.retain("alice", a.id).remaining, milliseconds(10000));
  advance(9999);  // 19.998 s after acquiring: alive only because it was retained
  EXPECT_EQ(refusal([&] { leases.require("alice", a.id); }), "");
  advance(1);
  const LeaseStatus s = leases.status();
  EXPECT_TRUE(s.held);
  EXPECT_TRUE(s.expired);
  EXPECT_EQ(s.holder, "alice");
  EXPECT_EQ(s.remaining, milliseconds(0));
  EXPECT_EQ(refusal([&] { leases.require("alice", a.id); }), "LEASE_EXPIRED");
  EXPECT_EQ(refusal([&] { leases.retain("alice", a.id); }), "LEASE_EXPIRED");
  // Anyone may acquire an expired lease; the old id is then worthless.
  const Lease b = leases.acquire("bob");
  EXPECT_NE(b.id, a.id);
  EXPECT_EQ(refusal([&] { leases.require("alice", a.id); }), "LEASE_NOT_HELD");
  EXPECT_EQ(refusal([&] { leases.require("bob", b.id); }), "");
}

TEST_F(LeaseTest, ReturnAndTake) {
  const Lease a = leases.acquire("alice");
  EXPECT_EQ(refusal([&] { leases.give_back("bob", a.id); }), "LEASE_NOT_HELD");
  leases.give_back("alice", a.id);
  EXPECT_FALSE(leases.status().held);
  std::string msg;
  EXPECT_EQ(refusal([&] { leases.require("alice", a.id); }, &msg), "LEASE_REQUIRED");
  EXPECT_NE(msg.find("nobody"), std::string::npos) << msg;

  const Lease b = leases.acquire("bob");
  std::string previous;
  const Lease c = leases.take("carol", &previous);
  EXPECT_EQ(previous, "bob");
  EXPECT_EQ(leases.status().holder, "carol");
  EXPECT_EQ(refusal([&] { leases.require("bob", b.id); }), "LEASE_NOT_HELD");
  EXPECT_EQ(refusal([&] { leases.require("carol", c.id); }), "");
  leases.give_back("carol", c.id);
  leases.take("dave", &previous);
  EXPECT_EQ(previous, "");
}

TEST_F(LeaseTest, IdsAreRandomHex) {
  std::set<std::string> ids;
  for (int i = 0; i < 50; ++i) {
    const Lease l = leases.take("x");
    EXPECT_EQ(l.id.size(), 32u);
    EXPECT_EQ(l.id.find_first_not_of("0123456789abcdef"), std::string::npos) << l.id;
    ids.insert(l.id);
  }
  EXPECT_EQ(ids.size(), 50u);
}

}  // namespace
}  // namespace spg::access

namespace spg::access {
namespace {

// The telemetry's copy (snapshot) follows every change; expected values are hand-computed from
// the injected clock, and status() must agree at each step.
TEST_F(LeaseTest, SnapshotFollowsEveryChange) {
  const auto same_as_status = [this](const char* step) {
    const LeaseStatus a = leases.snapshot(), b = leases.status();
    EXPECT_EQ(a.held, b.held) << step;
    EXPECT_EQ(a.expired, b.expired) << step;
    EXPECT_EQ(a.holder, b.holder) << step;
    EXPECT_EQ(a.remaining, b.remaining) << step;
    return a;
  };
  EXPECT_FALSE(same_as_status("nobody").held);
  const Lease a = leases.acquire("alice");
  advance(2500);
  LeaseStatus s = same_as_status("acquired");
  EXPECT_TRUE(s.held);
  EXPECT_EQ(s.holder, "alice");
  EXPECT_EQ(s.remaining, milliseconds(7500));
  leases.retain("alice", a.id);
  advance(1000);
  EXPECT_EQ(same_as_status("retained").remaining, milliseconds(9000));
  advance(9000);
  s = same_as_status("expired");
  EXPECT_TRUE(s.held && s.expired);
  EXPECT_EQ(s.remaining, milliseconds(0));
  leases.give_back("alice", a.id);
  s = same_as_status("returned");
  EXPECT_FALSE(s.held);
  EXPECT_EQ(s.holder, "");
  leases.acquire("bob");
  leases.take("admin");
  advance(100);
  s = same_as_status("taken");
  EXPECT_EQ(s.holder, "admin");
  EXPECT_EQ(s.remaining, milliseconds(9900));
}

}  // namespace
}  // namespace spg::access
