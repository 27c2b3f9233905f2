#pragma once
// Test-only: a mock driver configured (not activated) for the equilibrium checks of the mock's
// physics tests.
#include <gtest/gtest.h>

#include <memory>

#include "spg/drivers/mock.hpp"

namespace spg::test {

inline std::unique_ptr<drivers::MockDriver> configured(const drivers::MockConfig& c) {
  auto d = std::make_unique<drivers::MockDriver>(c);
  EXPECT_TRUE(d->configure().ok);
  return d;
}

}  // namespace spg::test
