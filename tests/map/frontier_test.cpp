#include "airhunt/map/frontier.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <stdexcept>

#include "airhunt/core/rng.hpp"
#include "synthetic_scene.hpp"

namespace airhunt::map {
namespace {

OccupancyOptions Res(double r) {
  OccupancyOptions o;
  o.resolution_m = r;
  return o;
}

FrontierOptions Volume(const Vec3d& lo, const Vec3d& hi) {
  FrontierOptions o;
  o.flight_volume_min_m = {lo.x(), lo.y(), lo.z()};
  o.flight_volume_max_m = {hi.x(), hi.y(), hi.z()};
  return o;
}

std::vector<std::pair<VoxelKey, VoxelState>> Cube(int lo, int hi, VoxelState s) {
  std::vector<std::pair<VoxelKey, VoxelState>> out;
  for (int z = lo; z <= hi; ++z)
    for (int y = lo; y <= hi; ++y)
      for (int x = lo; x <= hi; ++x) out.push_back({VoxelKey{x, y, z}, s});
  return out;
}

TEST(FrontierOptions, ValidateQuotesBadValues) {
  EXPECT_EQ(FrontierOptions{}.Validate(), "");
  FrontierOptions o;
  o.flight_volume_min_m = {0, 0};
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("flight_volume_min_m = [0, 0]"));
  o = Volume(Vec3d(0, 0, 5), Vec3d(1, 1, 1));
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("min < max"));
  EXPECT_THROW(FrontierTracker{o}, std::invalid_argument);
}

TEST(FrontierTracker, FreeCubeInUnknownSpaceHasItsSurfaceAsFrontier) {
  OccupancyMap map(Res(1.0));
  map.SetStates(Cube(0, 4, VoxelState::kFree));
  FrontierTracker dut(Volume(Vec3d(-100, -100, -100), Vec3d(100, 100, 100)));
  const auto r = dut.Update(map);
  ASSERT_TRUE(r.status.ok());
  EXPECT_TRUE(r.full_recompute);
  EXPECT_EQ(dut.NumFrontiers(), 125u - 27u);
  EXPECT_EQ(dut.Frontiers().size(), 98u);
  EXPECT_TRUE(dut.IsFrontier(VoxelKey{0, 2, 2}));
  EXPECT_TRUE(dut.IsFrontier(VoxelKey{4, 4, 4}));
  EXPECT_FALSE(dut.IsFrontier(VoxelKey{2, 2, 2}));   // interior: all neighbours known
  EXPECT_FALSE(dut.IsFrontier(VoxelKey{5, 2, 2}));   // unknown voxels are never frontiers
  // The cached reader answers as IsFrontier, in the cube's block and in blocks that do not exist.
  FrontierTracker::Reader reader(dut);
  int frontiers = 0;
  for (int z = -9; z <= 12; ++z) {
    for (int y = -9; y <= 12; ++y) {
      for (int x = -9; x <= 12; ++x) {
        const VoxelKey k{x, y, z};
        ASSERT_EQ(reader.IsFrontier(k), dut.IsFrontier(k)) << x << " " << y << " " << z;
        frontiers += reader.IsFrontier(k) ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(frontiers, 98);
}

TEST(FrontierTracker, FlightVolumeClipsVoxelsAndTheirUnknownNeighbours) {
  OccupancyMap map(Res(1.0));
  map.SetStates(Cube(0, 4, VoxelState::kFree));
  // Voxel centres z in [0.5, 4.5] are inside; the unknown voxels below z = 0 are outside, so the
  // cube's bottom face is a frontier only where it also borders unknown space sideways.
  FrontierTracker dut(Volume(Vec3d(-100, -100, 0.0), Vec3d(100, 100, 100)));
  ASSERT_TRUE(dut.Update(map).status.ok());
  EXPECT_EQ(dut.NumFrontiers(), 125u - 9u * 4u);
  EXPECT_FALSE(dut.IsFrontier(VoxelKey{2, 2, 0}));
  EXPECT_TRUE(dut.IsFrontier(VoxelKey{0, 2, 0}));
  // A volume that excludes x >= 3 (centres 3.5 and up) drops those voxels entirely.
  FrontierTracker clipped(Volume(Vec3d(-100, -100, -100), Vec3d(3.0, 100, 100)));
  ASSERT_TRUE(clipped.Update(map).status.ok());
  for (const VoxelKey& k : clipped.Frontiers()) EXPECT_LE(k.x, 2);
  EXPECT_FALSE(clipped.IsFrontier(VoxelKey{2, 2, 2}));  // its unknown-free +x side is x = 3: known
}

TEST(FrontierTracker, OccupiedNeighboursAreNotUnknown) {
  OccupancyMap map(Res(1.0));
  map.SetStates(Cube(-1, 1, VoxelState::kOccupied));
  map.SetStates({{VoxelKey{0, 0, 0}, VoxelState::kFree}});
  FrontierOptions o = Volume(Vec3d(-50, -50, -50), Vec3d(50, 50, 50));
  FrontierTracker tracker(o);
  ASSERT_TRUE(tracker.Update(map).status.ok());
  EXPECT_EQ(tracker.NumFrontiers(), 0u);
  map.SetStates({{VoxelKey{1, 0, 0}, VoxelState::kUnknown}});
  ASSERT_TRUE(tracker.Update(map).status.ok());
  EXPECT_EQ(tracker.Frontiers(), (std::vector<VoxelKey>{{0, 0, 0}}));
}

TEST(FrontierTracker, IncrementalUpdatesEqualRecomputationFromScratch) {
  testing::SyntheticScene scene;
  scene.boxes.push_back(Aabb(Vec3d(3, -2, 0), Vec3d(6, 3, 4)));
  scene.boxes.push_back(Aabb(Vec3d(-7, -7, 0), Vec3d(-5, -2, 6)));
  scene.cylinders.push_back({Vec2d(-2, 4), 0.5, 0.0, 5.0});
  OccupancyMap map(Res(0.4));
  const FrontierOptions fo = Volume(Vec3d(-12, -12, 0.0), Vec3d(12, 12, 6.0));
  FrontierTracker dut(fo);
  Rng rng(21);
  std::vector<VoxelKey> previous;
  std::uint64_t previous_update = 0;
  for (int step = 0; step < 8; ++step) {
    const Vec3d origin(rng.Uniform(-6, 6), rng.Uniform(-6, 6), rng.Uniform(1, 4));
    if (scene.Raycast(origin, Vec3d(0, 0, 1)) < 10) continue;  // inside a box: skip
    const Scan s = testing::MakeLidarScan(scene, origin, 12, 200, -0.8, 0.6, 8.0);
    ASSERT_TRUE(IntegrateScan(s, &map).status.ok());
    const auto r = dut.Update(map);
    ASSERT_TRUE(r.status.ok());
    EXPECT_EQ(r.full_recompute, previous_update == 0);
    FrontierTracker scratch(fo);
    ASSERT_TRUE(scratch.Update(map).status.ok());
    const std::vector<VoxelKey> now = dut.Frontiers();
    ASSERT_EQ(now, scratch.Frontiers()) << "step " << step;
    ASSERT_EQ(now.size(), dut.NumFrontiers());
    ASSERT_FALSE(now.empty());
    // previous - removed + added == now.
    const FrontierDelta delta = dut.ChangesSince(previous_update);
    ASSERT_TRUE(delta.complete);
    std::set<VoxelKey> rebuilt(previous.begin(), previous.end());
    for (const VoxelKey& k : delta.removed) ASSERT_EQ(rebuilt.erase(k), 1u);
    for (const VoxelKey& k : delta.added) ASSERT_TRUE(rebuilt.insert(k).second);
    ASSERT_EQ(std::vector<VoxelKey>(rebuilt.begin(), rebuilt.end()), now);
    previous = now;
    previous_update = map.update_counter();
  }
  // Net change from the very beginning is the whole current set.
  const FrontierDelta all = dut.ChangesSince(0);
  EXPECT_EQ(all.added, previous);
  EXPECT_TRUE(all.removed.empty());
}

TEST(FrontierTracker, HistoryWindowAndMapChangeLogLimits) {
  OccupancyOptions mo = Res(1.0);
  mo.change_log_max_updates = 2;
  OccupancyMap map(mo);
  FrontierOptions fo = Volume(Vec3d(-50, -50, -50), Vec3d(50, 50, 50));
  fo.history_max_updates = 2;
  FrontierTracker dut(fo);
  map.SetStates({{VoxelKey{0, 0, 0}, VoxelState::kFree}});
  ASSERT_TRUE(dut.Update(map).status.ok());
  for (int i = 1; i <= 6; ++i) map.SetStates({{VoxelKey{i, 0, 0}, VoxelState::kFree}});
  // The tracker missed 6 updates but the map keeps only 2: it must recompute everything.
  const auto r = dut.Update(map);
  EXPECT_TRUE(r.full_recompute);
  EXPECT_EQ(dut.NumFrontiers(), 7u);
  // With a 2-update history, after ten more tracked updates the early ones are forgotten.
  for (int i = 1; i <= 10; ++i) {
    map.SetStates({{VoxelKey{0, 3 * i, 0}, VoxelState::kFree}});
    ASSERT_TRUE(dut.Update(map).status.ok());
  }
  EXPECT_FALSE(dut.ChangesSince(0).complete);
  const FrontierDelta last = dut.ChangesSince(map.update_counter() - 1);
  EXPECT_TRUE(last.complete);
  EXPECT_EQ(last.added, (std::vector<VoxelKey>{{0, 30, 0}}));
  EXPECT_TRUE(last.removed.empty());
}

TEST(FrontierTracker, RejectsAMapOfAnotherResolution) {
  OccupancyMap a(Res(1.0));
  OccupancyMap b(Res(0.5));
  FrontierTracker dut(FrontierOptions{});
  ASSERT_TRUE(dut.Update(a).status.ok());
  EXPECT_EQ(dut.Update(b).status.code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace airhunt::map
