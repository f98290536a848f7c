#include "airhunt/world/top_down.hpp"

#include <gtest/gtest.h>

#include "airhunt/world/mesh_builder.hpp"

namespace airhunt::world {
namespace {

TEST(TopDownTest, ShowsGroundRoofAndMarkedObjects) {
  Scene s;
  s.size_x_m = s.size_y_m = 40.0;
  s.flight_volume = {Vec2d(-20, -20), Vec2d(20, 20), 1.0, 30.0};
  AddGroundRect(&s.mesh, -20, -20, 20, 20, 0.0, Paint{LabelOf(SurfaceClass::kWater), kNoInstance, {0, 0, 200}});
  const auto b = s.NewInstance(LabelOf(SurfaceClass::kBuilding));
  AddBoxWithTop(&s.mesh, Vec3d(10, 10, 0), 0.0, Vec3d(6, 6, 10), Paint{LabelOf(SurfaceClass::kBuilding), b, {}},
                Paint{LabelOf(SurfaceClass::kRoof), b, {}});
  SceneObject boat;
  boat.category = *CategoryFromName("boat");
  boat.instance_id = s.NewInstance(LabelOfCategory(boat.category));
  boat.colour = "red";
  boat.p_W = Vec3d(-10, -10, 0);
  boat.size_m = Vec3d(6, 2, 1.5);
  boat.surface = SurfaceClass::kWater;
  s.objects.push_back(boat);
  auto caster = RayCaster::Create(s);
  ASSERT_TRUE(caster.ok());
  TopDownOptions o;
  o.metres_per_pixel = 0.5;
  auto img = RenderTopDown(s, **caster, o);
  ASSERT_TRUE(img.ok()) << img.status().ToString();
  EXPECT_EQ(img->width, 80);
  EXPECT_EQ(img->height, 80);
  auto at = [&](double x, double y) {
    const int px = static_cast<int>((x + 20) / 0.5), py = static_cast<int>((20 - y) / 0.5);
    const auto* p = &img->pixels[(static_cast<std::size_t>(py) * img->width + px) * 3];
    return Rgb{p[0], p[1], p[2]};
  };
  // Open water shows the water colour (scaled by the height lift at z = 0).
  const Rgb water = at(5, -15);
  EXPECT_GT(water[2], water[0]);
  // The roof is drawn in the roof's class colour, brighter than at ground level.
  const Rgb roof = at(10, 10);
  EXPECT_GT(roof[0], InfoOf(SurfaceClass::kRoof).rgb[0] * 0.85);
  // The boat is filled with its colour attribute (red).
  const Rgb boat_px = at(-10, -10);
  EXPECT_EQ(boat_px, Colours()[static_cast<std::size_t>(*ColourFromName("red"))].rgb);
}

TEST(TopDownTest, RejectsHugeImages) {
  Scene s;
  s.size_x_m = s.size_y_m = 1000.0;
  s.flight_volume = {Vec2d(-1, -1), Vec2d(1, 1), 0.0, 10.0};
  auto caster = RayCaster::Create(s);
  ASSERT_TRUE(caster.ok());
  TopDownOptions o;
  o.metres_per_pixel = 0.05;
  EXPECT_FALSE(RenderTopDown(s, **caster, o).ok());
  o.metres_per_pixel = 0.0;
  EXPECT_NE(o.Validate().find("metres_per_pixel = 0"), std::string::npos);
}

}  // namespace
}  // namespace airhunt::world
