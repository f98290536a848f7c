#include "airhunt/map/voxel_key.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "airhunt/core/rng.hpp"

namespace airhunt::map {
namespace {

TEST(VoxelKey, KeyOfFloorsNegativeCoordinates) {
  const VoxelGeometry dut(0.5);
  EXPECT_EQ(dut.KeyOf(Vec3d(0.0, 0.49, 0.5)), (VoxelKey{0, 0, 1}));
  EXPECT_EQ(dut.KeyOf(Vec3d(-0.01, -0.5, -0.51)), (VoxelKey{-1, -1, -2}));
  EXPECT_EQ(dut.KeyOf(Vec3d(-3.2, 7.9, -100.0)), (VoxelKey{-7, 15, -200}));
}

TEST(VoxelKey, CenterIsInsideItsVoxel) {
  const VoxelGeometry dut(0.3);
  for (const VoxelKey k : {VoxelKey{0, 0, 0}, VoxelKey{-1, -7, 3}, VoxelKey{-1000, 52, -1}}) {
    EXPECT_EQ(dut.KeyOf(dut.Center(k)), k);
    EXPECT_NEAR(dut.Center(k).x(), (k.x + 0.5) * 0.3, 1e-12);
  }
}

TEST(VoxelKey, BlockAndLocalIndexOfNegativeVoxels) {
  // Voxel -1 lies in block -1 at local coordinate 7; voxel -8 in block -1 at 0; -9 in block -2.
  EXPECT_EQ(BlockOf(VoxelKey{-1, -8, -9}), (BlockKey{-1, -1, -2}));
  EXPECT_EQ(BlockOf(VoxelKey{0, 7, 8}), (BlockKey{0, 0, 1}));
  EXPECT_EQ(LocalIndex(VoxelKey{-1, 0, 0}), 7);
  EXPECT_EQ(LocalIndex(VoxelKey{0, -1, 0}), 7 * 8);
  EXPECT_EQ(LocalIndex(VoxelKey{0, 0, -1}), 7 * 64);
  EXPECT_EQ(LocalIndex(VoxelKey{-9, 0, 0}), 7);
}

TEST(VoxelKey, VoxelOfInvertsBlockAndLocalIndex) {
  Rng rng(3);
  for (int i = 0; i < 1000; ++i) {
    const VoxelKey k{static_cast<std::int32_t>(rng.UniformInt(-5000, 5000)),
                     static_cast<std::int32_t>(rng.UniformInt(-5000, 5000)),
                     static_cast<std::int32_t>(rng.UniformInt(-5000, 5000))};
    const int local = LocalIndex(k);
    ASSERT_GE(local, 0);
    ASSERT_LT(local, kBlockVoxels);
    ASSERT_EQ(VoxelOf(BlockOf(k), local), k);
  }
}

TEST(VoxelKey, PackRoundTripsAndPreservesOrder) {
  Rng rng(4);
  std::vector<VoxelKey> keys;
  for (int i = 0; i < 500; ++i) {
    keys.push_back({static_cast<std::int32_t>(rng.UniformInt(-kMaxCoordinate, kMaxCoordinate - 1)),
                    static_cast<std::int32_t>(rng.UniformInt(-3, 3)),
                    static_cast<std::int32_t>(rng.UniformInt(-3, 3))});
  }
  keys.push_back({-kMaxCoordinate, -kMaxCoordinate, -kMaxCoordinate});
  keys.push_back({kMaxCoordinate - 1, kMaxCoordinate - 1, kMaxCoordinate - 1});
  for (const VoxelKey& k : keys) EXPECT_EQ(UnpackIndex(PackIndex(k)), k);
  for (std::size_t i = 1; i < keys.size(); ++i) {
    EXPECT_EQ(keys[i - 1] < keys[i], PackIndex(keys[i - 1]) < PackIndex(keys[i]));
  }
}

TEST(VoxelKey, RepresentableRejectsNonFiniteAndFarPoints) {
  const VoxelGeometry dut(0.1);
  EXPECT_TRUE(dut.IsRepresentable(Vec3d(750, -750, 60)));
  EXPECT_FALSE(dut.IsRepresentable(Vec3d(std::nan(""), 0, 0)));
  EXPECT_FALSE(dut.IsRepresentable(Vec3d(0, 1e9, 0)));
  EXPECT_FALSE(IsPackable(VoxelKey{kMaxCoordinate, 0, 0}));
}

}  // namespace
}  // namespace airhunt::map
