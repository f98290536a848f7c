#include "airhunt/bench/mission_episode.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "airhunt/replay/reader.hpp"
#include "bench_test_util.hpp"

namespace airhunt::bench {
namespace {

TEST(MissionEpisodeTest, UnknownMethodIsRejectedAndOracleIsRouted) {
  const auto suite = BuildSuite("ci", std::nullopt);
  ASSERT_TRUE(suite.ok());
  WorldCache cache;
  const EpisodeFunction dut = MakeMissionEpisodeFunction(&cache, harness::EpisodeConfig{});
  const auto bad = dut(suite->episodes[0], RunKey{suite->episodes[0].id, "teleport", 0}, 1);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("teleport"), std::string::npos);
  const auto oracle = dut(suite->episodes[0], RunKey{suite->episodes[0].id, "oracle", 0}, 1);
  ASSERT_TRUE(oracle.ok()) << oracle.status().ToString();
  EXPECT_TRUE(oracle->metrics.success);
}

TEST(MissionEpisodeTest, AConfigSettingAKeyTheSuiteOwnsIsAnErrorNamingIt) {
  EXPECT_TRUE(CheckSuiteOwnedKeys(harness::EpisodeConfig{}, "c.yaml").ok());
  const auto message = [](const auto& change) {
    harness::EpisodeConfig config;
    change(&config);
    const Status s = CheckSuiteOwnedKeys(config, "c.yaml");
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    return s.message();
  };
  EXPECT_NE(message([](harness::EpisodeConfig* c) { c->mission.sim_time_limit_s = 60.0; })
                .find("c.yaml: 'mission.sim_time_limit_s' = 60 has no effect on a suite episode"),
            std::string::npos);
  EXPECT_NE(message([](harness::EpisodeConfig* c) { c->mission.max_vlm_queries = 10; }).find("mission.max_vlm_queries"),
            std::string::npos);
  EXPECT_NE(message([](harness::EpisodeConfig* c) { c->world.size_m = 150.0; }).find("world.size_m"), std::string::npos);
  EXPECT_NE(message([](harness::EpisodeConfig* c) { c->sim.spawn.min_distance_to_target_m = 5.0; }).find("sim.spawn"),
            std::string::npos);
  // airhunt run --suite goes through SpecFromSuite, which refuses it before flying anything.
  harness::EpisodeSpec spec;
  harness::EpisodeConfig config;
  config.mission.sim_time_limit_s = 60.0;
  const Status s = SpecFromSuite("ci", std::nullopt, "neighborhood-00", "airhunt", 0, &spec, &config);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("mission.sim_time_limit_s"), std::string::npos) << s.message();
}

TEST(MissionEpisodeTest, ShortAirHuntEpisodeRunsOnTheSuitesWorldWithItsLimits) {
  auto suite = BuildSuite("ci", std::nullopt);
  ASSERT_TRUE(suite.ok());
  EpisodeSpec e = suite->episodes[0];
  e.time_limit_s = 20.0;  // a short flight keeps the test quick; the limit must be applied
  const harness::EpisodeConfig config;
  WorldCache cache(world::GenerateScene, 2, GroundTruthOptionsOf(config));
  const EpisodeFunction dut = MakeMissionEpisodeFunction(&cache, config);
  const auto out = dut(e, RunKey{e.id, "airhunt", 0}, 7);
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

TEST(MissionEpisodeTest, RunZeroIsRecordedIntoTheReplaysDirectoryAndOtherRunsAreNot) {
  namespace fs = std::filesystem;
  auto suite = BuildSuite("ci", std::nullopt);
  ASSERT_TRUE(suite.ok());
  EpisodeSpec e = suite->episodes[0];
  e.time_limit_s = 15.0;
  const harness::EpisodeConfig config;
  WorldCache cache(world::GenerateScene, 2, GroundTruthOptionsOf(config));
  const std::string dir = testing::FreshDir("out");
  SweepReplayOptions replays;
  replays.enabled = true;
  const EpisodeFunction dut = MakeMissionEpisodeFunction(&cache, config, nullptr, replays, dir);
  const auto out = dut(e, RunKey{e.id, "airhunt", 0}, 7);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_TRUE(out->replay_status.ok()) << out->replay_status.ToString();
  const std::string path = ReplayPath(dir, e.id, "airhunt");
  EXPECT_EQ(out->replay_path, path);
  EXPECT_FALSE(fs::exists(path + kReplayTempSuffix));
  const auto log = replay::ReadReplay(path);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_TRUE(log->complete);
  EXPECT_EQ(log->header.method, "airhunt");
  EXPECT_EQ(log->header.metadata.value("episode", ""), e.id);
  EXPECT_EQ(log->end->outcome, sim::FailureReasonName(out->metrics.failure));

  const auto second = dut(e, RunKey{e.id, "geometric", 1}, 8);  // run 1: not recorded
  ASSERT_TRUE(second.ok()) << second.status().ToString();
  EXPECT_TRUE(second->replay_path.empty());
  EXPECT_FALSE(fs::exists(ReplayPath(dir, e.id, "geometric")));
}

}  // namespace
}  // namespace airhunt::bench
