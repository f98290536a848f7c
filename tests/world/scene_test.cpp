#include "airhunt/world/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "airhunt/world/mesh_builder.hpp"

namespace airhunt::world {
namespace {

Scene SmallScene() {
  Scene s;
  s.family = "test";
  s.seed = 3;
  s.size_x_m = s.size_y_m = 20.0;
  s.flight_volume = {Vec2d(-10, -10), Vec2d(10, 10), 1.0, 20.0};
  AddGroundRect(&s.mesh, -10, -10, 10, 10, 0.0, Paint{LabelOf(SurfaceClass::kGrass), kNoInstance, {1, 2, 3}});
  const int cat = *CategoryFromName("bench");
  SceneObject o;
  o.instance_id = s.NewInstance(LabelOfCategory(cat));
  o.category = cat;
  o.colour = "red";
  o.p_W = Vec3d(1, 2, 0);
  o.size_m = Vec3d(2, 1, 1);
  o.surface = SurfaceClass::kGrass;
  AddBox(&s.mesh, o.p_W, 0.0, o.size_m, Paint{LabelOfCategory(cat), o.instance_id, {200, 0, 0}});
  s.objects.push_back(o);
  return s;
}

TEST(SceneTest, ValidSceneValidates) { EXPECT_TRUE(SmallScene().Validate().ok()) << SmallScene().Validate().ToString(); }

TEST(SceneTest, HashIsStableAndSensitiveToEveryPart) {
  const Scene dut = SmallScene();
  EXPECT_EQ(dut.Hash(), SmallScene().Hash());
  Scene moved = SmallScene();
  moved.mesh.vertices[0].x() += 1e-3f;
  EXPECT_NE(moved.Hash(), dut.Hash());
  Scene recoloured = SmallScene();
  recoloured.objects[0].colour = "blue";
  EXPECT_NE(recoloured.Hash(), dut.Hash());
  Scene relabelled = SmallScene();
  relabelled.mesh.labels[0] = LabelOf(SurfaceClass::kRoad);
  EXPECT_NE(relabelled.Hash(), dut.Hash());
  Scene reseeded = SmallScene();
  reseeded.seed = 4;
  EXPECT_NE(reseeded.Hash(), dut.Hash());
  EXPECT_EQ(HashToHex(0x1234).size(), 16u);
}

TEST(SceneTest, ValidateNamesTheFirstProblem) {
  Scene bad_index = SmallScene();
  bad_index.mesh.triangles[0][1] = 999;
  EXPECT_NE(bad_index.Validate().message().find("vertex 999"), std::string::npos) << bad_index.Validate().message();
  Scene bad_label = SmallScene();
  bad_label.mesh.labels[1] = 50;
  EXPECT_NE(bad_label.Validate().message().find("unknown label 50"), std::string::npos);
  Scene dup = SmallScene();
  dup.objects.push_back(dup.objects[0]);
  EXPECT_NE(dup.Validate().message().find("used by two objects"), std::string::npos);
  Scene colour = SmallScene();
  colour.objects[0].colour = "mauve";
  EXPECT_NE(colour.Validate().message().find("mauve"), std::string::npos);
  Scene sizes = SmallScene();
  sizes.mesh.colours.pop_back();
  EXPECT_FALSE(sizes.Validate().ok());
}

TEST(SceneTest, YawedObjectBoundsCoverTheRotatedFootprint) {
  SceneObject o;
  o.p_W = Vec3d(0, 0, 1);
  o.size_m = Vec3d(4, 2, 1);
  o.yaw_rad = 0.5 * kPi;
  const Aabb b = o.Bounds();
  EXPECT_NEAR(b.min.x(), -1.0, 1e-9);
  EXPECT_NEAR(b.max.y(), 2.0, 1e-9);
  EXPECT_NEAR(b.min.z(), 1.0, 1e-9);
  EXPECT_NEAR(b.max.z(), 2.0, 1e-9);
  EXPECT_NEAR(o.Center().z(), 1.5, 1e-9);
}

TEST(SceneTest, CountsAndDescriptions) {
  Scene dut = SmallScene();
  dut.NewInstance(LabelOf(SurfaceClass::kTree));
  dut.NewInstance(LabelOf(SurfaceClass::kTree));
  EXPECT_EQ(dut.CountInstances(LabelOf(SurfaceClass::kTree)), 2);
  EXPECT_EQ(dut.CountPerCategory()[static_cast<std::size_t>(*CategoryFromName("bench"))], 1);
  EXPECT_EQ(dut.objects[0].Describe(), "red bench on grass");
  EXPECT_EQ(dut.FindObject(dut.objects[0].instance_id), &dut.objects[0]);
  EXPECT_EQ(dut.FindObject(12345), nullptr);
}

}  // namespace
}  // namespace airhunt::world
