// The daemon's driver supervisor: back-off between failed recovery attempts (0.2 s doubling to
// 5 s), reset once the driver is back, never an attempt counted while a motion runs.
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "spg/server/supervisor.hpp"

namespace spg::server {
namespace {

using domain::RecoveryOutcome;

TEST(Backoff, DoublesFromTheInitialWaitUpToTheMaximum) {
  const Backoff b;
  std::vector<double> waits;
  double w = 0.0;
  for (int i = 0; i < 8; ++i) waits.push_back(w = b.next(w));
  EXPECT_EQ(waits, (std::vector<double>{0.2, 0.4, 0.8, 1.6, 3.2, 5.0, 5.0, 5.0}));
}

/// Runs a supervisor over a scripted sequence of outcomes; returns the waits it asked for.
std::vector<double> waits_for(const std::vector<RecoveryOutcome>& script) {
  std::vector<double> waits;
  std::atomic<size_t> next{0};
  {
    DriverSupervisor sup(
        [&] {
          domain::RecoveryResult r;
          r.outcome = script[next++];
          r.reason = "DEVICE_UNREACHABLE";
          return r;
        },
        Backoff{}, 0.05,
        [&](double s) {
          if (next >= script.size()) return false;  // script done: the supervisor ends
          waits.push_back(s);
          return true;
        });
    for (int i = 0; i < 5000 && next < script.size(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }  // joined: `waits` is complete
  return waits;
}

TEST(DriverSupervisor, BacksOffBetweenFailuresAndPollsAgainOnceRecovered) {
  using O = RecoveryOutcome;
  const auto waits = waits_for({O::kFailed, O::kFailed, O::kFailed, O::kRecovered, O::kNotNeeded,
                                O::kFailed, O::kNotNeeded});
  EXPECT_EQ(waits, (std::vector<double>{0.05, 0.2, 0.4, 0.8, 0.05, 0.05, 0.2}));
}

TEST(DriverSupervisor, ARunningMotionDefersTheAttemptWithoutGrowingTheBackoff) {
  using O = RecoveryOutcome;
  const auto waits = waits_for({O::kFailed, O::kBusy, O::kBusy, O::kFailed, O::kRecovered});
  EXPECT_EQ(waits, (std::vector<double>{0.05, 0.2, 0.05, 0.05, 0.2}));
}

}  // namespace
}  // namespace spg::server
