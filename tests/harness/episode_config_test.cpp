#include "airhunt/harness/episode_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

namespace airhunt::harness {
using namespace airhunt::mission;  // the mission core the harness drives
namespace {

TEST(EpisodeConfig, DefaultsAreValidAndUseTheMissionSensorSettings) {
  const EpisodeConfig dut;
  EXPECT_EQ(dut.Validate(), "");
  EXPECT_EQ(dut.mission.success_radius_m, 5.0);
  EXPECT_EQ(dut.mission.max_vlm_queries, 50);
  EXPECT_FALSE(dut.sim.camera.shadows);
  EXPECT_LT(dut.sim.lidar.rays_per_scan, sim::LidarOptions{}.rays_per_scan);
  // Tilted down: the lowest beam reaches the ground within the 10 m range from 3 m up.
  EXPECT_LT(dut.sim.lidar.min_elevation_deg, -20.0);
  EXPECT_GE(dut.sim.lidar.max_elevation_deg - dut.sim.lidar.min_elevation_deg, 50.0);
}

TEST(ExplorationVolume, IsTheSceneVolumeCutByTheConfiguredViewpointBox) {
  const Aabb scene(Vec3d(-100, -80, 1), Vec3d(100, 80, 60));
  planning::ViewpointOptions vp;  // defaults reach beyond the scene: the scene's volume
  Aabb v = ExplorationVolume(scene, vp);
  EXPECT_EQ(v.min, scene.min);
  EXPECT_EQ(v.max, scene.max);
  vp.flight_volume_min_m = {-375, -375, 2.5};  // a height band
  vp.flight_volume_max_m = {375, 375, 12};
  v = ExplorationVolume(scene, vp);
  EXPECT_EQ(v.min, Vec3d(-100, -80, 2.5));
  EXPECT_EQ(v.max, Vec3d(100, 80, 12));
  vp.flight_volume_min_m = {-375, -375, 70};  // above the scene's ceiling
  vp.flight_volume_max_m = {375, 375, 80};
  EXPECT_TRUE(ExplorationVolume(scene, vp).IsEmpty());
}

TEST(ExplorationVolume, ASearchHalfWidthCutsASquareAroundTheStartInXYOnly) {
  const Aabb scene(Vec3d(-100, -80, 1), Vec3d(100, 80, 60));
  const planning::ViewpointOptions vp;
  Aabb v = ExplorationVolume(scene, vp, Vec3d(10, -60, 3), 30.0);
  EXPECT_EQ(v.min, Vec3d(-20, -80, 1)) << "clipped by the scene at y = -80";
  EXPECT_EQ(v.max, Vec3d(40, -30, 60)) << "heights stay the scene's";
  v = ExplorationVolume(scene, vp, Vec3d(10, -60, 3), 0.0);
  EXPECT_EQ(v.min, scene.min) << "0 = no box";
  EXPECT_EQ(v.max, scene.max);
}

TEST(ExplorationSettings, ValidateRejectsANegativeSearchHalfWidth) {
  ExplorationSettings o;
  o.search_half_width_m = -1.0;
  EXPECT_NE(o.Validate().find("search_half_width_m = -1"), std::string::npos) << o.Validate();
}

TEST(ExplorationSettings, TheSearchRingGrowsFromItsStartRadiusAndIsOffAtZero) {
  mission::ExplorationSettings o;
  EXPECT_DOUBLE_EQ(o.SearchRingRadius(100.0), 20.0 + 0.05 * 100.0);  // the defaults
  o.search_ring_start_radius_m = 0.0;
  EXPECT_EQ(o.SearchRingRadius(100.0), 0.0);  // no ring
  o.search_ring_start_radius_m = 30.0;
  o.search_ring_growth_mps = 0.15;
  EXPECT_DOUBLE_EQ(o.SearchRingRadius(0.0), 30.0);
  EXPECT_DOUBLE_EQ(o.SearchRingRadius(200.0), 60.0);
  EXPECT_DOUBLE_EQ(o.SearchRingRadius(-5.0), 30.0);  // before the first plan: the start radius
  EXPECT_EQ(o.Validate(), "");
  o.search_ring_start_radius_m = -1.0;
  EXPECT_NE(o.Validate().find("search_ring_start_radius_m = -1"), std::string::npos) << o.Validate();
  o.search_ring_start_radius_m = 30.0;
  o.search_ring_growth_mps = std::nan("");
  EXPECT_NE(o.Validate().find("search_ring_growth_mps = nan"), std::string::npos) << o.Validate();
  o.search_ring_growth_mps = 0.05;
  o.search_ring_step_m = 0.0;
  EXPECT_NE(o.Validate().find("search_ring_step_m = 0"), std::string::npos) << o.Validate();
}

TEST(EpisodeConfig, LoadsNestedKeys) {
  EpisodeConfig dut;
  ASSERT_TRUE(LoadOptionsFromYaml("mission:\n  success_radius_m: 4.0\n  executor: realtime\n"
                                  "sim:\n  lidar:\n    rays_per_scan: 900\n",
                                  "test.yaml", &dut)
                  .ok());
  EXPECT_EQ(dut.mission.success_radius_m, 4.0);
  EXPECT_EQ(dut.mission.executor, ExecutorKind::kRealTime);
  EXPECT_EQ(dut.sim.lidar.rays_per_scan, 900);
}

TEST(EpisodeConfig, UnknownKeyIsAnErrorNamingIt) {
  EpisodeConfig dut;
  const Status s = LoadOptionsFromYaml("mission:\n  succes_radius_m: 4.0\n", "test.yaml", &dut);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("mission.succes_radius_m"), std::string::npos) << s.message();
}

TEST(EpisodeConfig, BadEnumValueIsAnError) {
  EpisodeConfig dut;
  const Status s = LoadOptionsFromYaml("mission:\n  executor: warp\n", "test.yaml", &dut);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("warp"), std::string::npos);
}

TEST(EpisodeConfig, ValidateNamesSectionAndField) {
  EpisodeConfig dut;
  dut.mission.success_radius_m = -2.0;
  EXPECT_NE(dut.Validate().find("mission.success_radius_m = -2"), std::string::npos) << dut.Validate();
  EpisodeConfig real;
  real.vlm.backend = "openai";
  EXPECT_NE(real.Validate().find("realtime"), std::string::npos);
}

// Regression (issue 23): vlm.openai.* was validated only when --vlm openai was given.
TEST(EpisodeConfig, OpenAiSectionIsValidatedWithTheSimulatedBackEndToo) {
  EpisodeConfig dut;
  ASSERT_EQ(dut.vlm.backend, "simulated");
  dut.vlm.openai.max_attempts = 0;
  EXPECT_NE(dut.Validate().find("vlm.openai.max_attempts = 0"), std::string::npos) << dut.Validate();
}

TEST(EpisodeConfig, AKeyAnEpisodeOverwritesIsAnErrorNamingTheKeyToSet) {
  EpisodeConfig dut;
  dut.exploration.planner.viewpoints.drone_radius_m = 0.5;
  EXPECT_NE(dut.Validate().find("exploration.planner.viewpoints.drone_radius_m = 0.5 has no effect"), std::string::npos)
      << dut.Validate();
  EXPECT_NE(dut.Validate().find("sim.drone.radius_m"), std::string::npos);
  dut.sim.drone.radius_m = 0.5;  // the same value in both places is consistent
  EXPECT_EQ(dut.Validate(), "");
  EpisodeConfig gt;
  gt.sim.ground_truth.success_radius_m = 3.0;
  EXPECT_NE(gt.Validate().find("mission.success_radius_m"), std::string::npos) << gt.Validate();
  EpisodeConfig source_only;  // changing only the source key is what users should do
  source_only.sim.drone.radius_m = 0.45;
  source_only.mission.success_radius_m = 4.0;
  EXPECT_EQ(source_only.Validate(), "");
}

// "Nothing to explore" is a duration (it was 50 planning ticks, 5 s only at 10 Hz).
TEST(EpisodeConfig, NothingToExploreIsADurationOfAtLeastOnePlanningTick) {
  EpisodeConfig dut;
  EXPECT_EQ(dut.exploration.nothing_to_explore_after_s, 5.0);
  dut.exploration.nothing_to_explore_after_s = -1.0;
  EXPECT_NE(dut.Validate().find("exploration.nothing_to_explore_after_s = -1"), std::string::npos) << dut.Validate();
  dut.exploration.nothing_to_explore_after_s = 0.02;
  dut.mission.planning_rate_hz = 10.0;
  EXPECT_NE(dut.Validate().find("shorter than one planning tick"), std::string::npos) << dut.Validate();
  dut.mission.planning_rate_hz = 50.0;
  EXPECT_EQ(dut.Validate(), "");
}

TEST(EpisodeConfig, DumpedYamlLoadsBackToTheSameConfig) {
  EpisodeConfig a;
  a.mission.sim_time_limit_s = 123.0;
  a.exploration.planner.strategy = planning::TourStrategy::kTwoStage;
  EpisodeConfig b;
  ASSERT_TRUE(LoadOptionsFromYaml(DumpOptionsToYaml(a), "dump.yaml", &b).ok());
  EXPECT_EQ(HashOptions(a), HashOptions(b));
  EXPECT_EQ(b.mission.sim_time_limit_s, 123.0);
}

// configs/default.yaml is what `airhunt run --help` points users to for every key; it must be
// the defaults exactly, or a changed default leaves it lying.
TEST(EpisodeConfig, TheShippedDefaultConfigIsTheDefaults) {
  const std::string path = std::string(AIRHUNT_SOURCE_DIR) + "/configs/default.yaml";
  Result<EpisodeConfig> shipped = LoadEpisodeConfig(path);
  ASSERT_TRUE(shipped.ok()) << shipped.status().ToString();
  EXPECT_EQ(HashOptions(*shipped), HashOptions(EpisodeConfig{}))
      << path << " is out of date: regenerate it with `airhunt run --print-config` (keep its header)";
  // The hash only sees the values: a key missing from the file loads as its default. The text
  // (below the '#' header) must list every key, as the dump does.
  std::string text;
  ASSERT_TRUE(ReadTextFile(path, &text).ok());
  std::size_t body = 0;
  while (body < text.size() && text[body] == '#') body = text.find('\n', body) + 1;
  std::istringstream file(text.substr(body));
  std::istringstream dump(DumpOptionsToYaml(EpisodeConfig{}));
  std::string file_line;
  std::string dump_line;
  for (int line = 1;; ++line) {
    const bool more_file = static_cast<bool>(std::getline(file, file_line));
    const bool more_dump = static_cast<bool>(std::getline(dump, dump_line));
    if (!more_file && !more_dump) break;
    ASSERT_EQ(more_file ? file_line : "<end of file>", more_dump ? dump_line : "<end of the defaults>")
        << path << ", line " << line << " below the header: regenerate it with `airhunt run --print-config` "
        << "(keep its header)";
  }
}

}  // namespace
}  // namespace airhunt::harness
