// The seed of a test that draws random inputs: VOLCAST_TEST_SEED when set, else a fresh one.
// Printed (and recorded in the test's XML properties) either way, so a failure seen once can be
// run again with the same inputs.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

namespace volcast::testing {

inline uint32_t testSeed() {
  const char* env = std::getenv("VOLCAST_TEST_SEED");
  const uint32_t seed = env ? uint32_t(std::strtoul(env, nullptr, 10)) : std::random_device{}();
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name =
      info ? std::string(info->test_suite_name()) + "." + info->name() : std::string("test");
  std::printf("[ seed     ] %s: VOLCAST_TEST_SEED=%u repeats it\n", name.c_str(), seed);
  std::fflush(stdout);
  if (info) ::testing::Test::RecordProperty("seed", std::to_string(seed));
  return seed;
}

}  // namespace volcast::testing
