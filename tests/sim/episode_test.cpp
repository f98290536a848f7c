#include "airhunt/sim/episode.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "airhunt/sim/detector.hpp"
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
  SpawnOptions far;
  far.max_distance_to_target_m = 1e20;  // reached an Embree assertion (issue 23)
  EXPECT_NE(far.Validate().find("max_distance_to_target_m = 1e+20: must be at most 10000"), std::string::npos)
      << far.Validate();
  SpawnOptions high;
  high.altitude_m = std::numeric_limits<double>::infinity();
  EXPECT_NE(high.Validate().find("altitude_m = inf"), std::string::npos) << high.Validate();
}

}  // namespace
world::Scene SmallNeighborhood() {
  world::GeneratorOptions g;
  g.family = "neighborhood";
  g.seed = 3;
  g.size_m = 250.0;
  return std::move(world::GenerateScene(g)).value();
}

TEST(EpisodeTest, SpawnFilterDecidesBeyondTheGeometry) {
  const world::Scene scene = SmallNeighborhood();
  const auto caster = std::move(world::RayCaster::Create(scene)).value();
  SpawnOptions o;
  o.min_distance_to_target_m = 10.0;
  o.max_distance_to_target_m = 60.0;
  const world::SceneObject& target = scene.objects.front();
  Rng rng(5);
  const auto none = FindSpawnPose(scene, *caster, target, o, rng, [](const PoseYaw&) { return false; });
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.status().code(), StatusCode::kInfeasible);
  int calls = 0;
  const auto east = FindSpawnPose(scene, *caster, target, o, rng, [&](const PoseYaw& p) {
    ++calls;
    return p.p_W.x() > target.p_W.x();
  });
  ASSERT_TRUE(east.ok()) << east.status().ToString();
  EXPECT_GT(east->p_W.x(), target.p_W.x());
  EXPECT_GE(calls, 1);
}

// The frustum culling of MaxDetectionProbabilityDuringRotation is exact: it gives the maximum
// over every rendered frame of the rotation, for targets that are seen and targets that are not.
TEST(EpisodeTest, RotationDetectionProbabilityIsTheMaximumOverEveryFrame) {
  const world::Scene scene = SmallNeighborhood();
  const auto caster = std::move(world::RayCaster::Create(scene)).value();
  CameraOptions camera;
  camera.width_px = 64;
  camera.height_px = 40;
  camera.shadows = false;
  const auto rig = ThreeCameraRig(camera);
  const SimulatedDetector detector(scene, SimulatedDetectorOptions{}, 0);
  RotationViewOptions rotation;
  rotation.yaw_step_rad = 0.5;
  SpawnOptions o;
  o.min_distance_to_target_m = 8.0;
  o.max_distance_to_target_m = 40.0;
  Rng rng(9);
  int seen = 0, hidden = 0;
  for (std::size_t i = 0; i < scene.objects.size() && seen + hidden < 12; i += 5) {
    const world::SceneObject& target = scene.objects[i];
    const auto start = FindSpawnPose(scene, *caster, target, o, rng);
    if (!start.ok()) continue;
    double brute = 0.0;
    const int steps = static_cast<int>(std::ceil(rotation.rotation_rad / rotation.yaw_step_rad));
    for (int k = 0; k <= steps; ++k) {
      const PoseYaw pose{start->p_W, start->yaw_rad + std::min(rotation.rotation_rad, k * rotation.yaw_step_rad)};
      for (const CameraMount& m : rig) {
        brute = std::max(brute, detector.InstanceProbability(ToCameraFrame(RenderCamera(*caster, pose, m, 0.0)),
                                                             target.instance_id));
      }
    }
    EXPECT_EQ(MaxDetectionProbabilityDuringRotation(*caster, *start, rig, detector, target, rotation), brute)
        << "target " << target.instance_id;
    (brute >= 0.01 ? seen : hidden) += 1;
  }
  EXPECT_GE(seen, 1);
  EXPECT_GE(hidden, 1);
}

}  // namespace airhunt::sim
