#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/map/voxel_traversal.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/rng.hpp"
#include "synthetic_scene.hpp"

namespace airhunt::map {
namespace {

OccupancyOptions Res(double r) {
  OccupancyOptions o;
  o.resolution_m = r;
  return o;
}

Scan OnePointScan(const Vec3d& origin, const Vec3d& point, float max_range = 10.0f) {
  Scan s;
  s.origin_W = origin.cast<float>();
  s.points_W.push_back(point.cast<float>());
  s.max_range_m = max_range;
  return s;
}

TEST(OccupancyOptions, DefaultsAreValidAndBadValuesAreQuoted) {
  EXPECT_EQ(OccupancyOptions{}.Validate(), "");
  OccupancyOptions o;
  o.prob_hit = 0.4;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("prob_hit = 0.4"));
  o = OccupancyOptions{};
  o.resolution_m = -1;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("resolution_m = -1"));
  o = OccupancyOptions{};
  o.occupied_threshold_prob = 0.99;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("occupied_threshold_prob"));
  EXPECT_THROW(OccupancyMap{o}, std::invalid_argument);
}

TEST(OccupancyOptions, LoadsFromYamlAndRejectsUnknownKeys) {
  OccupancyOptions o;
  ASSERT_TRUE(LoadOptionsFromYaml("resolution_m: 0.5\nprob_hit: 0.8\n", "test.yaml", &o).ok());
  EXPECT_EQ(o.resolution_m, 0.5);
  EXPECT_EQ(o.prob_hit, 0.8);
  EXPECT_FALSE(LoadOptionsFromYaml("resolution: 0.5\n", "test.yaml", &o).ok());
}

TEST(OccupancyMap, UnobservedSpaceIsUnknown) {
  const OccupancyMap dut(Res(0.5));
  EXPECT_EQ(dut.State(Vec3d(1, 2, 3)), VoxelState::kUnknown);
  EXPECT_EQ(dut.Probability(VoxelKey{1, 2, 3}), 0.5);
  EXPECT_TRUE(std::isnan(dut.LogOdds(VoxelKey{1, 2, 3})));
  EXPECT_EQ(dut.update_counter(), 0u);
}

TEST(OccupancyMap, RayMarksFreeVoxelsAndEndpointOccupied) {
  OccupancyMap dut(Res(0.5));
  const auto r = IntegrateScan(OnePointScan(Vec3d(0.25, 0.25, 0.25), Vec3d(4.25, 0.25, 0.25)), &dut);
  ASSERT_TRUE(r.status.ok()) << r.status.ToString();
  EXPECT_EQ(r.points_hit, 1);
  EXPECT_EQ(r.voxels_hit, 1);
  EXPECT_EQ(r.voxels_missed, 8);  // voxels 0..7 along x, endpoint voxel 8 is the hit
  for (int i = 0; i < 8; ++i) EXPECT_EQ(dut.State(VoxelKey{i, 0, 0}), VoxelState::kFree) << i;
  EXPECT_EQ(dut.State(VoxelKey{8, 0, 0}), VoxelState::kOccupied);
  EXPECT_EQ(dut.State(VoxelKey{9, 0, 0}), VoxelState::kUnknown);
  EXPECT_EQ(dut.State(VoxelKey{0, 1, 0}), VoxelState::kUnknown);
  // OctoMap log-odds: hit log(0.7/0.3) = 0.847, miss log(0.4/0.6) = -0.405 (stored in 1e-3).
  EXPECT_NEAR(dut.LogOdds(VoxelKey{8, 0, 0}), 0.8473, 1e-3);
  EXPECT_NEAR(dut.LogOdds(VoxelKey{3, 0, 0}), -0.4055, 1e-3);
}

TEST(OccupancyMap, LogOddsClampAtBothEnds) {
  OccupancyMap dut(Res(0.5));
  const Scan s = OnePointScan(Vec3d(0.25, 0.25, 0.25), Vec3d(2.25, 0.25, 0.25));
  for (int i = 0; i < 30; ++i) ASSERT_TRUE(IntegrateScan(s, &dut).status.ok());
  EXPECT_NEAR(dut.LogOdds(VoxelKey{4, 0, 0}), std::log(0.97 / 0.03), 1e-3);
  EXPECT_NEAR(dut.LogOdds(VoxelKey{1, 0, 0}), std::log(0.12 / 0.88), 1e-3);
  EXPECT_NEAR(dut.Probability(VoxelKey{4, 0, 0}), 0.97, 1e-3);
}

TEST(OccupancyMap, HitWinsOverMissRegardlessOfPointOrder) {
  // Point A ends in voxel 4; point B passes through voxel 4 to voxel 8. Voxel 4 gets one hit only.
  for (int order = 0; order < 2; ++order) {
    OccupancyMap dut(Res(1.0));
    Scan s;
    s.origin_W = Vec3f(0.5f, 0.5f, 0.5f);
    s.points_W = {Vec3f(4.5f, 0.5f, 0.5f), Vec3f(8.5f, 0.5f, 0.5f)};
    if (order == 1) std::swap(s.points_W[0], s.points_W[1]);
    const auto r = IntegrateScan(s, &dut);
    EXPECT_EQ(r.voxels_hit, 2);
    EXPECT_EQ(r.voxels_missed, 7);  // voxels 0-3 and 5-7, each once
    EXPECT_NEAR(dut.LogOdds(VoxelKey{4, 0, 0}), 0.8473, 1e-3);
    EXPECT_NEAR(dut.LogOdds(VoxelKey{2, 0, 0}), -0.4055, 1e-3);
  }
}

TEST(OccupancyMap, EachVoxelUpdatedOncePerScanEvenWithManyOverlappingRays) {
  OccupancyMap dut(Res(0.5));
  Scan s;
  s.origin_W = Vec3f(0.1f, 0.1f, 0.1f);
  for (int i = 0; i < 200; ++i) s.points_W.emplace_back(5.0f, 0.1f + 0.001f * i, 0.1f);  // same voxels
  const auto r = IntegrateScan(s, &dut);
  EXPECT_EQ(r.voxels_hit, 1);
  EXPECT_EQ(r.voxels_missed, 10);
  EXPECT_NEAR(dut.LogOdds(VoxelKey{0, 0, 0}), -0.4055, 1e-3);  // one miss, not 200
  EXPECT_NEAR(dut.LogOdds(VoxelKey{10, 0, 0}), 0.8473, 1e-3);
  // A second scan updates them again, once.
  IntegrateScan(s, &dut);
  EXPECT_NEAR(dut.LogOdds(VoxelKey{0, 0, 0}), 2 * std::log(0.4 / 0.6), 2e-3);
}

TEST(OccupancyMap, PointsBeyondRangeAreFreeRaysTruncatedAtRange) {
  OccupancyMap dut(Res(1.0));
  const auto r = IntegrateScan(OnePointScan(Vec3d(0.5, 0.5, 0.5), Vec3d(100.5, 0.5, 0.5), 5.0f), &dut);
  EXPECT_EQ(r.points_truncated, 1);
  EXPECT_EQ(r.voxels_hit, 0);
  for (int i = 0; i <= 5; ++i) EXPECT_EQ(dut.State(VoxelKey{i, 0, 0}), VoxelState::kFree) << i;
  EXPECT_EQ(dut.State(VoxelKey{6, 0, 0}), VoxelState::kUnknown);
}

TEST(OccupancyMap, InvalidPointsAreSkippedAndBadScansRejected) {
  OccupancyMap dut(Res(1.0));
  Scan s = OnePointScan(Vec3d(0.5, 0.5, 0.5), Vec3d(3.5, 0.5, 0.5));
  s.points_W.emplace_back(std::nanf(""), 0.0f, 0.0f);
  s.points_W.push_back(s.origin_W);
  const auto r = IntegrateScan(s, &dut);
  EXPECT_TRUE(r.status.ok());
  EXPECT_EQ(r.points_skipped, 2);
  EXPECT_EQ(r.points_hit, 1);
  Scan bad = s;
  bad.max_range_m = 0.0f;
  EXPECT_EQ(IntegrateScan(bad, &dut).status.code(), StatusCode::kInvalidArgument);
  bad = s;
  bad.origin_W.x() = std::nanf("");
  EXPECT_EQ(IntegrateScan(bad, &dut).status.code(), StatusCode::kInvalidArgument);
}

TEST(OccupancyMap, WallScanMarksWallOccupiedAndSpaceBeforeItFree) {
  testing::SyntheticScene scene;
  scene.has_ground = false;
  scene.boxes.push_back(Aabb(Vec3d(5.0, -20, -20), Vec3d(5.5, 20, 20)));  // wall at x in [5, 5.5]
  OccupancyMap dut(Res(0.25));
  const Scan s = testing::MakeLidarScan(scene, Vec3d(0.1, 0.1, 0.1), 16, 360, -0.3, 0.3, 10.0);
  const auto r = IntegrateScan(s, &dut);
  ASSERT_TRUE(r.status.ok());
  EXPECT_GT(r.points_hit, 0);
  EXPECT_EQ(dut.State(Vec3d(5.1, 0.1, 0.1)), VoxelState::kOccupied);
  EXPECT_EQ(dut.State(Vec3d(2.0, 0.1, 0.1)), VoxelState::kFree);
  EXPECT_EQ(dut.State(Vec3d(4.8, 0.0, 0.0)), VoxelState::kFree);
  EXPECT_EQ(dut.State(Vec3d(6.0, 0.1, 0.1)), VoxelState::kUnknown);  // behind the wall
  EXPECT_EQ(dut.State(Vec3d(-5.0, 0.1, 0.1)), VoxelState::kFree);   // open side, within range
}

TEST(OccupancyMap, ChangedBlocksRecordStateChangesPerUpdate) {
  OccupancyMap dut(Res(1.0));
  ASSERT_TRUE(IntegrateScan(OnePointScan(Vec3d(0.5, 0.5, 0.5), Vec3d(12.5, 0.5, 0.5)), &dut).status.ok());
  EXPECT_EQ(dut.update_counter(), 1u);
  std::vector<BlockKey> changed;
  EXPECT_TRUE(dut.ChangedBlocksSince(0, &changed));
  EXPECT_EQ(changed, (std::vector<BlockKey>{{0, 0, 0}, {1, 0, 0}}));
  changed.clear();
  EXPECT_TRUE(dut.ChangedBlocksSince(1, &changed));
  EXPECT_TRUE(changed.empty());
  // Same scan again: voxels keep their states (only log-odds move), so nothing "changed".
  ASSERT_TRUE(IntegrateScan(OnePointScan(Vec3d(0.5, 0.5, 0.5), Vec3d(12.5, 0.5, 0.5)), &dut).status.ok());
  EXPECT_TRUE(dut.ChangedBlocksSince(1, &changed));
  EXPECT_TRUE(changed.empty());
  // A new ray into block (0, 2, 0) changes only that block and the origin's block stays as is.
  ASSERT_TRUE(IntegrateScan(OnePointScan(Vec3d(0.5, 0.5, 0.5), Vec3d(0.5, 20.5, 0.5), 30.0f), &dut).status.ok());
  EXPECT_TRUE(dut.ChangedBlocksSince(2, &changed));
  EXPECT_EQ(changed, (std::vector<BlockKey>{{0, 0, 0}, {0, 1, 0}, {0, 2, 0}}));
}

TEST(OccupancyMap, ChangeLogReportsIncompleteBeyondItsWindow) {
  OccupancyOptions o = Res(1.0);
  o.change_log_max_updates = 3;
  OccupancyMap dut(o);
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(IntegrateScan(OnePointScan(Vec3d(0.5, 0.5, 0.5), Vec3d(0.5, 0.5, 0.5 + 9.0 * (i + 1)), 100.0f), &dut)
                    .status.ok());
  }
  std::vector<BlockKey> changed;
  EXPECT_TRUE(dut.ChangedBlocksSince(9, &changed));
  EXPECT_FALSE(dut.ChangedBlocksSince(0, &changed));
}

TEST(OccupancyMap, SetStatesIsOneUpdate) {
  OccupancyMap dut(Res(1.0));
  dut.SetStates({{VoxelKey{0, 0, 0}, VoxelState::kOccupied}, {VoxelKey{-1, 0, 0}, VoxelState::kFree}});
  EXPECT_EQ(dut.update_counter(), 1u);
  EXPECT_EQ(dut.State(VoxelKey{0, 0, 0}), VoxelState::kOccupied);
  EXPECT_EQ(dut.State(VoxelKey{-1, 0, 0}), VoxelState::kFree);
  std::vector<BlockKey> changed;
  EXPECT_TRUE(dut.ChangedBlocksSince(0, &changed));
  EXPECT_EQ(changed, (std::vector<BlockKey>{{-1, 0, 0}, {0, 0, 0}}));
  dut.SetStates({{VoxelKey{0, 0, 0}, VoxelState::kUnknown}});
  EXPECT_EQ(dut.State(VoxelKey{0, 0, 0}), VoxelState::kUnknown);
}

// Voxels of the box [lo, hi]: known with probability `known`, then occupied with probability
// `occupied` (of all voxels), else free; the rest stay unknown.
void SetRandomStates(const VoxelKey& lo, const VoxelKey& hi, double known, double occupied, Rng* rng,
                     OccupancyMap* map) {
  std::vector<std::pair<VoxelKey, VoxelState>> cells;
  for (std::int32_t x = lo.x; x <= hi.x; ++x)
    for (std::int32_t y = lo.y; y <= hi.y; ++y)
      for (std::int32_t z = lo.z; z <= hi.z; ++z) {
        const double u = rng->Uniform01();
        if (u < known) cells.push_back({VoxelKey{x, y, z}, u < occupied ? VoxelState::kOccupied : VoxelState::kFree});
      }
  map->SetStates(cells);
}

// Reference for IsSafe: no occupied (or, when asked, unknown) voxel box lies within `r` of p.
bool SafeByEveryVoxelBox(const OccupancyMap& map, const Vec3d& p, double r, bool unknown_is_unsafe) {
  const double res = map.resolution_m();
  const auto lo_key = [&](int i) { return static_cast<std::int32_t>(std::floor((p[i] - r) / res)) - 1; };
  const auto hi_key = [&](int i) { return static_cast<std::int32_t>(std::floor((p[i] + r) / res)) + 1; };
  for (std::int32_t x = lo_key(0); x <= hi_key(0); ++x)
    for (std::int32_t y = lo_key(1); y <= hi_key(1); ++y)
      for (std::int32_t z = lo_key(2); z <= hi_key(2); ++z) {
        const VoxelState s = map.State(VoxelKey{x, y, z});
        if (!(s == VoxelState::kOccupied || (unknown_is_unsafe && s == VoxelState::kUnknown))) continue;
        const Vec3d lo(x * res, y * res, z * res);
        const Vec3d gap = (lo - p).cwiseMax(p - (lo + Vec3d::Constant(res))).cwiseMax(0.0);
        if (gap.squaredNorm() <= r * r) return false;
      }
  return true;
}

TEST(OccupancyMap, IsSafeAgreesWithTheDistanceToEveryVoxelBox) {
  // Against the reference, whatever the radius (small, and wider than the per-axis tables) and the sign of keys.
  Rng rng(17);
  OccupancyMap dut(Res(0.4));
  SetRandomStates(VoxelKey{-6, -6, -6}, VoxelKey{6, 6, 6}, 0.6, 0.03, &rng, &dut);
  int unsafe = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Vec3d p(rng.Uniform(-2.4, 2.4), rng.Uniform(-2.4, 2.4), rng.Uniform(-2.4, 2.4));
    const double r = trial % 10 == 0 ? rng.Uniform(6.5, 7.5) : rng.Uniform(0.0, 1.2);  // 7 m: > 32 voxels across
    const bool unknown_is_unsafe = trial % 3 == 0;
    const bool expected = SafeByEveryVoxelBox(dut, p, r, unknown_is_unsafe);
    EXPECT_EQ(dut.IsSafe(p, r, unknown_is_unsafe), expected) << "trial " << trial << " r " << r;
    unsafe += expected ? 0 : 1;
  }
  EXPECT_GT(unsafe, 50);  // both answers are exercised
  EXPECT_LT(unsafe, 350);
}

// IsSegmentSafe answers as its definition, IsSafe at every half-voxel sample, on random segments
// through a random map (also segments with samples on voxel faces: axis-aligned, on the grid).
TEST(OccupancyMap, IsSegmentSafeEqualsIsSafeAtEverySample) {
  Rng rng(23);
  OccupancyMap dut(Res(0.4));
  SetRandomStates(VoxelKey{-10, -10, -4}, VoxelKey{10, 10, 4}, 0.8, 0.004, &rng, &dut);
  int unsafe = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Vec3d a(rng.Uniform(-3.5, 3.5), rng.Uniform(-3.5, 3.5), rng.Uniform(-1.2, 1.2));
    Vec3d b(rng.Uniform(-3.5, 3.5), rng.Uniform(-3.5, 3.5), rng.Uniform(-1.2, 1.2));
    if (trial % 4 == 0) {  // on the voxel grid, along an axis
      a = Vec3d(std::round(a.x() / 0.4) * 0.4, std::round(a.y() / 0.4) * 0.4, 0.4);
      b = Vec3d(a.x() + 0.4 * rng.UniformInt(-8, 8), a.y(), a.z());
    }
    const double r = trial % 3 == 0 ? 0.4 : rng.Uniform(0.0, 1.0);
    const bool unknown_is_unsafe = trial % 5 == 0;
    const double len = (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / 0.2)));
    bool expected = true;
    for (int i = 0; i <= n && expected; ++i) {
      expected = dut.IsSafe(a + (b - a) * (static_cast<double>(i) / n), r, unknown_is_unsafe);
    }
    ASSERT_EQ(dut.IsSegmentSafe(a, b, r, unknown_is_unsafe), expected)
        << "trial " << trial << ": " << a.transpose() << " -> " << b.transpose() << " r " << r;
    unsafe += expected ? 0 : 1;
  }
  EXPECT_GT(unsafe, 300);  // both answers are exercised
  EXPECT_LT(unsafe, 2700);
}

// Every block's occupied-voxel count equals a recount of its voxels after scans (hits and misses
// flip voxels both ways) and direct edits; IsSafe, which skips blocks whose count is zero,
// still answers as the distance to every occupied voxel box, on a map where most blocks are
// empty of obstacles (the skip is taken) and some are not.
TEST(OccupancyMap, BlockOccupiedCountsFollowEveryStateChangeAndIsSafeStaysExact) {
  testing::SyntheticScene scene;
  scene.boxes.push_back(Aabb(Vec3d(3.0, -1.0, 0.0), Vec3d(3.6, 1.0, 2.5)));
  scene.cylinders.push_back(testing::Cylinder{Vec2d(-2.5, 2.0), 0.4, 0.0, 3.0});
  OccupancyMap dut(Res(0.4));
  Rng rng(31);
  const auto recount_matches = [&](const char* when) {
    for (std::size_t i = 0; i < dut.NumBlocks(); ++i) {
      const BlockKey b = dut.BlockKeyAt(i);
      int occupied = 0;
      for (int z = 0; z < kBlockSize; ++z)
        for (int y = 0; y < kBlockSize; ++y)
          for (int x = 0; x < kBlockSize; ++x) {
            const VoxelKey k{b.x * kBlockSize + x, b.y * kBlockSize + y, b.z * kBlockSize + z};
            occupied += dut.State(k) == VoxelState::kOccupied ? 1 : 0;
          }
      ASSERT_EQ(dut.FindBlock(b)->occupied_voxels, occupied) << when << ", block " << i;
    }
  };
  for (int step = 0; step < 6; ++step) {
    const Vec3d origin(rng.Uniform(-1.0, 1.0), rng.Uniform(-1.0, 1.0), rng.Uniform(0.8, 2.0));
    ASSERT_TRUE(IntegrateScan(testing::MakeStandardScan(scene, origin), &dut).status.ok());
    recount_matches("after a scan");
  }
  // Edits: free some occupied voxels, occupy some free ones, forget some.
  std::vector<std::pair<VoxelKey, VoxelState>> edits;
  for (int i = 0; i < 400; ++i) {
    const VoxelKey k{static_cast<std::int32_t>(rng.UniformInt(-12, 12)), static_cast<std::int32_t>(rng.UniformInt(-12, 12)),
                     static_cast<std::int32_t>(rng.UniformInt(-2, 8))};
    const VoxelState s = i % 3 == 0 ? VoxelState::kOccupied : (i % 3 == 1 ? VoxelState::kFree : VoxelState::kUnknown);
    edits.push_back({k, s});
  }
  dut.SetStates(edits);
  recount_matches("after SetStates");
  // Scans again over the edited voxels: misses now free voxels that were set occupied.
  ASSERT_TRUE(IntegrateScan(testing::MakeStandardScan(scene, Vec3d(0.2, 0.1, 1.5)), &dut).status.ok());
  recount_matches("after the last scan");

  int clean_blocks = 0;
  for (std::size_t i = 0; i < dut.NumBlocks(); ++i) clean_blocks += dut.FindBlock(dut.BlockKeyAt(i))->occupied_voxels == 0;
  EXPECT_GT(clean_blocks, 0);
  EXPECT_LT(clean_blocks, static_cast<int>(dut.NumBlocks()));
  int unsafe = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Vec3d p(rng.Uniform(-6.0, 6.0), rng.Uniform(-6.0, 6.0), rng.Uniform(-0.5, 4.0));
    const double r = rng.Uniform(0.0, 0.7);
    const bool unknown_is_unsafe = trial % 4 == 0;
    const bool expected = SafeByEveryVoxelBox(dut, p, r, unknown_is_unsafe);
    ASSERT_EQ(dut.IsSafe(p, r, unknown_is_unsafe), expected)
        << "trial " << trial << " at " << p.transpose() << " r " << r << " unknown_is_unsafe " << unknown_is_unsafe;
    unsafe += expected ? 0 : 1;
  }
  EXPECT_GT(unsafe, 400);  // both answers are exercised
  EXPECT_LT(unsafe, 3600);
}

TEST(OccupancyMap, IsSafeInflatesObstaclesByTheRadius) {
  OccupancyMap dut(Res(0.5));
  dut.SetStates({{VoxelKey{0, 0, 0}, VoxelState::kOccupied}});  // box [0, 0.5]^3
  EXPECT_FALSE(dut.IsSafe(Vec3d(0.25, 0.25, 0.25), 0.1));
  EXPECT_FALSE(dut.IsSafe(Vec3d(0.9, 0.25, 0.25), 0.45));  // 0.4 m from the face
  EXPECT_TRUE(dut.IsSafe(Vec3d(0.9, 0.25, 0.25), 0.35));
  // Diagonal: distance from (1, 1, 0.25) to the box corner edge is sqrt(0.5) = 0.707.
  EXPECT_TRUE(dut.IsSafe(Vec3d(1.0, 1.0, 0.25), 0.7));
  EXPECT_FALSE(dut.IsSafe(Vec3d(1.0, 1.0, 0.25), 0.72));
  EXPECT_TRUE(dut.IsSafe(Vec3d(5, 5, 5), 1.0));
  EXPECT_FALSE(dut.IsSafe(Vec3d(5, 5, 5), 1.0, /*unknown_is_unsafe=*/true));
  EXPECT_FALSE(dut.IsSegmentSafe(Vec3d(-2, 0.25, 0.25), Vec3d(2, 0.25, 0.25), 0.2));
  EXPECT_TRUE(dut.IsSegmentSafe(Vec3d(-2, 2, 0.25), Vec3d(2, 2, 0.25), 0.2));
}

TEST(OccupancyMap, CastRayFindsTheFirstOccupiedVoxel) {
  OccupancyMap dut(Res(1.0));
  dut.SetStates({{VoxelKey{5, 0, 0}, VoxelState::kOccupied}, {VoxelKey{8, 0, 0}, VoxelState::kOccupied}});
  const RaycastHit h = dut.CastRay(Vec3d(0.5, 0.5, 0.5), Vec3d(1, 0, 0), 20.0);
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.key, (VoxelKey{5, 0, 0}));
  EXPECT_NEAR(h.distance_m, 4.5, 1e-9);
  EXPECT_FALSE(dut.CastRay(Vec3d(0.5, 0.5, 0.5), Vec3d(1, 0, 0), 4.0).hit);
  EXPECT_FALSE(dut.CastRay(Vec3d(0.5, 0.5, 0.5), Vec3d(-1, 0, 0), 20.0).hit);
  // The origin's own voxel never occludes.
  EXPECT_EQ(dut.CastRay(Vec3d(5.5, 0.5, 0.5), Vec3d(1, 0, 0), 20.0).key, (VoxelKey{8, 0, 0}));
}

TEST(OccupancyMap, MemoryPerAllocatedVoxelIsSmall) {
  OccupancyMap dut(Res(0.3));
  testing::SyntheticScene scene;
  const Scan s = testing::MakeStandardScan(scene, Vec3d(0, 0, 3));
  IntegrateScan(s, &dut);
  ASSERT_GT(dut.NumBlocks(), 10u);
  const double bytes_per_voxel = static_cast<double>(dut.MemoryBytes()) / dut.NumAllocatedVoxels();
  EXPECT_LT(bytes_per_voxel, 16.0);
}

TEST(OccupancyMap, TimingUsesTheGivenClock) {
  OccupancyMap dut(Res(1.0));
  const SimClock clock(5.0);  // frozen: the call takes 0 simulated seconds
  const auto r = IntegrateScan(OnePointScan(Vec3d(0.5, 0.5, 0.5), Vec3d(3.5, 0.5, 0.5)), &dut, &clock);
  EXPECT_EQ(r.duration_s, 0.0);
}

}  // namespace
}  // namespace airhunt::map

namespace airhunt::map {
namespace {

TEST(OccupancyMap, EarlyStopLosesFewMissUpdatesAndNoHits) {
  testing::SyntheticScene scene;
  scene.boxes.push_back(Aabb(Vec3d(3, -2, 0), Vec3d(6, 2, 5)));
  scene.cylinders.push_back({Vec2d(-3, 1), 0.4, 0.0, 6.0});
  const Scan s = testing::MakeStandardScan(scene, Vec3d(0.05, 0.1, 2.0));
  OccupancyOptions exact_options = Res(0.3);
  exact_options.early_stop_marked_voxels = 0;
  OccupancyMap exact(exact_options);
  OccupancyMap fast(Res(0.3));
  const auto re = IntegrateScan(s, &exact);
  const auto rf = IntegrateScan(s, &fast);
  EXPECT_EQ(re.voxels_hit, rf.voxels_hit);
  EXPECT_LE(rf.voxels_missed, re.voxels_missed);
  EXPECT_GT(static_cast<double>(rf.voxels_missed), 0.95 * static_cast<double>(re.voxels_missed));
  // Every voxel the fast map knows, the exact map knows with the same state.
  int compared = 0;
  for (std::size_t b = 0; b < fast.NumBlocks(); ++b) {
    for (int i = 0; i < kBlockVoxels; ++i) {
      const VoxelKey k = VoxelOf(fast.BlockKeyAt(b), i);
      const VoxelState sf = fast.State(k);
      if (sf == VoxelState::kUnknown) continue;
      ++compared;
      ASSERT_EQ(sf, exact.State(k));
    }
  }
  EXPECT_GT(compared, 1000);
}

}  // namespace
}  // namespace airhunt::map

namespace airhunt::map {
namespace {

TEST(OccupancyMap, CastRayAcrossUnallocatedBlocksMatchesAPlainWalk) {
  OccupancyMap dut(Res(0.5));
  Rng rng(31);
  // Sparse occupied voxels scattered over a 40 m cube: most blocks between them are absent.
  std::vector<std::pair<VoxelKey, VoxelState>> s;
  for (int i = 0; i < 4000; ++i) {
    s.push_back({VoxelKey{static_cast<std::int32_t>(rng.UniformInt(-40, 40)), static_cast<std::int32_t>(rng.UniformInt(-40, 40)),
                          static_cast<std::int32_t>(rng.UniformInt(-40, 40))},
                 rng.Bernoulli(0.5) ? VoxelState::kOccupied : VoxelState::kFree});
  }
  dut.SetStates(s);
  int hits = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3d o(rng.Uniform(-20, 20), rng.Uniform(-20, 20), rng.Uniform(-20, 20));
    const Vec3d dir(rng.Normal(), rng.Normal(), rng.Normal());
    const double range = rng.Uniform(1, 40);
    const RaycastHit h = dut.CastRay(o, dir, range);
    // Reference: every voxel along the segment, no block skipping.
    RaycastHit ref;
    const VoxelKey start = dut.geometry().KeyOf(o);
    const Vec3d end = o + dir.normalized() * range;
    TraverseSegment(o * 2.0, end * 2.0, true, [&](const VoxelKey& k, double t) {
      if (k == start || dut.State(k) != VoxelState::kOccupied) return true;
      ref.hit = true;
      ref.key = k;
      ref.distance_m = t * range;
      return false;
    });
    ASSERT_EQ(h.hit, ref.hit) << trial;
    if (ref.hit) {
      ++hits;
      ASSERT_EQ(h.key, ref.key) << trial;
      ASSERT_NEAR(h.distance_m, ref.distance_m, 1e-6) << trial;
    }
  }
  EXPECT_GT(hits, 5);
}

}  // namespace
}  // namespace airhunt::map
