// Small helpers the tests share: where the real datasets live, where outputs go.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace volcast::testing {

inline std::string sharedDataDir() {
  return VOLCAST_SHARED_DATA;
}

// Path of a dataset under ../shared/data; skips the test with a clear message when the folder
// is absent (a checkout without shared/), fails when the folder is there but the file is not.
#define VOLCAST_REQUIRE_DATASET(var, relative)                                               \
  std::string var = volcast::testing::sharedDataDir() + "/" + (relative);                    \
  if (!std::filesystem::exists(volcast::testing::sharedDataDir())) {                         \
    GTEST_SKIP() << "../shared/data is absent; skipping the real-data test on " << relative; \
  }                                                                                          \
  ASSERT_TRUE(std::filesystem::exists(var)) << "dataset missing: " << var

inline std::string testOutputPath(const std::string& name) {
  std::filesystem::create_directories(VOLCAST_TEST_OUTPUT_DIR);
  return std::string(VOLCAST_TEST_OUTPUT_DIR) + "/" + name;
}

}  // namespace volcast::testing
