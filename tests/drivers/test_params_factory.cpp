// DriverParams and the factory: typed getters, unknown keys and kinds named in the error.
#include <gtest/gtest.h>

#include "spg/core/error.hpp"
#include "spg/drivers/factory.hpp"
#include "spg/drivers/mock.hpp"

using namespace spg;
using namespace spg::drivers;

namespace {
template <class F>
std::string reason_of(F&& f, std::string* message = nullptr) {
  try {
    f();
  } catch (const spg::Error& e) {
    if (message) *message = e.what();
    return e.reason();
  }
  return "NO_THROW";
}
}  // namespace

TEST(DriverParams, TypedGettersParseAndNameTheKeyOnError) {
  const DriverParams p{{"a", " 2.5 "}, {"n", "7"}, {"b", "Yes"}, {"bad", "1.5x"}, {"c", "thin"}};
  EXPECT_DOUBLE_EQ(p.get_double("a", 0.0), 2.5);
  EXPECT_DOUBLE_EQ(p.get_double("missing", 4.0), 4.0);
  EXPECT_EQ(p.get_int("n", 0), 7);
  EXPECT_TRUE(p.get_bool("b", false));
  EXPECT_EQ(p.get_choice("c", "x", {"thin", "thick"}), "thin");
  std::string msg;
  EXPECT_EQ(reason_of([&] { p.get_double("bad", 0.0); }, &msg), "INVALID_PARAMETER");
  EXPECT_NE(msg.find("'bad'"), std::string::npos) << msg;
  EXPECT_EQ(reason_of([&] { p.get_double("a", 0.0, 3.0, 4.0); }, &msg), "INVALID_PARAMETER");
  EXPECT_NE(msg.find("'a'"), std::string::npos) << msg;
  EXPECT_EQ(reason_of([&] { p.get_int("a", 0); }), "INVALID_PARAMETER");
  EXPECT_EQ(reason_of([&] { p.get_bool("n", false); }), "INVALID_PARAMETER");
  EXPECT_EQ(reason_of([&] { p.get_choice("c", "x", {"slim"}); }), "INVALID_PARAMETER");
  EXPECT_EQ(reason_of([&] { p.require_string("nope"); }, &msg), "MISSING_PARAMETER");
  EXPECT_NE(msg.find("'nope'"), std::string::npos) << msg;
  EXPECT_EQ(reason_of([&] { p.check_known("mock", {"a", "n", "b", "c"}); }, &msg),
            "UNKNOWN_PARAMETER");
  EXPECT_NE(msg.find("'bad'"), std::string::npos) << msg;
}

TEST(Factory, UnknownKindListsTheKnownOnes) {
  std::string msg;
  EXPECT_EQ(reason_of([&] { make_driver("modbus", {}); }, &msg), "UNKNOWN_DRIVER");
  EXPECT_NE(msg.find("mock"), std::string::npos) << msg;
  EXPECT_NE(msg.find("replay"), std::string::npos) << msg;
  std::cout << "  error: " << msg << "\n";
}

TEST(Factory, MockParametersAreCheckedAndApplied) {
  std::string msg;
  EXPECT_EQ(reason_of([&] { make_driver("mock", {{"objekt", "thin"}}); }, &msg),
            "UNKNOWN_PARAMETER");
  EXPECT_NE(msg.find("'objekt'"), std::string::npos) << msg;
  EXPECT_EQ(reason_of([&] { make_driver("mock", {{"object", "banana"}}); }, &msg),
            "INVALID_PARAMETER");
  EXPECT_NE(msg.find("'object'"), std::string::npos) << msg;
  EXPECT_EQ(reason_of([&] { make_driver("mock", {{"pressure_tau_s", "-1"}}); }),
            "INVALID_PARAMETER");
  auto d = make_driver("mock", {{"object", "thick"}, {"gap_mm", "1.2"}, {"rig", "false"}});
  auto* mock = dynamic_cast<MockDriver*>(d.get());
  ASSERT_NE(mock, nullptr);
  EXPECT_EQ(mock->config().object, MockObject::kThick);
  EXPECT_DOUBLE_EQ(mock->config().gap_mm, 1.2);
  EXPECT_FALSE(d->capabilities().has_rig);
  EXPECT_EQ(d->kind(), "mock");
  EXPECT_EQ(d->state(), DriverState::kUnconfigured);
}

TEST(Factory, ReplayNeedsItsRecording) {
  std::string msg;
  EXPECT_EQ(reason_of([&] { make_driver("replay", {}); }, &msg), "MISSING_PARAMETER");
  EXPECT_NE(msg.find("'recording'"), std::string::npos) << msg;
  EXPECT_EQ(reason_of([&] {
              make_driver("replay", {{"recording", "/nonexistent.csv"},
                                     {"calibration_file", "/nonexistent.yaml"}});
            }),
            "RECORDING_NOT_FOUND");
}

TEST(Factory, LimitParametersNarrowTheRange) {
  auto d = make_driver("mock", {{"limit_min_kpa", "5"}, {"limit_max_kpa", "60"}});
  EXPECT_DOUBLE_EQ(d->limits().min_kpa, 5.0);
  EXPECT_DOUBLE_EQ(d->limits().max_kpa, 60.0);
  // Beyond the device's range: intersection, never wider.
  auto w = make_driver("mock", {{"limit_max_kpa", "150"}});
  EXPECT_DOUBLE_EQ(w->limits().max_kpa, 100.0);
  EXPECT_EQ(reason_of([&] { make_driver("mock", {{"limit_min_kpa", "70"}, {"limit_max_kpa", "60"}}); }),
            "INVALID_PARAMETER");
}
