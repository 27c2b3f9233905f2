#pragma once
// Set-up shared by the domain tests: the mock on its stepped clock, active, and an in-memory
// storage seeded as the daemon seeds it (the built-in SPA model, optionally the study's
// templates).
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "spg/core/classify.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/core/study_tables.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/storage/storage.hpp"

namespace spg::domain::test_setup {

/// The mock of `c` on the stepped clock, configured and activated (a failure fails the test).
inline std::unique_ptr<drivers::MockDriver> active_stepped_mock(drivers::MockConfig c) {
  c.clock = drivers::MockClockMode::kStepped;
  auto driver = std::make_unique<drivers::MockDriver>(c);
  EXPECT_TRUE(driver->configure().ok);
  EXPECT_TRUE(driver->activate().ok);
  return driver;
}

/// Storage (":memory:" unless a path is given) with the built-in model active and, if asked, the
/// study's templates.
inline std::unique_ptr<storage::Storage> seeded_storage(bool with_study_templates,
                                                        const std::string& path = ":memory:") {
  auto storage = std::make_unique<storage::Storage>(path);
  StoredModel builtin;
  builtin.model = default_srt_m3064_model();
  builtin.name = "builtin";
  builtin.source = "builtin";
  std::vector<StoredTemplate> templates;
  if (with_study_templates) {
    for (auto& t : parse_compression_csv(study_compression_tests_csv()))
      templates.push_back({std::move(t), "builtin", 0});
  }
  storage->seed_if_new(builtin, templates);
  return storage;
}

}  // namespace spg::domain::test_setup
