#include "airhunt/sim/collision.hpp"

#include <gtest/gtest.h>

#include "airhunt/world/generator.hpp"
#include "airhunt/world/mesh_builder.hpp"

namespace airhunt::sim {
namespace {

using world::LabelOf;
using world::Paint;
using world::SurfaceClass;

// Ground, a 4 cm lamp post at (5, 0) and a 5 cm fence panel along y at x = -5.
world::Scene ThinObstacles() {
  world::Scene s;
  s.size_x_m = s.size_y_m = 40.0;
  s.flight_volume = {Vec2d(-20, -20), Vec2d(20, 20), 0.5, 30.0};
  world::AddGroundRect(&s.mesh, -20, -20, 20, 20, 0.0, Paint{LabelOf(SurfaceClass::kGrass), 0, {}});
  const auto pole = s.NewInstance(LabelOf(SurfaceClass::kLampPost));
  world::AddPrism(&s.mesh, Vec3d(5, 0, 0), 0.04, 6.0, 6, Paint{LabelOf(SurfaceClass::kLampPost), pole, {}});
  const auto fence = s.NewInstance(LabelOf(SurfaceClass::kFence));
  world::AddBox(&s.mesh, Vec3d(-5, 0, 0), 0.5 * kPi, Vec3d(6, 0.05, 1.2), Paint{LabelOf(SurfaceClass::kFence), fence, {}});
  return s;
}

class CollisionTest : public ::testing::Test {
 protected:
  void SetUp() override { caster_ = std::move(world::RayCaster::Create(ThinObstacles())).value(); }
  std::unique_ptr<world::RayCaster> caster_;
};

TEST_F(CollisionTest, SphereTouchingAThinPoleCollides) {
  const CollisionResult r = CheckSphere(*caster_, Vec3d(5.25, 0, 2), 0.3);
  EXPECT_TRUE(r.collided);
  EXPECT_NEAR(r.clearance_m, 0.25 - 0.04, 0.01);
  EXPECT_EQ(r.label, LabelOf(SurfaceClass::kLampPost));
  EXPECT_EQ(r.instance, 1u);
}

TEST_F(CollisionTest, SphereNextToThePoleIsFreeWithClearance) {
  const CollisionResult r = CheckSphere(*caster_, Vec3d(5.5, 0, 2), 0.3);
  EXPECT_FALSE(r.collided);
  EXPECT_NEAR(r.clearance_m, 0.46, 0.01);
  const CollisionResult far = CheckSphere(*caster_, Vec3d(0, 0, 10), 0.3);
  EXPECT_FALSE(far.collided);
  EXPECT_TRUE(std::isinf(far.clearance_m));
}

TEST_F(CollisionTest, ThinFencePanelCollides) {
  EXPECT_TRUE(CheckSphere(*caster_, Vec3d(-5.2, 1.0, 0.8), 0.3).collided);
  EXPECT_FALSE(CheckSphere(*caster_, Vec3d(-5.2, 1.0, 1.6), 0.3).collided) << "above the 1.2 m panel";
}

TEST_F(CollisionTest, GroundCountsAsGeometry) {
  EXPECT_TRUE(CheckSphere(*caster_, Vec3d(0, 0, 0.2), 0.3).collided);
  EXPECT_FALSE(CheckSphere(*caster_, Vec3d(0, 0, 0.5), 0.3).collided);
}

TEST_F(CollisionTest, SweepThroughThePoleIsCaughtEvenWithLargeSteps) {
  // The endpoints are 1 m either side of the pole; only intermediate samples touch it.
  const CollisionResult r = CheckSweep(*caster_, Vec3d(4, 0, 2), Vec3d(6, 0, 2), 0.3);
  EXPECT_TRUE(r.collided);
  EXPECT_EQ(r.label, LabelOf(SurfaceClass::kLampPost));
  EXPECT_FALSE(CheckSweep(*caster_, Vec3d(4, 1, 2), Vec3d(6, 1, 2), 0.3).collided);
}

TEST(CollisionGeneratedTest, LampPostsInAGeneratedSceneAreSolid) {
  world::GeneratorOptions g;
  g.family = "downtown";
  g.seed = 2;
  g.size_m = 200.0;
  const world::Scene scene = std::move(world::GenerateScene(g)).value();
  const auto caster = std::move(world::RayCaster::Create(scene)).value();
  // Find a lamp post's vertices and fly a sphere to 0.2 m from its axis.
  int checked = 0;
  for (std::size_t t = 0; t < scene.mesh.triangles.size() && checked < 5; ++t) {
    if (scene.mesh.labels[t] != LabelOf(SurfaceClass::kLampPost)) continue;
    const Vec3f v = scene.mesh.vertices[scene.mesh.triangles[t][0]];
    if (v.z() > 0.01f) continue;  // a base vertex of the pole (0.08 m from its axis)
    const CollisionResult r = CheckSphere(*caster, Vec3d(v.x(), v.y(), 3.0) + Vec3d(0.2, 0, 0), 0.3);
    EXPECT_TRUE(r.collided);
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace airhunt::sim
