#include "airhunt/world/mesh_builder.hpp"

#include <gtest/gtest.h>

namespace airhunt::world {
namespace {

Aabb BoundsOf(const Mesh& m) {
  Aabb b;
  for (const Vec3f& v : m.vertices) b.Extend(v.cast<double>());
  return b;
}

// Sum of signed tetrahedron volumes: positive for a closed mesh with outward winding.
double SignedVolume(const Mesh& m) {
  double vol = 0.0;
  for (const Triangle& t : m.triangles) {
    const Vec3d a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(), c = m.vertices[t[2]].cast<double>();
    vol += a.dot(b.cross(c)) / 6.0;
  }
  return vol;
}

TEST(MeshBuilderTest, ClosedBoxHasOutwardWindingAndItsVolume) {
  Mesh m;
  AddBox(&m, Vec3d(1, 2, 3), 0.3, Vec3d(2, 3, 4), Paint{}, /*with_bottom=*/true);
  EXPECT_EQ(m.TriangleCount(), 12u);
  EXPECT_NEAR(SignedVolume(m), 24.0, 1e-4);
}

TEST(MeshBuilderTest, OpenBoxOmitsTheBottom) {
  Mesh m;
  AddBox(&m, Vec3d::Zero(), 0.0, Vec3d(1, 1, 1), Paint{});
  EXPECT_EQ(m.TriangleCount(), 10u);
  const Aabb b = BoundsOf(m);
  EXPECT_NEAR(b.min.z(), 0.0, 1e-6);
  EXPECT_NEAR(b.max.z(), 1.0, 1e-6);
}

TEST(MeshBuilderTest, BoxWithTopPaintsOnlyTheTopDifferently) {
  Mesh m;
  AddBoxWithTop(&m, Vec3d::Zero(), 0.0, Vec3d(1, 1, 1), Paint{LabelOf(SurfaceClass::kBuilding), 1, {}},
                Paint{LabelOf(SurfaceClass::kRoof), 1, {}});
  int roofs = 0;
  for (Label l : m.labels) roofs += l == LabelOf(SurfaceClass::kRoof) ? 1 : 0;
  EXPECT_EQ(roofs, 2);
}

TEST(MeshBuilderTest, PrismAndPyramidHaveTheirExtents) {
  Mesh m;
  AddPrism(&m, Vec3d(5, 0, 0), 0.1, 6.0, 6, Paint{});
  const Aabb b = BoundsOf(m);
  EXPECT_NEAR(b.max.x(), 5.1, 1e-5);
  EXPECT_NEAR(b.max.z(), 6.0, 1e-5);
  EXPECT_EQ(m.TriangleCount(), 6u * 2u + 4u);
  Mesh p;
  AddPyramid(&p, Vec3d::Zero(), 1.0, 2.0, 4, Paint{}, /*with_base=*/false);
  EXPECT_EQ(p.TriangleCount(), 4u);
  EXPECT_NEAR(BoundsOf(p).max.z(), 2.0, 1e-6);
}

TEST(MeshBuilderTest, TentHasTwoSlopesAndTwoGables) {
  Mesh m;
  AddTentPrism(&m, Vec3d::Zero(), 0.0, Vec3d(3, 2, 1.5), Paint{});
  EXPECT_EQ(m.TriangleCount(), 6u);
  EXPECT_NEAR(BoundsOf(m).max.z(), 1.5, 1e-6);
}

}  // namespace
}  // namespace airhunt::world
