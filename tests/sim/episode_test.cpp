#include "airhunt/sim/episode.hpp"

#include <gtest/gtest.h>

#include "airhunt/world/generator.hpp"

namespace airhunt::sim {
namespace {

TEST(EpisodeTest, DistanceToObjectIsZeroInsideAndEuclideanOutside) {
  world::SceneObject o;
  o.p_W = Vec3d(0, 0, 0);
  o.size_m = Vec3d(4, 2, 2);
  EXPECT_DOUBLE_EQ(DistanceToObject(Vec3d(1, 0.5, 1), o), 0.0);
  EXPECT_NEAR(DistanceToObject(Vec3d(5, 0, 1), o), 3.0, 1e-12);
  EXPECT_NEAR(DistanceToObject(Vec3d(2, 1, 5), o), 3.0, 1e-12);
}

TEST(EpisodeTest, SpawnPoseIsFreeInsideTheVolumeAndInTheDistanceBand) {
  world::GeneratorOptions g;
  g.family = "neighborhood";
  g.seed = 3;
  g.size_m = 250.0;
  const world::Scene scene = std::move(world::GenerateScene(g)).value();
  const auto caster = std::move(world::RayCaster::Create(scene)).value();
  SpawnOptions o;
  o.min_distance_to_target_m = 30.0;
  o.max_distance_to_target_m = 80.0;
  Rng rng(4);
  int found = 0;
  for (std::size_t i = 0; i < scene.objects.size() && found < 10; i += 7) {
    const world::SceneObject& target = scene.objects[i];
    const auto pose = FindSpawnPose(scene, *caster, target, o, rng);
    if (!pose.ok()) continue;
    ++found;
    const double d = (pose->p_W.head<2>() - target.p_W.head<2>()).norm();
    EXPECT_GE(d, o.min_distance_to_target_m - 1e-9);
    EXPECT_LE(d, o.max_distance_to_target_m + 1e-9);
    EXPECT_TRUE(scene.flight_volume.Contains(pose->p_W));
    EXPECT_FALSE(caster->Closest(pose->p_W.cast<float>(), static_cast<float>(o.clearance_m)).has_value());
  }
  EXPECT_GE(found, 5);
}

TEST(EpisodeTest, ImpossibleBandIsInfeasible) {
  world::GeneratorOptions g;
  g.family = "downtown";
  g.seed = 1;
  g.size_m = 150.0;
  const world::Scene scene = std::move(world::GenerateScene(g)).value();
  const auto caster = std::move(world::RayCaster::Create(scene)).value();
  ASSERT_FALSE(scene.objects.empty());
  SpawnOptions o;
  o.min_distance_to_target_m = 5000.0;
  o.max_distance_to_target_m = 6000.0;
  o.max_attempts = 50;
  Rng rng(1);
  const auto r = FindSpawnPose(scene, *caster, scene.objects[0], o, rng);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInfeasible);
  o.max_distance_to_target_m = 1.0;
  EXPECT_FALSE(FindSpawnPose(scene, *caster, scene.objects[0], o, rng).ok());
  EXPECT_NE(o.Validate().find("distance band"), std::string::npos);
}

}  // namespace
}  // namespace airhunt::sim
