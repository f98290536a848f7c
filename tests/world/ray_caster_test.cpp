#include "airhunt/world/ray_caster.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "airhunt/core/rng.hpp"
#include "airhunt/world/mesh_builder.hpp"

namespace airhunt::world {
namespace {

// Ground at z = 0 (grass) and a 2 m cube (building, instance 1) whose near face is at x = 9.
Scene BoxScene() {
  Scene s;
  s.family = "test";
  s.size_x_m = s.size_y_m = 100.0;
  s.flight_volume = {Vec2d(-50, -50), Vec2d(50, 50), 1.0, 30.0};
  AddGroundRect(&s.mesh, -50, -50, 50, 50, 0.0, Paint{LabelOf(SurfaceClass::kGrass), kNoInstance, {0, 200, 0}});
  const std::uint32_t id = s.NewInstance(LabelOf(SurfaceClass::kBuilding));
  AddBoxWithTop(&s.mesh, Vec3d(10, 0, 0), 0.0, Vec3d(2, 2, 2), Paint{LabelOf(SurfaceClass::kBuilding), id, {9, 9, 9}},
                Paint{LabelOf(SurfaceClass::kRoof), id, {7, 7, 7}});
  return s;
}

std::unique_ptr<RayCaster> Make(const Scene& s) {
  auto r = RayCaster::Create(s);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return std::move(r).value();
}

TEST(RayCasterTest, HitsTheBoxFaceAtTheKnownDistanceWithItsLabelAndInstance) {
  const auto dut = Make(BoxScene());
  Ray ray;
  ray.origin_W = Vec3f(0, 0, 1);
  ray.direction_W = Vec3f::UnitX();
  const RayHit h = dut->Cast(ray);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance_m, 9.0f, 1e-4f);
  EXPECT_EQ(h.label, LabelOf(SurfaceClass::kBuilding));
  EXPECT_EQ(h.instance, 1u);
  EXPECT_NEAR(h.normal_W.x(), -1.0f, 1e-5f);
  EXPECT_NEAR(h.point_W.x(), 9.0f, 1e-4f);
  EXPECT_EQ(dut->ColourOf(h.triangle), (Rgb{9, 9, 9}));
}

TEST(RayCasterTest, HitsGroundAndRoofFromAbove) {
  const auto dut = Make(BoxScene());
  Ray down;
  down.origin_W = Vec3f(0, 0, 5);
  down.direction_W = -Vec3f::UnitZ();
  RayHit h = dut->Cast(down);
  EXPECT_NEAR(h.distance_m, 5.0f, 1e-4f);
  EXPECT_EQ(h.label, LabelOf(SurfaceClass::kGrass));
  EXPECT_EQ(h.instance, kNoInstance);
  EXPECT_NEAR(h.normal_W.z(), 1.0f, 1e-5f);
  down.origin_W = Vec3f(10, 0.5f, 5);
  h = dut->Cast(down);
  EXPECT_NEAR(h.distance_m, 3.0f, 1e-4f);
  EXPECT_EQ(h.label, LabelOf(SurfaceClass::kRoof));
}

TEST(RayCasterTest, RespectsTheRayInterval) {
  const auto dut = Make(BoxScene());
  Ray ray;
  ray.origin_W = Vec3f(0, 0, 1);
  ray.direction_W = Vec3f::UnitX();
  ray.t_max_m = 8.5f;
  EXPECT_FALSE(dut->Cast(ray).hit);
  EXPECT_FALSE(dut->Occluded(ray));
  ray.t_max_m = 9.5f;
  EXPECT_TRUE(dut->Occluded(ray));
  ray.direction_W = Vec3f::UnitZ();  // up into the empty sky
  ray.t_max_m = 1000.0f;
  EXPECT_FALSE(dut->Cast(ray).hit);
  EXPECT_TRUE(std::isinf(dut->Cast(ray).distance_m));
}

TEST(RayCasterTest, PacketsAgreeWithSingleRays) {
  const auto dut = Make(BoxScene());
  Rng rng(5);
  std::vector<Ray> rays(37);  // not a multiple of 16
  for (Ray& r : rays) {
    r.origin_W = Vec3f(static_cast<float>(rng.Uniform(-2, 2)), static_cast<float>(rng.Uniform(-2, 2)), 1.0f);
    r.direction_W = Vec3f(static_cast<float>(rng.Uniform(-1, 1)), static_cast<float>(rng.Uniform(-1, 1)),
                          static_cast<float>(rng.Uniform(-1, 0.2)))
                        .normalized();
  }
  std::vector<RayHit> hits(rays.size());
  dut->CastMany(rays, hits, false);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const RayHit one = dut->Cast(rays[i]);
    EXPECT_EQ(hits[i].hit, one.hit) << i;
    if (one.hit) {
      EXPECT_NEAR(hits[i].distance_m, one.distance_m, 1e-4f) << i;
      EXPECT_EQ(hits[i].triangle, one.triangle) << i;
    }
  }
  std::vector<RayHit> wrong(3);
  EXPECT_THROW(dut->CastMany(rays, wrong), std::invalid_argument);
}

TEST(RayCasterTest, OccludedManyAgreesWithSingleRays) {
  const auto dut = Make(BoxScene());
  std::vector<Ray> rays(21);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    rays[i].origin_W = Vec3f(0, static_cast<float>(i) * 0.2f - 2.05f, 1.0f);  // never grazing an edge
    rays[i].direction_W = Vec3f::UnitX();
    rays[i].t_max_m = 20.0f;
  }
  std::vector<std::uint8_t> occluded(rays.size(), 7);
  dut->OccludedMany(rays, occluded, true);
  int blocked = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    EXPECT_EQ(occluded[i] != 0, dut->Occluded(rays[i])) << i;
    // The cube spans y in [-1, 1].
    EXPECT_EQ(occluded[i] != 0, std::abs(rays[i].origin_W.y()) <= 1.0f + 1e-5f) << i;
    blocked += occluded[i];
  }
  EXPECT_GT(blocked, 5);
}

TEST(RayCasterTest, ClosestFindsTheNearestSurfaceWithinTheRadius) {
  const auto dut = Make(BoxScene());
  auto c = dut->Closest(Vec3f(8.5f, 0, 1), 1.0f);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->distance_m, 0.5f, 1e-4f);
  EXPECT_EQ(c->instance, 1u);
  EXPECT_NEAR(c->point_W.x(), 9.0f, 1e-4f);
  c = dut->Closest(Vec3f(0, 0, 3), 2.0f);
  EXPECT_FALSE(c.has_value());
  c = dut->Closest(Vec3f(0, 0, 3), 3.5f);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->distance_m, 3.0f, 1e-4f);
  EXPECT_EQ(c->label, LabelOf(SurfaceClass::kGrass));
}

TEST(RayCasterTest, ClosestPointOnTriangleMatchesDenseSampling) {
  const Vec3f a(0, 0, 0), b(2, 0, 0), c(0, 1, 1);
  Rng rng(9);
  for (int k = 0; k < 50; ++k) {
    const Vec3f p(static_cast<float>(rng.Uniform(-2, 4)), static_cast<float>(rng.Uniform(-2, 3)),
                  static_cast<float>(rng.Uniform(-2, 3)));
    const float d = (ClosestPointOnTriangle(p, a, b, c) - p).norm();
    float best = 1e9f;
    for (int i = 0; i <= 100; ++i) {
      for (int j = 0; i + j <= 100; ++j) {
        const Vec3f q = a + (b - a) * (i / 100.0f) + (c - a) * (j / 100.0f);
        best = std::min(best, (q - p).norm());
      }
    }
    EXPECT_LE(d, best + 1e-4f);
    EXPECT_GE(d, best - 0.03f);
  }
}

TEST(RayCasterTest, EmptySceneNeverHits) {
  Scene s;
  s.flight_volume = {Vec2d(-1, -1), Vec2d(1, 1), 0.0, 10.0};
  const auto dut = Make(s);
  Ray r;
  EXPECT_FALSE(dut->Cast(r).hit);
  EXPECT_FALSE(dut->Closest(Vec3f::Zero(), 5.0f).has_value());
  EXPECT_EQ(dut->TriangleCount(), 0u);
}

TEST(RayCasterTest, InvalidMeshIsRejected) {
  Scene s = BoxScene();
  s.mesh.triangles[0][0] = 12345;
  const auto r = RayCaster::Create(s);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace airhunt::world
