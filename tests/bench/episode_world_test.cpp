#include "airhunt/bench/episode_world.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace airhunt::bench {
namespace {

TEST(EpisodeWorldTest, OracleFliesTheGroundTruthPathAndSucceedsWithSplOne) {
  const auto suite = BuildSuite("ci", std::nullopt);
  ASSERT_TRUE(suite.ok()) << suite.status().ToString();
  WorldCache cache;
  const EpisodeFunction dut = MakeOracleEpisodeFunction(&cache, 2.0);
  for (const EpisodeSpec& e : suite->episodes) {
    const auto out = dut(e, RunKey{e.id, "oracle", 0}, 1);
    ASSERT_TRUE(out.ok()) << e.id << ": " << out.status().ToString();
    EXPECT_TRUE(out->metrics.success) << e.id;
    EXPECT_DOUBLE_EQ(out->metrics.spl, 1.0);
    EXPECT_LE(out->metrics.dtg_m, 5.0 + 1e-6);
    // The path is at least the straight-line distance to the goal region.
    const auto world = cache.World(e);
    ASSERT_TRUE(world.ok());
    const double straight = (e.start.p_W - (*world)->scene.FindObject(e.target_instance)->Center()).norm();
    EXPECT_GE(out->metrics.path_length_m, straight - 5.0 - 0.5 * (*world)->scene.FindObject(e.target_instance)->size_m.norm() - 1e-6);
    EXPECT_NEAR(out->metrics.ft_s, out->metrics.path_length_m / 2.0, 1e-9);
  }
  EXPECT_FALSE(dut(suite->episodes[0], RunKey{suite->episodes[0].id, "airhunt", 0}, 1).ok());
}

TEST(EpisodeWorldTest, CacheBuildsEachWorldOnceAcrossThreadsAndRejectsAMissingTarget) {
  auto suite = BuildSuite("ci", std::nullopt);
  ASSERT_TRUE(suite.ok());
  std::atomic<int> built{0};
  WorldCache cache([&](const world::GeneratorOptions& g) {
    ++built;
    return world::GenerateScene(g);
  });
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&] { EXPECT_TRUE(cache.World(suite->episodes[0]).ok()); });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(built.load(), 1);
  EpisodeSpec bad = suite->episodes[0];
  bad.target_instance = 999999;
  const auto missing = cache.World(bad);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("target instance 999999"), std::string::npos);
}

}  // namespace
}  // namespace airhunt::bench
