#include "airhunt/bench/suite.hpp"

#include <gtest/gtest.h>

#include <map>

#include "airhunt/harness/episode_config.hpp"
#include "airhunt/sim/detector.hpp"
#include "airhunt/sim/episode.hpp"
#include "airhunt/sim/instruction.hpp"
#include "airhunt/world/ray_caster.hpp"

namespace airhunt::bench {
namespace {

// Small worlds keep the test fast; the suite logic does not depend on world size.
Result<world::Scene> SmallWorld(const world::GeneratorOptions& g) {
  world::GeneratorOptions small = g;
  small.size_m = 200.0;
  return world::GenerateScene(small);
}

TEST(SuiteTest, UnknownSuiteListsTheKnownOnes) {
  const auto dut = BuildSuite("huge", std::nullopt, SmallWorld);
  ASSERT_FALSE(dut.ok());
  EXPECT_EQ(dut.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(dut.status().message().find("unknown suite 'huge' (known: paper, quick, ci, far)"), std::string::npos)
      << dut.status().message();
}

TEST(SuiteTest, CiSuiteIsTwoShortEpisodesAndDeterministicFromItsSeed) {
  const auto a = BuildSuite("ci", std::nullopt);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_EQ(a->episodes.size(), 2u);
  EXPECT_EQ(a->seed, *DefaultSuiteSeed("ci"));
  for (const EpisodeSpec& e : a->episodes) {
    EXPECT_LE(e.time_limit_s, 300.0);
    EXPECT_GE(e.start_distance_m, 7.0 - 1e-9);
    EXPECT_LE(e.start_distance_m, 61.0 + 1e-9);
    EXPECT_EQ(e.max_vlm_queries, 50);
    EXPECT_FALSE(e.instruction.empty());
  }
  const auto again = BuildSuite("ci", std::nullopt);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(a->Hash(), again->Hash());
  const auto other = BuildSuite("ci", 99);
  ASSERT_TRUE(other.ok());
  EXPECT_EQ(other->episodes.size(), 2u);
  EXPECT_NE(other->Hash(), a->Hash());
}

TEST(SuiteTest, QuickSuiteHasTwoEpisodesPerFamilyWithDistinctTargetsNamedInTheWorld) {
  const auto dut = BuildSuite("quick", 5, SmallWorld);
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  ASSERT_EQ(dut->episodes.size(), 8u);
  std::map<std::string, int> per_family;
  for (const EpisodeSpec& e : dut->episodes) ++per_family[e.family];
  EXPECT_EQ(per_family, (std::map<std::string, int>{{"cabinlake", 2}, {"downtown", 2}, {"neighborhood", 2}, {"venice", 2}}));
  EXPECT_GE(dut->CategoryCount(), 6);  // least-used category first: few repeats in 8 episodes
  // Each episode's target exists in its regenerated world with the stated category, and the
  // start is in the distance band.
  for (const EpisodeSpec& e : dut->episodes) {
    const auto scene = SmallWorld(WorldOptionsOf(e));
    ASSERT_TRUE(scene.ok());
    const world::SceneObject* target = scene->FindObject(e.target_instance);
    ASSERT_NE(target, nullptr) << e.id;
    EXPECT_EQ(world::CategoryInfoOf(target->category).name, e.target_category);
    const double d = (e.start.p_W - target->p_W).head<2>().norm();
    EXPECT_GE(d, 7.0 - 1e-6) << e.id;
    EXPECT_LE(d, 61.0 + 1e-6) << e.id;
    EXPECT_TRUE(scene->flight_volume.Contains(e.start.p_W));
  }
}

// The paper regime (docs/bench.md): from every start, the default mission's cameras and detector
// model cannot detect the target during the initial rotation (recomputed here from scratch).
TEST(SuiteTest, QuickSuiteTargetsAreHiddenFromTheStart) {
  const auto dut = BuildSuite("quick", 5, SmallWorld);
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  const harness::EpisodeConfig sensors;
  for (const EpisodeSpec& e : dut->episodes) {
    const auto scene = SmallWorld(WorldOptionsOf(e));
    ASSERT_TRUE(scene.ok());
    auto caster = world::RayCaster::Create(*scene);
    ASSERT_TRUE(caster.ok());
    const sim::SimulatedDetector detector(*scene, sensors.detector, 0);
    const double p = sim::MaxDetectionProbabilityDuringRotation(
        **caster, e.start, sim::ThreeCameraRig(sensors.sim.camera), detector, *scene->FindObject(e.target_instance));
    EXPECT_LT(p, 0.01) << e.id;
  }
}

// Paper suite seed 2027: one downtown world hides only 9 of the 11 targets it should give; the
// other world of the family takes the rest, so the suite still has its 85 episodes and 22 of them
// in downtown.
TEST(SuiteTest, AWorldShortOfHiddenStartsPassesItsShareOn) {
  const auto dut = BuildSuite("paper", 2027);
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  ASSERT_EQ(dut->episodes.size(), 85u);
  std::map<std::string, std::map<std::uint64_t, int>> per_world;
  for (const EpisodeSpec& e : dut->episodes) ++per_world[e.family][e.world_seed];
  int downtown = 0;
  bool uneven = false;
  for (const auto& [seed, n] : per_world["downtown"]) {
    downtown += n;
    uneven = uneven || n != 11;
  }
  EXPECT_EQ(downtown, 22);
  EXPECT_TRUE(uneven);
}

// `far` keeps the earlier suite: the same episodes as `paper` had for the same seed before the
// paper regime (starts 60-180 m, 900 s), the target possibly in view.
TEST(SuiteTest, FarSuiteStartsSixtyToHundredEightyMetresAway) {
  const auto dut = BuildSuite("far", std::nullopt);
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  ASSERT_EQ(dut->episodes.size(), 85u);
  for (const EpisodeSpec& e : dut->episodes) {
    EXPECT_GE(e.start_distance_m, 60.0 - 1e-6) << e.id;
    EXPECT_LE(e.start_distance_m, 180.0 + 1e-6) << e.id;
    EXPECT_EQ(e.time_limit_s, 900.0);
  }
}

TEST(SuiteTest, InstructionsNameTheTargetsCategoryAndColour) {
  const auto dut = BuildSuite("quick", 3, SmallWorld);
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  for (const EpisodeSpec& e : dut->episodes) {
    const auto scene = SmallWorld(WorldOptionsOf(e));
    ASSERT_TRUE(scene.ok());
    const world::SceneObject& target = *scene->FindObject(e.target_instance);
    const auto parsed = sim::ParseInstruction(e.instruction);
    ASSERT_TRUE(parsed.ok()) << e.instruction;
    EXPECT_EQ(parsed->category, target.category) << e.instruction;
    EXPECT_EQ(parsed->colour, target.colour) << e.instruction;
  }
}

}  // namespace
}  // namespace airhunt::bench
