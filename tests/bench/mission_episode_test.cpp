#include "airhunt/bench/mission_episode.hpp"

#include <gtest/gtest.h>

namespace airhunt::bench {
namespace {

TEST(MissionEpisodeTest, UnknownMethodIsRejectedAndOracleIsRouted) {
  const auto suite = BuildSuite("ci", std::nullopt);
  ASSERT_TRUE(suite.ok());
  WorldCache cache;
  const EpisodeFunction dut = MakeMissionEpisodeFunction(&cache, mission::MissionConfig{});
  const auto bad = dut(suite->episodes[0], "teleport", 1);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("teleport"), std::string::npos);
  const auto oracle = dut(suite->episodes[0], "oracle", 1);
  ASSERT_TRUE(oracle.ok()) << oracle.status().ToString();
  EXPECT_TRUE(oracle->metrics.success);
}

TEST(MissionEpisodeTest, ShortAirHuntEpisodeRunsOnTheSuitesWorldWithItsLimits) {
  auto suite = BuildSuite("ci", std::nullopt);
  ASSERT_TRUE(suite.ok());
  EpisodeSpec e = suite->episodes[0];
  e.time_limit_s = 20.0;  // a short flight keeps the test quick; the limit must be applied
  const mission::MissionConfig config;
  WorldCache cache(world::GenerateScene, 2, GroundTruthOptionsOf(config));
  const EpisodeFunction dut = MakeMissionEpisodeFunction(&cache, config);
  const auto out = dut(e, "airhunt", 7);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_LE(out->metrics.ft_s, e.time_limit_s + 1.0 + 1e-9);
  EXPECT_LE(out->vlm_queries, e.max_vlm_queries);
  const auto path = cache.ShortestPath(e);
  ASSERT_TRUE(path.ok());
  EXPECT_NEAR(out->metrics.shortest_path_m, path->length_m, 1e-6);  // the same ground truth
  EXPECT_GE(out->metrics.min_distance_m, 0.0);
  EXPECT_LE(out->metrics.min_distance_m, out->metrics.dtg_m + 1e-9);
  if (!out->metrics.success) {
    EXPECT_DOUBLE_EQ(out->metrics.spl, 0.0);
  }
}

}  // namespace
}  // namespace airhunt::bench
