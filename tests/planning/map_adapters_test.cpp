#include "airhunt/planning/map_adapters.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <utility>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/planning/path_search.hpp"

namespace airhunt::planning {
namespace {

// A 20 x 20 x 6 m box of known free space, with a known wall at x in [9.6, 10.4) spanning
// y in [0, 14), so that a path from (5, 5) to (15, 5) must go round its end at y = 14.
std::vector<std::pair<map::VoxelKey, map::VoxelState>> WallWorld(const map::OccupancyMap& m) {
  std::vector<std::pair<map::VoxelKey, map::VoxelState>> states;
  const double r = m.resolution_m();
  for (double x = 0.5 * r; x < 20.0; x += r) {
    for (double y = 0.5 * r; y < 20.0; y += r) {
      for (double z = 0.5 * r; z < 6.0; z += r) {
        const bool wall = x >= 9.6 && x < 10.4 && y < 14.0;
        states.emplace_back(m.geometry().KeyOf(Vec3d(x, y, z)),
                            wall ? map::VoxelState::kOccupied : map::VoxelState::kFree);
      }
    }
  }
  return states;
}

class MapAdaptersTest : public ::testing::Test {
 protected:
  MapAdaptersTest() : map_(map::OccupancyOptions{}) { map_.SetStates(WallWorld(map_)); }
  map::OccupancyMap map_;
  const Aabb bounds_{Vec3d(0, 0, 0), Vec3d(20, 20, 6)};
};

TEST_F(MapAdaptersTest, FreeMeansObservedFreeAndClearOfTheInflatedWall) {
  const OccupancyMapView dut(map_, 0.5, bounds_);
  EXPECT_TRUE(dut.IsFree(Vec3d(5, 5, 3)));
  EXPECT_TRUE(dut.IsKnown(Vec3d(5, 5, 3)));
  EXPECT_FALSE(dut.IsFree(Vec3d(10, 5, 3)));        // inside the wall
  EXPECT_FALSE(dut.IsFree(Vec3d(9.3, 5, 3)));       // 0.3 m from it: within the drone radius
  EXPECT_TRUE(dut.IsFree(Vec3d(8.6, 5, 3)));        // 1 m from it
  EXPECT_FALSE(dut.IsFree(Vec3d(25, 5, 3)));        // outside the bounds
  EXPECT_FALSE(dut.IsKnown(Vec3d(-5, -5, 3)));      // never observed, nothing near
  EXPECT_EQ(dut.Bounds().max, bounds_.max);
}

TEST_F(MapAdaptersTest, UnknownNextToAnObstacleCountsAsKnownBlocked) {
  // Erase one voxel beside the wall: it is unknown, but the drone ball there touches the wall.
  const map::VoxelKey k = map_.geometry().KeyOf(Vec3d(9.4, 5, 3));
  map_.SetStates({{k, map::VoxelState::kUnknown}});
  const OccupancyMapView dut(map_, 0.5, bounds_);
  EXPECT_EQ(map_.State(Vec3d(9.4, 5, 3)), map::VoxelState::kUnknown);
  EXPECT_TRUE(dut.IsKnown(Vec3d(9.4, 5, 3)));
  EXPECT_FALSE(dut.IsFree(Vec3d(9.4, 5, 3)));
}

TEST_F(MapAdaptersTest, AStarOnTheRealMapGoesRoundTheWall) {
  const OccupancyMapView view(map_, 0.4, bounds_);
  PathSearchOptions options;
  options.unknown_policy = UnknownSpacePolicy::kOccupied;
  const SimClock clock;
  const PathSearchResult result = SearchPath(view, Vec3d(5, 5, 3), Vec3d(15, 5, 3), options, clock);
  ASSERT_EQ(result.status, PathSearchStatus::kOk) << result.message;
  double max_y = 0.0;
  for (const Vec3d& p : result.path_W) max_y = std::max(max_y, p.y());
  EXPECT_GT(max_y, 14.0);
  // Every segment keeps the drone radius from the wall on the real map.
  for (std::size_t i = 1; i < result.path_W.size(); ++i) {
    EXPECT_TRUE(map_.IsSegmentSafe(result.path_W[i - 1], result.path_W[i], 0.4)) << i;
  }
}

TEST_F(MapAdaptersTest, EsdfFieldGivesDistanceAndGradientAwayFromTheWall) {
  map::LocalEsdf esdf{map::EsdfOptions{}};
  (void)esdf.Update(map_, Vec3d(7, 5, 3));
  const EsdfDistanceField dut(esdf);
  Vec3d gradient;
  const double d = dut.Distance(Vec3d(7.6, 5, 3), &gradient);
  EXPECT_NEAR(d, 2.0, 0.45);  // wall face at x = 9.6; voxel-level accuracy
  EXPECT_LT(gradient.x(), -0.5);  // distance grows away from the wall (towards -x)
  EXPECT_LT(dut.Distance(Vec3d(10, 5, 3), nullptr), 0.0);  // inside the wall
}

TEST(OccupancyMapViewTest, RejectsNegativeRadiusAndEmptyBounds) {
  map::OccupancyMap m{map::OccupancyOptions{}};
  EXPECT_THROW(OccupancyMapView(m, -0.1, Aabb(Vec3d::Zero(), Vec3d::Ones())), std::invalid_argument);
  EXPECT_THROW(OccupancyMapView(m, 0.3, Aabb()), std::invalid_argument);
}

}  // namespace
}  // namespace airhunt::planning
