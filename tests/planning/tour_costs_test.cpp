#include "airhunt/planning/tour_costs.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "airhunt/core/rng.hpp"
#include "exploration_scene.hpp"

namespace airhunt::planning {
namespace {

using testing::MakeSlab;

PoseYaw At(double x, double y, double z, double yaw = 0.0) {
  PoseYaw p;
  p.p_W = Vec3d(x, y, z);
  p.yaw_rad = yaw;
  return p;
}

TEST(CostOptions, ValidateQuotesBadValues) {
  EXPECT_EQ(CostOptions{}.Validate(), "");
  CostOptions o;
  o.v_max_m_s = 0.0;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("v_max_m_s = 0"));
  o = CostOptions{};
  o.detour_factor = 0.5;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("detour_factor = 0.5"));
  o = CostOptions{};
  o.path_search.max_expansions = 0;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("path_search.max_expansions"));
}

TEST(CostOptions, ValidateRejectsANegativeDirectionChangeWeight) {
  CostOptions o;
  o.direction_change_s_per_rad = -1.0;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("direction_change_s_per_rad = -1"));
}

TEST(DirectionChangeCost, GrowsWithTheTurnAndTheSpeed) {
  CostOptions o;
  o.direction_change_s_per_rad = 1.5;  // v_max 2 m/s
  const Vec3d a(0, 0, 3);
  const Vec3d ahead(5, 0, 3), left(0, 5, 3), behind(-5, 0, 3);
  const Vec3d fast(2, 0, 0), slow(0.5, 0, 0);
  EXPECT_NEAR(DirectionChangeCost(a, fast, ahead, o), 0.0, 1e-9);
  EXPECT_NEAR(DirectionChangeCost(a, fast, left, o), 1.5 * M_PI / 2.0, 1e-9);
  EXPECT_NEAR(DirectionChangeCost(a, fast, behind, o), 1.5 * M_PI, 1e-9);
  // At a quarter of v_max a U-turn costs a quarter as much; hovering, direction is free.
  EXPECT_NEAR(DirectionChangeCost(a, slow, behind, o), 0.25 * 1.5 * M_PI, 1e-9);
  EXPECT_EQ(DirectionChangeCost(a, Vec3d::Zero(), behind, o), 0.0);
  o.direction_change_s_per_rad = 0.0;
  EXPECT_EQ(DirectionChangeCost(a, fast, behind, o), 0.0);
}

TEST(CostFromCurrent, AddsTheTurnToTheTravelTime) {
  auto s = MakeSlab(Vec3d(-10, -10, 0), Vec3d(10, 10, 6));
  const CostOptions o;
  const PathCost ahead = CostFromCurrent(*s.occupancy, At(0, 0, 3), Vec3d(2, 0, 0), At(5, 0, 3), o);
  const PathCost behind = CostFromCurrent(*s.occupancy, At(0, 0, 3, M_PI), Vec3d(2, 0, 0), At(-5, 0, 3, M_PI), o);
  EXPECT_NEAR(ahead.time_s, 5.0 / 2.0, 1e-9);
  EXPECT_NEAR(behind.time_s, 5.0 / 2.0 + o.direction_change_s_per_rad * M_PI, 1e-9);
}

TEST(ViewpointCost, FreeSegmentIsStraightDistanceOverVmax) {
  auto s = MakeSlab(Vec3d(-10, -10, 0), Vec3d(10, 10, 6));
  const PathCost c = ViewpointCost(*s.occupancy, At(-5, 0, 3), At(5, 0, 3), CostOptions{});
  EXPECT_TRUE(c.straight);
  EXPECT_NEAR(c.length_m, 10.0, 1e-9);
  EXPECT_NEAR(c.time_s, 10.0 / 2.0, 1e-9);
}

TEST(ViewpointCost, YawTermDominatesShortHops) {
  auto s = MakeSlab(Vec3d(-10, -10, 0), Vec3d(10, 10, 6));
  const PathCost c = ViewpointCost(*s.occupancy, At(0, 0, 3, 0.0), At(1, 0, 3, kPi), CostOptions{});
  EXPECT_NEAR(c.time_s, kPi / 0.9, 1e-9);
  EXPECT_NEAR(StraightLineCost(At(0, 0, 3, 0.0), At(1, 0, 3, kPi), 2.0, 0.9), kPi / 0.9, 1e-9);
}

TEST(ViewpointCost, WallBetweenRunsAStarAroundIt) {
  auto s = MakeSlab(Vec3d(-10, -10, 0), Vec3d(10, 10, 6));
  // A wall at x = 0 from y = -3 to 3, higher and deeper than the search box: the path goes round
  // one of its ends.
  s.SetBox(Vec3d(-0.2, -3, -2), Vec3d(0.2, 3, 10), map::VoxelState::kOccupied);
  const PathCost c = ViewpointCost(*s.occupancy, At(-3, 0, 3), At(3, 0, 3), CostOptions{});
  EXPECT_FALSE(c.straight);
  EXPECT_TRUE(c.astar);
  EXPECT_GT(c.length_m, 2.0 * std::hypot(3.0, 3.0) - 0.3);
  EXPECT_LT(c.length_m, 12.0);
  EXPECT_NEAR(c.time_s, c.length_m / 2.0, 1e-9);
}

TEST(ViewpointCost, FarPairsAreEstimatedUnchecked) {
  auto s = MakeSlab(Vec3d(-10, -10, 0), Vec3d(10, 10, 6));
  CostOptions o;
  o.astar_max_distance_m = 5.0;
  s.SetBox(Vec3d(-0.2, -10, 0), Vec3d(0.2, 10, 6), map::VoxelState::kOccupied);
  const PathCost c = ViewpointCost(*s.occupancy, At(-4, 0, 3), At(4, 0, 3), o);
  EXPECT_TRUE(c.estimated);
  EXPECT_NEAR(c.length_m, 8.0, 1e-9);
}

TEST(ViewpointCost, BlockedWithoutPathUsesTheDetourFactor) {
  auto s = MakeSlab(Vec3d(-10, -10, 0), Vec3d(10, 10, 6));
  // A closed wall across the whole slab and beyond: A* cannot go round within its box.
  s.SetBox(Vec3d(-0.2, -20, -2), Vec3d(0.2, 20, 10), map::VoxelState::kOccupied);
  CostOptions o;
  o.path_search.unknown_policy = UnknownSpacePolicy::kOccupied;
  const PathCost c = ViewpointCost(*s.occupancy, At(-3, 0, 3), At(3, 0, 3), o);
  EXPECT_TRUE(c.estimated);
  EXPECT_FALSE(c.astar);
  EXPECT_NEAR(c.length_m, 6.0 * o.detour_factor, 1e-9);
}

TEST(TourCostCache, RecomputesOnlyChangedPairs) {
  auto s = MakeSlab(Vec3d(-10, -10, 0), Vec3d(10, 10, 6));
  TourCostCache dut;
  int computed = 0;
  const CostOptions o;
  const PathCost first = dut.Get(1, 1, At(-5, 0, 3), 2, 1, At(5, 0, 3), *s.occupancy, o, nullptr, &computed);
  EXPECT_EQ(computed, 1);
  // Same pair, either argument order, same versions: cached.
  const PathCost again = dut.Get(2, 1, At(5, 0, 3), 1, 1, At(-5, 0, 3), *s.occupancy, o, nullptr, &computed);
  EXPECT_EQ(computed, 1);
  EXPECT_DOUBLE_EQ(first.time_s, again.time_s);
  // Cluster 2's viewpoints changed (version 2, new pose): recomputed.
  const PathCost moved = dut.Get(1, 1, At(-5, 0, 3), 2, 2, At(1, 0, 3), *s.occupancy, o, nullptr, &computed);
  EXPECT_EQ(computed, 2);
  EXPECT_NEAR(moved.time_s, 3.0, 1e-9);
  (void)dut.Get(1, 1, At(-5, 0, 3), 3, 1, At(0, 5, 3), *s.occupancy, o, nullptr, &computed);
  EXPECT_EQ(dut.size(), 2u);
  dut.Prune({1, 3});
  EXPECT_EQ(dut.size(), 1u);
}

// Prune keeps exactly the pairs of live ids, under random insertions and prunes (ids come and go
// as clusters are regrown; a pruned pair that comes back is a new entry).
TEST(TourCostCache, PruneKeepsExactlyThePairsOfLiveIds) {
  auto s = MakeSlab(Vec3d(-10, -10, 0), Vec3d(10, 10, 6));
  TourCostCache dut;
  const CostOptions o;  // a straight, safe segment: the costs are cheap and not what is tested
  std::set<std::pair<std::uint64_t, std::uint64_t>> reference;
  Rng rng(17);
  std::size_t dropped = 0;
  for (int round = 0; round < 200; ++round) {
    for (int k = 0; k < 30; ++k) {
      std::uint64_t a = static_cast<std::uint64_t>(rng.UniformInt(1, 40));
      std::uint64_t b = static_cast<std::uint64_t>(rng.UniformInt(1, 40));
      if (a == b) continue;
      (void)dut.Get(a, 1, At(-5, 0, 3), b, 1, At(5, 0, 3), *s.occupancy, o, nullptr, nullptr);
      reference.insert({std::min(a, b), std::max(a, b)});
    }
    std::vector<std::uint64_t> live;
    for (std::uint64_t id = 1; id <= 40; ++id) {
      if (rng.Uniform01() < 0.8) live.push_back(id);
    }
    dut.Prune(live);
    for (auto it = reference.begin(); it != reference.end();) {
      const bool keep = std::binary_search(live.begin(), live.end(), it->first) &&
                        std::binary_search(live.begin(), live.end(), it->second);
      dropped += keep ? 0 : 1;
      it = keep ? std::next(it) : reference.erase(it);
    }
    ASSERT_EQ(dut.size(), reference.size()) << "round " << round;
    for (const auto& [a, b] : reference) ASSERT_TRUE(dut.Contains(b, a)) << a << "-" << b;
  }
  EXPECT_GT(reference.size(), 20u);  // a real mix of kept and dropped pairs
  EXPECT_GT(dropped, 1000u);
}

TEST(TourCostCache, RegeneratedViewpointThatBarelyMovedKeepsItsCost) {
  auto s = MakeSlab(Vec3d(-10, -10, 0), Vec3d(10, 10, 6));
  TourCostCache dut;
  int computed = 0;
  CostOptions o;
  o.cache_reuse_distance_m = 1.0;
  (void)dut.Get(1, 1, At(-5, 0, 3), 2, 1, At(5, 0, 3), *s.occupancy, o, nullptr, &computed);
  // New version, 0.4 m away: reused.
  const PathCost near = dut.Get(1, 1, At(-5, 0, 3), 2, 2, At(5.4, 0, 3), *s.occupancy, o, nullptr, &computed);
  EXPECT_EQ(computed, 1);
  EXPECT_NEAR(near.time_s, 5.0, 1e-9) << "the cost computed for the first pose";
  // Drift is measured from the pose the cost was computed for: 1.2 m now, recomputed.
  const PathCost far = dut.Get(1, 1, At(-5, 0, 3), 2, 3, At(6.2, 0, 3), *s.occupancy, o, nullptr, &computed);
  EXPECT_EQ(computed, 2);
  EXPECT_NEAR(far.time_s, 5.6, 1e-9);
  // Without reuse every new version is recomputed.
  o.cache_reuse_distance_m = 0.0;
  (void)dut.Get(1, 1, At(-5, 0, 3), 2, 4, At(6.2, 0, 3), *s.occupancy, o, nullptr, &computed);
  EXPECT_EQ(computed, 2) << "same pose (distance 0 <= 0)";
  (void)dut.Get(1, 1, At(-5, 0, 3), 2, 5, At(6.3, 0, 3), *s.occupancy, o, nullptr, &computed);
  EXPECT_EQ(computed, 3);
}

}  // namespace
}  // namespace airhunt::planning
