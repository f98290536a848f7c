#include "airhunt/map/visibility.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

namespace airhunt::map {
namespace {

OccupancyOptions Res(double r) {
  OccupancyOptions o;
  o.resolution_m = r;
  return o;
}

// Occupied walls at x = 10 (facing -x) and x = -10 (facing +x), 40 m wide and 10 m tall.
std::unique_ptr<OccupancyMap> TwoWalls() {
  auto map = std::make_unique<OccupancyMap>(Res(0.5));
  std::vector<std::pair<VoxelKey, VoxelState>> s;
  for (int z = -10; z < 10; ++z)
    for (int y = -40; y < 40; ++y) {
      s.push_back({VoxelKey{20, y, z}, VoxelState::kOccupied});
      s.push_back({VoxelKey{-21, y, z}, VoxelState::kOccupied});
    }
  map->SetStates(s);
  return map;
}

const PinholeCamera kCamera = PinholeCamera::FromFov(640, 480, kPi / 2, kPi / 3);

TEST(VisibilityOptions, ValidateQuotesBadValues) {
  EXPECT_EQ(VisibilityOptions{}.Validate(), "");
  VisibilityOptions o;
  o.max_range_m = -2;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("max_range_m = -2"));
  const OccupancyMap map(Res(1.0));
  EXPECT_EQ(ComputeVisibility(map, Iso3d::Identity(), kCamera, o).status.code(), StatusCode::kInvalidArgument);
}

TEST(Visibility, SeesTheWallInFrontOnly) {
  const auto owned = TwoWalls();
  const OccupancyMap& map = *owned;
  const auto r = ComputeVisibility(map, CameraPoseLookingAlong(Vec3d(0.1, 0.1, 0.1), 0.0), kCamera, VisibilityOptions{});
  ASSERT_TRUE(r.status.ok());
  EXPECT_EQ(r.rays_cast, 64 * 43);
  EXPECT_GT(r.set.size(), 100u);
  for (const std::uint64_t k : r.set.keys) EXPECT_EQ(UnpackIndex(k).x, 20);
  EXPECT_TRUE(std::is_sorted(r.set.keys.begin(), r.set.keys.end()));
  EXPECT_EQ(std::adjacent_find(r.set.keys.begin(), r.set.keys.end()), r.set.keys.end());
}

TEST(Visibility, OverlapOfIdenticalFramesIsOneAndOfDisjointFramesZero) {
  const auto owned = TwoWalls();
  const OccupancyMap& map = *owned;
  const VisibilityOptions o;
  const auto front = ComputeVisibility(map, CameraPoseLookingAlong(Vec3d(0.1, 0.1, 0.1), 0.0), kCamera, o).set;
  const auto front_again = ComputeVisibility(map, CameraPoseLookingAlong(Vec3d(0.1, 0.1, 0.1), 0.0), kCamera, o).set;
  const auto back = ComputeVisibility(map, CameraPoseLookingAlong(Vec3d(0.1, 0.1, 0.1), kPi), kCamera, o).set;
  ASSERT_FALSE(back.empty());
  EXPECT_DOUBLE_EQ(OverlapRatio(front, front_again), 1.0);
  EXPECT_DOUBLE_EQ(OverlapRatio(front, back), 0.0);
  // Turning by 30 deg keeps part of the view (yaw -15..45 of its -15..60 deg on the wall).
  const auto turned = ComputeVisibility(map, CameraPoseLookingAlong(Vec3d(0.1, 0.1, 0.1), kPi / 6), kCamera, o).set;
  const double partial = OverlapRatio(turned, front);
  EXPECT_GT(partial, 0.1);
  EXPECT_LT(partial, 0.95);
}

TEST(Visibility, OverlapIsNormalisedByTheCurrentFrame) {
  VisibilitySet a;
  a.keys = {1, 2, 3, 4};
  VisibilitySet b;
  b.keys = {3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_EQ(IntersectionSize(a, b), 2u);
  EXPECT_DOUBLE_EQ(OverlapRatio(a, b), 0.5);   // 2 / |a|
  EXPECT_DOUBLE_EQ(OverlapRatio(b, a), 0.25);  // 2 / |b|
  EXPECT_DOUBLE_EQ(OverlapRatio(VisibilitySet{}, b), 1.0);
  EXPECT_DOUBLE_EQ(OverlapRatio(a, VisibilitySet{}), 0.0);
}

TEST(Visibility, FromPointsDeduplicatesVoxels) {
  const VoxelGeometry g(0.5);
  const VisibilitySet s = VisibilityFromPoints(
      g, {Vec3f(0.1f, 0.1f, 0.1f), Vec3f(0.2f, 0.2f, 0.2f), Vec3f(-0.1f, 0.1f, 0.1f), Vec3f(std::nanf(""), 0, 0)});
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.keys[0], PackIndex(VoxelKey{-1, 0, 0}));
  EXPECT_EQ(s.keys[1], PackIndex(VoxelKey{0, 0, 0}));
}

}  // namespace
}  // namespace airhunt::map
