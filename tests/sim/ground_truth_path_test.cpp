#include "airhunt/sim/ground_truth_path.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "airhunt/sim/collision.hpp"
#include "airhunt/world/mesh_builder.hpp"

namespace airhunt::sim {
namespace {

using world::LabelOf;
using world::Paint;
using world::SurfaceClass;

constexpr double kR = 0.3;  // drone radius

// Grass ground 200 m × 200 m, flight band [1, ceiling] m, a 2 × 1 × 1 m target box at x = 60.
world::Scene OpenScene(double ceiling_m) {
  world::Scene s;
  s.family = "test";
  s.size_x_m = s.size_y_m = 200.0;
  s.flight_volume = {Vec2d(-95, -95), Vec2d(95, 95), 1.0, ceiling_m};
  world::AddGroundRect(&s.mesh, -100, -100, 100, 100, 0.0, Paint{LabelOf(SurfaceClass::kGrass), 0, {0, 200, 0}});
  const int cat = *world::CategoryFromName("bench");
  world::SceneObject o;
  o.instance_id = s.NewInstance(world::LabelOfCategory(cat));
  o.category = cat;
  o.colour = "red";
  o.p_W = Vec3d(60, 0, 0);
  o.size_m = Vec3d(2, 1, 1);
  o.surface = SurfaceClass::kGrass;
  world::AddBox(&s.mesh, o.p_W, 0.0, o.size_m, Paint{world::LabelOfCategory(cat), o.instance_id, {200, 0, 0}});
  s.objects.push_back(o);
  return s;
}

// A wall x in [29, 31], y in [-half_width, half_width], of the given height.
void AddWall(world::Scene* s, double half_width, double height) {
  const std::uint32_t id = s->NewInstance(LabelOf(SurfaceClass::kBuilding));
  world::AddBoxWithTop(&s->mesh, Vec3d(30, 0, 0), 0.0, Vec3d(2, 2 * half_width, height),
                       Paint{LabelOf(SurfaceClass::kBuilding), id, {9, 9, 9}}, Paint{LabelOf(SurfaceClass::kRoof), id, {7, 7, 7}});
}

double DistToBox(const Vec3d& p, const world::SceneObject& o) {
  const Aabb b = o.Bounds();
  return (p - p.cwiseMax(b.min).cwiseMin(b.max)).norm();
}

void ExpectCollisionFree(const world::RayCaster& caster, const GroundTruthPath& path) {
  for (std::size_t i = 1; i < path.waypoints_W.size(); ++i) {
    EXPECT_FALSE(CheckSweep(caster, path.waypoints_W[i - 1], path.waypoints_W[i], kR).collided) << "leg " << i;
  }
}

const Vec3d kStart(0, 0, 2.5);

TEST(GroundTruthPathTest, OpenGroundGivesTheStraightSegmentToTheGoalRegion) {
  const world::Scene scene = OpenScene(30.0);
  const auto caster = std::move(world::RayCaster::Create(scene)).value();
  const auto dut = ShortestPathToTarget(scene, *caster, kStart, scene.objects[0]);
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  // Nearest box point (59, 0, 1): sqrt(59^2 + 1.5^2) - 5.
  EXPECT_NEAR(dut->length_m, std::hypot(59.0, 1.5) - 5.0, 1e-4);
  EXPECT_TRUE(dut->straight);
  EXPECT_NEAR(DistToBox(dut->waypoints_W.back(), scene.objects[0]), 5.0, 1e-6);
}

TEST(GroundTruthPathTest, TallWallForcesADetourAroundItsEnd) {
  world::Scene scene = OpenScene(20.0);
  AddWall(&scene, 20.0, 40.0);  // above the ceiling: must go round
  const auto caster = std::move(world::RayCaster::Create(scene)).value();
  const auto dut = ShortestPathToTarget(scene, *caster, kStart, scene.objects[0]);
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  EXPECT_FALSE(dut->straight);
  // Taut string around the inflated wall's corners (28.7, 20.3) and (31.3, 20.3), then straight
  // to the goal region (the z offsets only lengthen the true path).
  const Vec3d a(28.7, 20.3, 2.5);
  const Vec3d b(31.3, 20.3, 2.5);
  const double lower = (a - kStart).head<2>().norm() + (b - a).norm() + DistToBox(b, scene.objects[0]) - 5.0;
  EXPECT_GE(dut->length_m, lower - 0.05);
  EXPECT_LE(dut->length_m, lower * 1.04);
  EXPECT_LE(DistToBox(dut->waypoints_W.back(), scene.objects[0]), 5.0 + 1e-6);
  ExpectCollisionFree(*caster, *dut);
}

TEST(GroundTruthPathTest, LowWallIsFlownOverInsideTheAltitudeBand) {
  world::Scene scene = OpenScene(30.0);
  AddWall(&scene, 40.0, 8.0);  // 80 m wide, 8 m high: over is far shorter than round
  const auto caster = std::move(world::RayCaster::Create(scene)).value();
  const auto dut = ShortestPathToTarget(scene, *caster, kStart, scene.objects[0]);
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  double max_z = 0.0;
  for (const Vec3d& p : dut->waypoints_W) max_z = std::max(max_z, p.z());
  EXPECT_GT(max_z, 8.3);
  // Over the top: start -> (28.7, 0, 8.3) -> (31.3, 0, 8.3) -> goal region is a lower bound.
  const Vec3d a(28.7, 0, 8.3);
  const Vec3d b(31.3, 0, 8.3);
  const double lower = (a - kStart).norm() + (b - a).norm() + DistToBox(b, scene.objects[0]) - 5.0;
  EXPECT_GE(dut->length_m, lower - 0.05);
  EXPECT_LE(dut->length_m, lower * 1.04);
  ExpectCollisionFree(*caster, *dut);
}

TEST(GroundTruthPathTest, EnclosedTargetIsInfeasibleAndABudgetRunsOut) {
  world::Scene scene = OpenScene(20.0);
  scene.flight_volume = {Vec2d(-20, -20), Vec2d(80, 20), 1.0, 12.0};
  // A closed box of walls around the target, taller than the ceiling.
  const std::uint32_t id = scene.NewInstance(LabelOf(SurfaceClass::kBuilding));
  const Paint wall{LabelOf(SurfaceClass::kBuilding), id, {9, 9, 9}};
  world::AddBox(&scene.mesh, Vec3d(50, 0, 0), 0.0, Vec3d(1, 22, 30), wall, true);
  world::AddBox(&scene.mesh, Vec3d(70, 0, 0), 0.0, Vec3d(1, 22, 30), wall, true);
  world::AddBox(&scene.mesh, Vec3d(60, 10.5, 0), 0.0, Vec3d(21, 1, 30), wall, true);
  world::AddBox(&scene.mesh, Vec3d(60, -10.5, 0), 0.0, Vec3d(21, 1, 30), wall, true);
  const auto caster = std::move(world::RayCaster::Create(scene)).value();
  const auto dut = ShortestPathToTarget(scene, *caster, kStart, scene.objects[0]);
  ASSERT_FALSE(dut.ok());
  EXPECT_EQ(dut.status().code(), StatusCode::kInfeasible);
  GroundTruthPathOptions o;
  o.max_expansions = 10;
  const auto limited = ShortestPathToTarget(scene, *caster, kStart, scene.objects[0], o);
  ASSERT_FALSE(limited.ok());
  EXPECT_EQ(limited.status().code(), StatusCode::kTimeout);
}

TEST(GroundTruthPathTest, BadStartAndOptionsAreRejected) {
  const world::Scene scene = OpenScene(30.0);
  const auto caster = std::move(world::RayCaster::Create(scene)).value();
  auto r = ShortestPathToTarget(scene, *caster, Vec3d(0, 0, 50), scene.objects[0]);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("outside the flight volume"), std::string::npos);
  r = ShortestPathToTarget(scene, *caster, Vec3d(60, 0, 1.1), scene.objects[0]);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("in collision"), std::string::npos);
  GroundTruthPathOptions o;
  o.cell_m = -2;
  r = ShortestPathToTarget(scene, *caster, kStart, scene.objects[0], o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("cell_m = -2"), std::string::npos);
}

TEST(GroundTruthPathTest, SegmentIsFreeAgreesWithTheSweptSphereTest) {
  world::Scene scene = OpenScene(30.0);
  AddWall(&scene, 20.0, 40.0);
  const auto caster = std::move(world::RayCaster::Create(scene)).value();
  EXPECT_FALSE(SegmentIsFree(*caster, kStart, Vec3d(50, 0, 2.5), kR));
  EXPECT_TRUE(SegmentIsFree(*caster, Vec3d(0, 25, 2.5), Vec3d(50, 25, 2.5), kR));
  EXPECT_FALSE(SegmentIsFree(*caster, Vec3d(0, 20.2, 2.5), Vec3d(50, 20.2, 2.5), kR));  // grazes the end
  EXPECT_FALSE(SegmentIsFree(*caster, Vec3d(0, 5, 0.2), Vec3d(10, 5, 0.2), kR));        // ground
}

}  // namespace
}  // namespace airhunt::sim
