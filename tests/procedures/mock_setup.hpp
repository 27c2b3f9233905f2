#pragma once
// Set-up shared by the procedures' tests: an active mock on the stepped clock, and the stable
// reason of a refusal.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "spg/core/error.hpp"
#include "spg/drivers/mock.hpp"

namespace spg::procedures::test {

/// A configured, active mock on the stepped clock (`time_scale` simulated seconds per second).
inline std::unique_ptr<drivers::MockDriver> active_mock(double time_scale, unsigned seed) {
  drivers::MockConfig c;
  c.time_scale = time_scale;
  c.clock = drivers::MockClockMode::kStepped;
  c.seed = seed;
  auto d = std::make_unique<drivers::MockDriver>(c);
  EXPECT_TRUE(d->configure().ok);
  EXPECT_TRUE(d->activate().ok);
  return d;
}

/// The reason of the spg::Error that body throws ("NO_ERROR" if none).
template <class F>
std::string reason_of(F&& body) {
  try {
    body();
  } catch (const spg::Error& e) {
    return e.reason();
  }
  return "NO_ERROR";
}

}  // namespace spg::procedures::test
