// RasterizeWorld (world_raster.hpp): heights and semantic colours of a tiny hand-made scene.
#include "airhunt/replay/world_raster.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "airhunt/world/mesh_builder.hpp"
#include "airhunt/world/top_down.hpp"

namespace airhunt::replay {
namespace {

// A 20 m x 20 m ground quad at z = 0 (grass) with a 4 m high roof quad over x, y in [2, 6].
world::Scene TinyScene() {
  world::Scene s;
  s.family = "external";
  s.size_x_m = 20;
  s.size_y_m = 20;
  s.flight_volume = {Vec2d(-10, -10), Vec2d(10, 10), 1, 30};
  s.instance_labels = {0};
  auto quad = [&](float x0, float y0, float x1, float y1, float z, world::Label label, std::uint32_t inst) {
    const auto base = static_cast<std::uint32_t>(s.mesh.vertices.size());
    s.mesh.vertices.push_back(Vec3f(x0, y0, z));
    s.mesh.vertices.push_back(Vec3f(x1, y0, z));
    s.mesh.vertices.push_back(Vec3f(x1, y1, z));
    s.mesh.vertices.push_back(Vec3f(x0, y1, z));
    s.mesh.AddTriangle(base, base + 1, base + 2, label, inst, {1, 2, 3});
    s.mesh.AddTriangle(base, base + 2, base + 3, label, inst, {1, 2, 3});
  };
  quad(-10, -10, 10, 10, 0.0f, world::LabelOf(world::SurfaceClass::kGrass), 0);
  const std::uint32_t b = s.NewInstance(world::LabelOf(world::SurfaceClass::kBuilding));
  quad(2, 2, 6, 6, 4.0f, world::LabelOf(world::SurfaceClass::kBuilding), b);
  return s;
}

TEST(WorldRasterOptions, ValidateQuotesTheBadValue) {
  WorldRasterOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.cell_m = 0.0;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("cell_m = 0"));
}

TEST(RasterizeWorld, HeightsAndColoursOfTheHighestSurface) {
  const world::Scene scene = TinyScene();
  auto caster = world::RayCaster::Create(scene);
  ASSERT_TRUE(caster.ok()) << caster.status().ToString();
  WorldRasterOptions o;
  o.cell_m = 2.0;
  auto r = RasterizeWorld(scene, **caster, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->nx, 10);
  EXPECT_EQ(r->ny, 10);
  EXPECT_EQ(r->min_xy, Vec2d(-10, -10));
  // Cell (6, 6) has its centre at (3, 3): on the roof. Cell (0, 0) at (-9, -9): on the grass.
  EXPECT_NEAR(r->height_m[r->Index(6, 6)], 4.0, 1e-4);
  EXPECT_NEAR(r->height_m[r->Index(0, 0)], 0.0, 1e-4);
  const world::Rgb roof = world::SemanticColour(world::LabelOf(world::SurfaceClass::kBuilding));
  const world::Rgb grass = world::SemanticColour(world::LabelOf(world::SurfaceClass::kGrass));
  EXPECT_EQ(r->rgb[3 * r->Index(6, 6)], roof[0]);
  EXPECT_EQ(r->rgb[3 * r->Index(0, 0) + 1], grass[1]);
  const auto j = WorldRasterToJson(*r, scene);
  EXPECT_EQ(j["height_dm"][r->Index(6, 6)], 40);
  EXPECT_EQ(j["nx"], 10);
}

TEST(RasterizeWorld, TooManyCellsIsAnError) {
  const world::Scene scene = TinyScene();
  auto caster = world::RayCaster::Create(scene);
  ASSERT_TRUE(caster.ok());
  WorldRasterOptions o;
  o.cell_m = 0.25;
  o.max_cells = 100;
  auto r = RasterizeWorld(scene, **caster, o);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), ::testing::HasSubstr("max_cells = 100"));
}

}  // namespace
}  // namespace airhunt::replay
