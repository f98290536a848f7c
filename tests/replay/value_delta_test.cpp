// ValueDeltaTracker (value_delta.hpp): full first snapshot, then only changed voxels.
#include "airhunt/replay/value_delta.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <tuple>

#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/replay/records.hpp"

namespace airhunt::replay {
namespace {

map::ValueObservation LookAlongX(const Vec3d& p, double value, double d_max) {
  map::ValueObservation o;
  o.X_WC = map::CameraPoseLookingAlong(p, 0.0);
  o.camera = map::PinholeCamera::FromFov(64, 48, M_PI / 2, M_PI / 3);
  o.value = value;
  o.d_max_m = d_max;
  return o;
}

map::OccupancyOptions Res(double r) {
  map::OccupancyOptions o;
  o.resolution_m = r;
  return o;
}

TEST(Quantise01, EndsAndMiddleAndClamping) {
  EXPECT_EQ(Quantise01(0.0), 0);
  EXPECT_EQ(Quantise01(1.0), 255);
  EXPECT_EQ(Quantise01(0.5), 128);  // 127.5 rounds away from zero
  EXPECT_EQ(Quantise01(-3.0), 0);
  EXPECT_EQ(Quantise01(7.0), 255);
  EXPECT_EQ(Quantise01(std::nan("")), 0);
  EXPECT_NEAR(Dequantise01(Quantise01(0.3)), 0.3, 0.5 / 255.0 + 1e-12);
}

TEST(ValueDeltaTracker, FirstSnapshotIsFullThenOnlyChanges) {
  const map::OccupancyMap occupancy(Res(1.0));
  map::ValueMap vm(map::ValueMapOptions{}, 1.0);
  ValueDeltaTracker dut;

  const ValueSnapshot empty = dut.Take(vm, 0.0);
  EXPECT_TRUE(empty.full);
  EXPECT_TRUE(empty.voxels.empty());

  ASSERT_TRUE(vm.Update(LookAlongX(Vec3d(0.5, 0.5, 0.5), 0.8, 5.0), occupancy).status.ok());
  const ValueSnapshot first = dut.Take(vm, 1.0);
  EXPECT_FALSE(first.full);
  EXPECT_EQ(first.resolution_m, 1.0);
  ASSERT_GT(first.voxels.size(), 10u);
  EXPECT_EQ(dut.tracked_voxels(), first.voxels.size());
  bool found = false;
  for (const auto& v : first.voxels) {
    if (v.x == 2 && v.y == 0 && v.z == 0) {
      found = true;
      EXPECT_EQ(v.value_q, Quantise01(0.8));
      EXPECT_EQ(v.confidence_q, Quantise01(1.0 - 2.0 / 5.0));  // c = 1 - d / d_max
    }
  }
  EXPECT_TRUE(found);
  for (std::size_t i = 1; i < first.voxels.size(); ++i) {
    const auto& a = first.voxels[i - 1];
    const auto& b = first.voxels[i];
    EXPECT_TRUE((map::Index3{a.x, a.y, a.z} < map::Index3{b.x, b.y, b.z}));
  }

  // Nothing changed: an empty delta.
  EXPECT_TRUE(dut.Take(vm, 2.0).voxels.empty());

  // A second observation from farther back changes only the voxels it covers.
  ASSERT_TRUE(vm.Update(LookAlongX(Vec3d(-20.5, 0.5, 0.5), 0.1, 3.0), occupancy).status.ok());
  const ValueSnapshot second = dut.Take(vm, 3.0);
  ASSERT_FALSE(second.voxels.empty());
  for (const auto& v : second.voxels) EXPECT_LT(v.x, -15) << "a voxel the second camera cannot see changed";
}

TEST(ValueDeltaTracker, AppliedDeltasReproduceTheMap) {
  const map::OccupancyMap occupancy(Res(0.5));
  map::ValueMap vm(map::ValueMapOptions{}, 0.5);
  ValueDeltaTracker dut;
  ReplayLog log;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(vm.Update(LookAlongX(Vec3d(0.25 + i, 0.25, 0.25), 0.2 * i + 0.1, 4.0), occupancy).status.ok());
    log.values.push_back(dut.Take(vm, i));
  }
  const auto live = log.ValuesAt(10.0);
  std::size_t observed = 0;
  vm.ForEachObserved([&](const map::VoxelKey&, const map::ValueVoxel&) { ++observed; });
  ASSERT_EQ(live.size(), observed);
  for (const auto& v : live) {
    const map::ValueVoxel truth = vm.At(map::VoxelKey{v.x, v.y, v.z});
    EXPECT_EQ(v.value_q, Quantise01(truth.value));
  }
}

TEST(ValueDeltaOptions, ValidateQuotesBadValues) {
  ValueDeltaOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.stride = 0;
  EXPECT_NE(o.Validate().find("stride = 0"), std::string::npos);
  EXPECT_THROW(ValueDeltaTracker{o}, std::invalid_argument);
  o = {};
  o.deadband_q = 300;
  EXPECT_NE(o.Validate().find("deadband_q = 300"), std::string::npos);
}

TEST(ValueDeltaTracker, StrideMergesVoxelsIntoCoarserOnes) {
  const map::OccupancyMap occupancy(Res(0.5));
  map::ValueMap vm(map::ValueMapOptions{}, 0.5);
  ASSERT_TRUE(vm.Update(LookAlongX(Vec3d(0.25, 0.25, 0.25), 0.6, 4.0), occupancy).status.ok());
  ValueDeltaTracker fine;
  ValueDeltaTracker dut(ValueDeltaOptions{2, 1});
  const ValueSnapshot f = fine.Take(vm, 1.0);
  const ValueSnapshot c = dut.Take(vm, 1.0);
  EXPECT_DOUBLE_EQ(c.resolution_m, 1.0);
  ASSERT_FALSE(c.voxels.empty());
  // Every fine voxel lands in exactly one coarse voxel, which exists; and there are fewer.
  std::set<std::tuple<int, int, int>> coarse;
  for (const auto& v : c.voxels) coarse.insert({v.x, v.y, v.z});
  EXPECT_LT(coarse.size(), f.voxels.size());
  for (const auto& v : f.voxels) {
    const auto fl = [](int a) { return static_cast<int>(std::floor(a / 2.0)); };
    EXPECT_EQ(coarse.count({fl(v.x), fl(v.y), fl(v.z)}), 1u) << v.x << " " << v.y << " " << v.z;
  }
  // One value observed everywhere: the merged value is that value.
  for (const auto& v : c.voxels) EXPECT_EQ(v.value_q, Quantise01(0.6));
}

TEST(ValueDeltaTracker, SmallChangesWithinTheDeadBandAreNotSentAgain) {
  const map::OccupancyMap occupancy(Res(1.0));
  map::ValueMap vm(map::ValueMapOptions{}, 1.0);
  ValueDeltaTracker dut(ValueDeltaOptions{1, 255});
  ASSERT_TRUE(vm.Update(LookAlongX(Vec3d(0.5, 0.5, 0.5), 0.5, 5.0), occupancy).status.ok());
  EXPECT_FALSE(dut.Take(vm, 1.0).voxels.empty());
  // The same view again: value and confidence fuse to slightly different numbers, all far inside
  // a band of 255 steps.
  ASSERT_TRUE(vm.Update(LookAlongX(Vec3d(0.5, 0.5, 0.5), 0.52, 5.0), occupancy).status.ok());
  EXPECT_TRUE(dut.Take(vm, 2.0).voxels.empty());
}

}  // namespace
}  // namespace airhunt::replay
