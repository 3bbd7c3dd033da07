// The server's bounds: the message-rate token bucket and the histogram behind the TF editor.
#include <gtest/gtest.h>

#include <random>

#include "server/histogram.h"
#include "server/rate_limiter.h"
#include "test_seed.h"
#include "volcast_testing/procedural.h"

namespace volcast::web {
namespace {

using namespace std::chrono_literals;

TEST(WebRateLimiter, AdmitsTheBurstThenTheRate) {
  const auto t0 = RateLimiter::Clock::now();
  RateLimiter r(10, 5, t0);
  for (int i = 0; i < 5; ++i)
    EXPECT_TRUE(r.admit(t0)) << i;
  EXPECT_FALSE(r.admit(t0));
  EXPECT_FALSE(r.admit(t0 + 50ms));  // half a token
  EXPECT_TRUE(r.admit(t0 + 100ms));  // one token at 10/s
  EXPECT_FALSE(r.admit(t0 + 100ms));
  // A long pause refills to the burst, not beyond.
  const auto later = t0 + 10s;
  int admitted = 0;
  while (r.admit(later))
    ++admitted;
  EXPECT_EQ(admitted, 5);
}

TEST(WebRateLimiter, SustainedFloodGetsOnlyTheRate) {
  const auto t0 = RateLimiter::Clock::now();
  RateLimiter r(100, 200, t0);
  int admitted = 0;
  for (int i = 0; i < 100000; ++i)
    admitted += r.admit(t0 + i * 20us);  // 50000 msg/s for 2 s
  EXPECT_NEAR(admitted, 200 + 100 * 2, 2);
}

TEST(WebHistogram, CountsEveryVoxelInItsBin) {
  const unsigned seed = volcast::testing::testSeed();
  const Volume v = testing::randomVolume({17, 9, 13}, VoxelType::U16, seed, 100, 4000);
  const Histogram h = computeHistogram(v, 64);
  const ValueRange r = v.valueRange();
  EXPECT_EQ(h.lo, r.min);
  EXPECT_EQ(h.hi, r.max);
  std::vector<uint64_t> expected(64, 0);
  for (int64_t z = 0; z < 13; ++z)
    for (int64_t y = 0; y < 9; ++y)
      for (int64_t x = 0; x < 17; ++x) {
        // Exact integer arithmetic: bin = floor((v - min) * 64 / (max - min)).
        const auto value = int64_t(v.valueAt(x, y, z)), lo = int64_t(r.min), hi = int64_t(r.max);
        const int b = int(std::min<int64_t>(63, (value - lo) * 64 / (hi - lo)));
        ++expected[size_t(b)];
      }
  EXPECT_EQ(h.counts, expected) << "seed " << seed;
}

TEST(WebHistogram, ConstantAndFloatVolumes) {
  const Histogram c = computeHistogram(testing::constantBox({4, 4, 4}, VoxelType::U8, 7), 16);
  EXPECT_EQ(c.counts[0], 64u);
  EXPECT_EQ(c.hi, 8.0);  // an empty range still gets a usable width
  const Volume f = testing::linearField({10, 1, 1}, -1.0f, 0.5f, 0, 0);  // -1 .. 3.5
  const Histogram h = computeHistogram(f, 10);
  EXPECT_DOUBLE_EQ(h.lo, -1.0);
  EXPECT_DOUBLE_EQ(h.hi, 3.5);
  for (uint64_t n : h.counts)
    EXPECT_EQ(n, 1u);
}

}  // namespace
}  // namespace volcast::web
