#include "airhunt/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <vector>

namespace airhunt {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(7), b(7), c(8);
  bool any_differs_from_c = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.Next();
    EXPECT_EQ(x, b.Next());
    any_differs_from_c |= (x != c.Next());
  }
  EXPECT_TRUE(any_differs_from_c);
}

TEST(Rng, MatchesIndependentReferenceImplementation) {
  // Pins the generator so that a change to it (which would silently change every benchmark
  // episode) is noticed. Expected values come from a separate Python implementation of
  // SplitMix64 seeding + xoshiro256** (Blackman & Vigna), not from this code.
  EXPECT_EQ(SplitMix64(0), 0xE220A8397B1DCDAFULL);
  Rng dut(0);
  EXPECT_EQ(dut.Next(), 0x1a70a846bd9cc2a9ULL);
  EXPECT_EQ(dut.Next(), 0x6a0ef250cd2b9e80ULL);
  EXPECT_EQ(dut.Next(), 0x61325a7589c2ff27ULL);
}

TEST(Rng, Uniform01InRangeWithRightMean) {
  Rng dut(1);
  double sum = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double u = dut.Uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.01);
}

TEST(Rng, UniformIntCoversInclusiveRangeEvenly) {
  Rng dut(2);
  std::map<std::int64_t, int> counts;
  for (int i = 0; i < 6000; ++i) counts[dut.UniformInt(-1, 4)]++;
  ASSERT_EQ(counts.size(), 6u);
  EXPECT_EQ(counts.begin()->first, -1);
  EXPECT_EQ(counts.rbegin()->first, 4);
  for (const auto& [value, count] : counts) EXPECT_NEAR(count, 1000, 150) << value;
  EXPECT_THROW(dut.UniformInt(3, 2), std::invalid_argument);
}

TEST(Rng, NormalHasUnitVariance) {
  Rng dut(3);
  double sum = 0.0, sum_sq = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double x = dut.Normal();
    sum += x;
    sum_sq += x * x;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 0.03);
  EXPECT_NEAR(sum_sq / n - mean * mean, 1.0, 0.05);
}

TEST(Rng, BernoulliExtremesAreExact) {
  Rng dut(4);
  for (int i = 0; i < 100; ++i) {
    EXPECT_FALSE(dut.Bernoulli(0.0));
    EXPECT_TRUE(dut.Bernoulli(1.0));
  }
}

TEST(RngStreams, NamedStreamsAreReproducibleAndIndependent) {
  const RngStreams dut(42);
  Rng lidar1 = dut.Stream("lidar");
  Rng lidar2 = dut.Stream("lidar");
  Rng camera = dut.Stream("camera");
  Rng lidar_other_seed = RngStreams(43).Stream("lidar");
  const auto x = lidar1.Next();
  EXPECT_EQ(x, lidar2.Next());
  EXPECT_NE(x, camera.Next());
  EXPECT_NE(x, lidar_other_seed.Next());
  EXPECT_NE(dut.Stream("episode", 0).Next(), dut.Stream("episode", 1).Next());
}

}  // namespace
}  // namespace airhunt
