// spg_telemetry in one process: failures are values (never exceptions), a failure does not poison
// the process, the disabled publisher is inert, and the counters count.
#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <thread>

#include "dds_common.hpp"
#include "spg/telemetry/telemetry.hpp"

namespace {

using spg::telemetry::Publisher;
using spg::telemetry::TelemetryConfig;

TelemetryConfig good_config() {
  static const std::string path =
      spg::ddstest::make_config(SPG_DDS_LOOPBACK_XML, spg::ddstest::unique_tag("spg-unit"),
                                SPG_DDS_SCRATCH)
          .string();
  TelemetryConfig c;
  c.cyclonedds_config_path = path;
  c.gripper_id = "unit-gripper";
  c.domain_id = 0;
  return c;
}

bool wait_for(const std::function<bool()>& cond) {  // a bound, not a timed assertion
  for (int i = 0; i < 500 && !cond(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return cond();
}

TEST(Publisher, MissingConfigFileIsReportedNotThrown) {
  TelemetryConfig c = good_config();
  c.cyclonedds_config_path = "/nonexistent/spg/cyclonedds.xml";
  std::string error;
  std::unique_ptr<Publisher> p;
  EXPECT_NO_THROW(p = Publisher::create(c, {}, &error));
  EXPECT_EQ(p, nullptr);
  EXPECT_NE(error.find("/nonexistent/spg/cyclonedds.xml"), std::string::npos) << error;
}

TEST(Publisher, InvalidSettingsAreReported) {
  for (int which = 0; which < 5; ++which) {
    TelemetryConfig c = good_config();
    if (which == 0) {
      c.gripper_id.clear();
    }
    if (which == 1) {
      c.state_rate_hz = 0;
    }
    if (which == 2) {
      c.state_rate_hz = 20000;
    }
    if (which == 3) {
      c.domain_id = 500;
    }
    if (which == 4) {
      c.event_history = 0;
    }
    std::string error;
    EXPECT_EQ(Publisher::create(c, {}, &error), nullptr) << "case " << which;
    EXPECT_FALSE(error.empty()) << "case " << which;
  }
  EXPECT_EQ(Publisher::create(TelemetryConfig{}, {}, nullptr), nullptr);  // null error is fine
}

TEST(Publisher, DisabledIsInert) {
  TelemetryConfig c;
  c.enabled = false;
  std::string error;
  auto p = Publisher::create(c, {}, &error);
  ASSERT_NE(p, nullptr) << error;
  p->start();
  EXPECT_TRUE(p->publish_event({}));
  EXPECT_TRUE(p->publish_profile({}, "p", "c"));
  p->stop();
  const auto s = p->stats();
  EXPECT_FALSE(s.enabled);
  EXPECT_FALSE(s.running);
  EXPECT_EQ(s.events_published, 0u);
  EXPECT_EQ(s.states_published, 0u);
}

TEST(Publisher, WorksAfterAFailureAndCounts) {
  TelemetryConfig bad = good_config();
  bad.cyclonedds_config_path = "/nonexistent.xml";
  ASSERT_EQ(Publisher::create(bad, {}, nullptr), nullptr);

  TelemetryConfig c = good_config();
  c.state_rate_hz = 1000;
  std::atomic<int> calls{0};
  std::string error;
  auto p = Publisher::create(
      c,
      [&calls] {
        if (++calls % 2 == 0) {
          throw std::runtime_error("source failed");
        }
        return spg::telemetry::StateSample{};
      },
      &error);
  ASSERT_NE(p, nullptr) << error;
  EXPECT_TRUE(error.empty());
  p->start();
  p->start();  // idempotent
  EXPECT_TRUE(wait_for([&] { return p->stats().states_published >= 5; }));
  p->stop();
  p->stop();  // idempotent
  const auto s = p->stats();
  EXPECT_FALSE(s.running);
  EXPECT_GE(s.state_source_errors, 4u);  // every second call threw, and did not end the thread
  EXPECT_EQ(s.publish_errors, 0u);
  // Started again after a stop, it publishes again on a new thread.
  p->start();
  EXPECT_TRUE(p->stats().running);
  EXPECT_TRUE(wait_for([&] { return p->stats().states_published >= s.states_published + 5; }));
  p->stop();
  EXPECT_FALSE(p->stats().running);

  spg::telemetry::OperationEvent e;
  e.operation_id = "op";
  EXPECT_TRUE(p->publish_event(e));
  spg::StiffnessProfile profile;
  profile.steps.resize(11);
  profile.curve.resize(12);
  EXPECT_TRUE(p->publish_profile(profile, "prof-1", "tube_A"));
  EXPECT_EQ(p->stats().events_published, 1u);
  EXPECT_EQ(p->stats().profiles_published, 1u);
}

TEST(Publisher, OversizedProfileIsRefused) {
  std::string error;
  auto p = Publisher::create(good_config(), {}, &error);
  ASSERT_NE(p, nullptr) << error;
  spg::StiffnessProfile profile;
  profile.steps.resize(129);
  EXPECT_FALSE(p->publish_profile(profile, "too-big", ""));
  const auto s = p->stats();
  EXPECT_EQ(s.profiles_published, 0u);
  EXPECT_EQ(s.publish_errors, 1u);
  EXPECT_NE(s.last_error.find("bounds"), std::string::npos) << s.last_error;
}

}  // namespace
