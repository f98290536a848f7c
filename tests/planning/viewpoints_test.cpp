#include "airhunt/planning/viewpoints.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "airhunt/core/rng.hpp"
#include "exploration_scene.hpp"

namespace airhunt::planning {
namespace {

using testing::MakeSlab;
using testing::Scene;

// A cluster made by hand from the frontier shell of an unknown pocket at c (edge `size_m`).
FrontierCluster ShellCluster(Scene& s, const Vec3d& c, double size_m, float value) {
  s.AddPocket(c, size_m);
  s.UpdateFrontiers();
  FrontierCluster out;
  out.id = 1;
  Vec3d sum = Vec3d::Zero();
  for (const map::VoxelKey& k : s.frontiers->Frontiers()) {
    out.cells.push_back(k);
    out.cell_values.push_back(value);
    sum += s.occupancy->geometry().Center(k);
  }
  out.centroid_W = sum / static_cast<double>(out.cells.size());
  out.mean_value = value;
  return out;
}

ViewpointOptions SlabOptions(const Scene& s) {
  ViewpointOptions o;
  o.flight_volume_min_m = {s.slab_W.min.x(), s.slab_W.min.y(), s.slab_W.min.z() + 0.5};
  o.flight_volume_max_m = {s.slab_W.max.x(), s.slab_W.max.y(), s.slab_W.max.z() - 0.5};
  return o;
}

TEST(ViewpointOptions, ValidateQuotesBadValues) {
  EXPECT_EQ(ViewpointOptions{}.Validate(), "");
  ViewpointOptions o;
  o.ring_radii_m = {3.0, -1.0};
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("radius -1"));
  o = ViewpointOptions{};
  o.hfov_rad = 4.0;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("hfov_rad = 4"));
  o = ViewpointOptions{};
  o.flight_volume_max_m = {1, 2};
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("need 3 values"));
}

// The angle form FovTest must reproduce exactly.
bool InsideByAngles(const Vec3d& d, double yaw_rad, double half_h, double half_v) {
  const double horizontal = std::hypot(d.x(), d.y());
  return !(AngleDistance(std::atan2(d.y(), d.x()), yaw_rad) > half_h) &&
         !(std::abs(std::atan2(d.z(), horizontal)) > half_v);
}

TEST(FovTest, AgreesWithTheAngleFormAlsoOnTheBoundary) {
  Rng rng(3);
  const double half_h = kPi / 4.0;
  const double half_v = kPi / 6.0;
  const FovTest fov(half_h, half_v);
  int inside = 0;
  int near_boundary = 0;
  for (int i = 0; i < 200000; ++i) {
    const double yaw = rng.Uniform(-kPi, kPi);
    const Vec2d heading(std::cos(yaw), std::sin(yaw));
    Vec3d d;
    if (i % 2 == 0) {
      d = Vec3d(rng.Uniform(-10, 10), rng.Uniform(-10, 10), rng.Uniform(-10, 10));
    } else {
      // On or within a few ulps of a boundary: azimuth yaw +- half_h, or elevation +- half_v.
      const double jitter = rng.Uniform(-4e-16, 4e-16) * (1 + i % 3);
      const double az = yaw + (i % 4 == 1 ? (rng.Uniform01() < 0.5 ? half_h : -half_h) + jitter : rng.Uniform(-1, 1));
      const double el = i % 4 == 3 ? (rng.Uniform01() < 0.5 ? half_v : -half_v) + jitter : rng.Uniform(-0.5, 0.5);
      const double r = rng.Uniform(0.5, 10);
      d = Vec3d(r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az), r * std::sin(el));
      ++near_boundary;
    }
    const bool expected = InsideByAngles(d, yaw, half_h, half_v);
    ASSERT_EQ(fov.Inside(d, std::hypot(d.x(), d.y()), yaw, heading), expected)
        << "d = " << d.transpose() << ", yaw = " << yaw;
    inside += expected ? 1 : 0;
  }
  EXPECT_GT(inside, 20000);  // both answers occur often
  EXPECT_LT(inside, 180000);
  EXPECT_EQ(near_boundary, 100000);
  // Straight up or down: no azimuth (atan2(0, 0) = 0), outside the vertical field of view.
  EXPECT_FALSE(fov.Inside(Vec3d(0, 0, 1), 0.0, 0.0, Vec2d(1, 0)));
}

TEST(GenerateViewpoints, SafeFacingTheClusterBestFirst) {
  auto s = MakeSlab(Vec3d(-12, -12, 0), Vec3d(12, 12, 8));
  FrontierCluster c = ShellCluster(s, Vec3d(0, 0, 4), 2.0, 0.5f);
  const ViewpointOptions o = SlabOptions(s);
  GenerateViewpoints(*s.occupancy, o, &c);
  ASSERT_FALSE(c.dormant);
  ASSERT_FALSE(c.viewpoints.empty());
  EXPECT_LE(static_cast<int>(c.viewpoints.size()), o.max_viewpoints);
  EXPECT_FALSE(c.viewpoints_stale);
  EXPECT_EQ(c.viewpoint_version, 1u);
  for (std::size_t i = 0; i < c.viewpoints.size(); ++i) {
    const Viewpoint& vp = c.viewpoints[i];
    EXPECT_TRUE(s.occupancy->IsSafe(vp.pose_W.p_W, o.drone_radius_m));
    EXPECT_EQ(s.occupancy->State(vp.pose_W.p_W), map::VoxelState::kFree);
    const Vec3d to_c = c.centroid_W - vp.pose_W.p_W;
    EXPECT_NEAR(AngleDistance(vp.pose_W.yaw_rad, std::atan2(to_c.y(), to_c.x())), 0.0, 1e-9);
    EXPECT_GT(vp.gain, 0.0);
    EXPECT_FALSE(vp.visible_cells.empty());
    if (i > 0) {
      EXPECT_LE(vp.gain, c.viewpoints[i - 1].gain);
    }
    EXPECT_GE(vp.gain, o.min_gain_fraction * c.viewpoints.front().gain);
  }
}

TEST(GenerateViewpoints, OccludedSideIsNotChosen) {
  auto s = MakeSlab(Vec3d(-12, -12, 0), Vec3d(12, 12, 8));
  FrontierCluster c = ShellCluster(s, Vec3d(0, 0, 4), 2.0, 0.5f);
  // A full-height wall at x = -2 hides the cluster from every ring position on the -x side.
  s.SetBox(Vec3d(-2.2, -12, 0), Vec3d(-1.8, 12, 8), map::VoxelState::kOccupied);
  ViewpointOptions o = SlabOptions(s);
  o.max_viewpoints = 100;
  o.min_gain_fraction = 0.0;
  GenerateViewpoints(*s.occupancy, o, &c);
  ASSERT_FALSE(c.viewpoints.empty());
  for (const Viewpoint& vp : c.viewpoints) EXPECT_GT(vp.pose_W.p_W.x(), -2.0);
}

TEST(GenerateViewpoints, GainWeighsSemanticValues) {
  auto s = MakeSlab(Vec3d(-12, -12, 0), Vec3d(12, 12, 8));
  FrontierCluster c = ShellCluster(s, Vec3d(0, 0, 4), 2.0, 0.1f);
  // The +x half of the shell is valuable: the prime viewpoint must look at it from the +x side.
  for (std::size_t i = 0; i < c.cells.size(); ++i) {
    if (s.occupancy->geometry().Center(c.cells[i]).x() > 0.0) c.cell_values[i] = 0.9f;
  }
  ViewpointOptions o = SlabOptions(s);
  GenerateViewpoints(*s.occupancy, o, &c);
  ASSERT_FALSE(c.viewpoints.empty());
  EXPECT_GT(c.viewpoints.front().pose_W.p_W.x(), 0.5);

  // Values flip: a refresh re-ranks without ray casts and bumps the version (new prime).
  for (std::size_t i = 0; i < c.cells.size(); ++i) {
    c.cell_values[i] = s.occupancy->geometry().Center(c.cells[i]).x() > 0.0 ? 0.1f : 0.9f;
  }
  o.max_viewpoints = 100;
  o.min_gain_fraction = 0.0;
  GenerateViewpoints(*s.occupancy, o, &c);  // keep every candidate so both sides are present
  for (std::size_t i = 0; i < c.cells.size(); ++i) {
    c.cell_values[i] = s.occupancy->geometry().Center(c.cells[i]).x() > 0.0 ? 0.9f : 0.1f;
  }
  const std::uint64_t version = c.viewpoint_version;
  RefreshViewpointGains(&c, o);
  EXPECT_GT(c.viewpoints.front().pose_W.p_W.x(), 0.5);
  EXPECT_EQ(c.viewpoint_version, version + 1);
  for (std::size_t i = 1; i < c.viewpoints.size(); ++i) EXPECT_LE(c.viewpoints[i].gain, c.viewpoints[i - 1].gain);
}

TEST(GenerateViewpoints, NoSafeCandidateMakesTheClusterDormant) {
  auto s = MakeSlab(Vec3d(-12, -12, 0), Vec3d(12, 12, 8));
  FrontierCluster c = ShellCluster(s, Vec3d(0, 0, 4), 2.0, 0.5f);
  ViewpointOptions o = SlabOptions(s);
  // A flight volume that holds no ring position.
  o.flight_volume_min_m = {-1, -1, 0.5};
  o.flight_volume_max_m = {1, 1, 7.5};
  GenerateViewpoints(*s.occupancy, o, &c);
  EXPECT_TRUE(c.dormant);
  EXPECT_TRUE(c.viewpoints.empty());
  EXPECT_FALSE(c.cells.empty());  // kept, not lost
}

TEST(IsSafeViewpoint, RejectsUnknownOccupiedAndOutside) {
  auto s = MakeSlab(Vec3d(-5, -5, 0), Vec3d(5, 5, 5));
  s.SetBox(Vec3d(2, 2, 2), Vec3d(2.4, 2.4, 2.4), map::VoxelState::kOccupied);
  const Aabb vol(Vec3d(-5, -5, 0), Vec3d(5, 5, 5));
  EXPECT_TRUE(IsSafeViewpoint(*s.occupancy, Vec3d(0, 0, 2), vol, 0.3));
  EXPECT_FALSE(IsSafeViewpoint(*s.occupancy, Vec3d(2.25, 2.25, 2.25), vol, 0.3));  // occupied
  EXPECT_FALSE(IsSafeViewpoint(*s.occupancy, Vec3d(2.25, 2.25, 2.75), vol, 0.3));  // within radius
  EXPECT_FALSE(IsSafeViewpoint(*s.occupancy, Vec3d(0, 0, 7), vol, 0.3));           // outside
  EXPECT_FALSE(IsSafeViewpoint(*s.occupancy, Vec3d(0, 0, 6), Aabb(Vec3d(-9, -9, -9), Vec3d(9, 9, 9)), 0.3));  // unknown
}

}  // namespace
}  // namespace airhunt::planning
