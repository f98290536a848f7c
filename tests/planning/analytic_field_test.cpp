#include "airhunt/planning/analytic_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace airhunt::planning {
namespace {

void ExpectGradientMatchesFiniteDifference(const DistanceField& f, const Vec3d& p) {
  Vec3d g;
  (void)f.Distance(p, &g);
  const double h = 1e-6;
  Vec3d fd;
  for (int i = 0; i < 3; ++i) {
    Vec3d e = Vec3d::Zero();
    e[i] = h;
    fd[i] = (f.Distance(p + e, nullptr) - f.Distance(p - e, nullptr)) / (2 * h);
  }
  EXPECT_LT((fd - g).norm(), 1e-5) << "at " << p.transpose();
}

TEST(AnalyticDistanceFieldTest, SolidsGiveHandComputedDistances) {
  AnalyticDistanceField dut;
  EXPECT_TRUE(std::isinf(dut.Distance(Vec3d::Zero(), nullptr)));
  dut.AddSphere(Vec3d(0, 0, 5), 1.0);
  EXPECT_NEAR(dut.Distance(Vec3d(0, 3, 5), nullptr), 2.0, 1e-12);
  EXPECT_NEAR(dut.Distance(Vec3d(0, 0.5, 5), nullptr), -0.5, 1e-12);

  AnalyticDistanceField pole;
  pole.AddCylinder(Vec2d(2, 0), 0.0, 4.0, 0.1);
  EXPECT_NEAR(pole.Distance(Vec3d(2, 1, 2), nullptr), 0.9, 1e-12);   // beside
  EXPECT_NEAR(pole.Distance(Vec3d(2, 0, 6), nullptr), 2.0, 1e-12);   // above the cap
  EXPECT_NEAR(pole.Distance(Vec3d(2, 3.1, 7), nullptr), std::hypot(3.0, 3.0), 1e-12);  // rim corner

  AnalyticDistanceField box;
  box.AddBox(Aabb(Vec3d(0, 0, 0), Vec3d(2, 2, 2)));
  EXPECT_NEAR(box.Distance(Vec3d(3, 1, 1), nullptr), 1.0, 1e-12);
  EXPECT_NEAR(box.Distance(Vec3d(3, 3, 1), nullptr), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(box.Distance(Vec3d(1.5, 1, 1), nullptr), -0.5, 1e-12);

  AnalyticDistanceField ground;
  ground.SetGround(0.5);
  Vec3d g;
  EXPECT_NEAR(ground.Distance(Vec3d(7, 7, 2), &g), 1.5, 1e-12);
  EXPECT_EQ(g, Vec3d::UnitZ());
}

TEST(AnalyticDistanceFieldTest, GradientsMatchFiniteDifferences) {
  AnalyticDistanceField dut;
  dut.AddSphere(Vec3d(0, 0, 5), 1.0);
  dut.AddCylinder(Vec2d(4, 0), 0.0, 3.0, 0.3);
  dut.AddBox(Aabb(Vec3d(-4, -1, 0), Vec3d(-2, 1, 2)));
  for (const Vec3d& p : {Vec3d(0.3, 1.7, 5.4), Vec3d(4.5, 0.4, 1.0), Vec3d(4.2, 0.1, 3.6), Vec3d(-1.2, 0.3, 1.1),
                         Vec3d(-1.5, 1.6, 2.5), Vec3d(-3.0, 0.2, 1.9)}) {
    ExpectGradientMatchesFiniteDifference(dut, p);
  }
}

TEST(AnalyticDistanceFieldTest, RejectsDegenerateSolids) {
  AnalyticDistanceField dut;
  EXPECT_THROW(dut.AddSphere(Vec3d::Zero(), 0.0), std::invalid_argument);
  EXPECT_THROW(dut.AddCylinder(Vec2d::Zero(), 2.0, 1.0, 0.2), std::invalid_argument);
  EXPECT_THROW(dut.AddBox(Aabb()), std::invalid_argument);
}

TEST(VoxelGridOccupancyTest, FreeVoxelsKeepTheSafetyRadius) {
  AnalyticDistanceField field;
  field.AddCylinder(Vec2d(0, 0), -1.0, 10.0, 0.15);
  const Aabb bounds(Vec3d(-3, -3, 0), Vec3d(3, 3, 3));
  const VoxelGridOccupancy dut(field, bounds, 0.25, 0.5);
  int free = 0;
  for (double x = -2.95; x < 3; x += 0.1) {
    for (double y = -2.95; y < 3; y += 0.1) {
      const Vec3d p(x, y, 1.3);
      if (dut.IsFree(p)) {
        ++free;
        EXPECT_GT(field.Distance(p, nullptr), 0.5) << p.transpose();
      }
      EXPECT_TRUE(dut.IsKnown(p));
    }
  }
  EXPECT_GT(free, 3000);  // most of the 60 x 60 slice is far from the pole
  EXPECT_FALSE(dut.IsFree(Vec3d(5, 0, 1)));   // outside the bounds
  EXPECT_FALSE(dut.IsKnown(Vec3d(5, 0, 1)));
}

TEST(VoxelGridOccupancyTest, VoxelsOutsideTheKnownRegionAreUnknown) {
  AnalyticDistanceField field;
  const VoxelGridOccupancy dut(field, Aabb(Vec3d(0, 0, 0), Vec3d(4, 4, 4)), 0.5, 0.2,
                               Aabb(Vec3d(0, 0, 0), Vec3d(2, 4, 4)));
  EXPECT_TRUE(dut.IsKnown(Vec3d(1, 1, 1)));
  EXPECT_TRUE(dut.IsFree(Vec3d(1, 1, 1)));
  EXPECT_FALSE(dut.IsKnown(Vec3d(3, 1, 1)));
  EXPECT_FALSE(dut.IsFree(Vec3d(3, 1, 1)));
}

TEST(FieldOccupancyTest, FreeMeansBeyondTheRadius) {
  AnalyticDistanceField field;
  field.AddSphere(Vec3d::Zero(), 1.0);
  FieldOccupancy dut(field, Aabb(Vec3d::Constant(-5), Vec3d::Constant(5)), 0.5);
  EXPECT_FALSE(dut.IsFree(Vec3d(1.4, 0, 0)));
  EXPECT_TRUE(dut.IsFree(Vec3d(1.6, 0, 0)));
  dut.SetKnownRegion(Aabb(Vec3d::Constant(-5), Vec3d(0, 5, 5)));
  EXPECT_FALSE(dut.IsKnown(Vec3d(1.6, 0, 0)));
  EXPECT_FALSE(dut.IsFree(Vec3d(1.6, 0, 0)));
}

TEST(ClutterFieldTest, KeepsStartAndGoalClearAndIsDeterministic) {
  ClutterFieldOptions o;
  o.keep_clear_points_xyz = {0, 0, 1.5, 10, 0, 1.5};
  Rng a(42);
  Rng b(42);
  const AnalyticDistanceField f1 = MakeClutterField(o, &a);
  const AnalyticDistanceField f2 = MakeClutterField(o, &b);
  EXPECT_GT(f1.NumSolids(), 15);
  EXPECT_GE(f1.Distance(Vec3d(0, 0, 1.5), nullptr), 1.5 - 1e-9);  // ground is 1.5 below
  EXPECT_GE(f1.Distance(Vec3d(10, 0, 1.5), nullptr), 1.5 - 1e-9);
  EXPECT_EQ(f1.Distance(Vec3d(5, 1, 2), nullptr), f2.Distance(Vec3d(5, 1, 2), nullptr));
  o.keep_clear_points_xyz = {1, 2};
  EXPECT_NE(o.Validate().find("triples"), std::string::npos);
  EXPECT_THROW((void)MakeClutterField(o, &a), std::invalid_argument);
}

}  // namespace
}  // namespace airhunt::planning
