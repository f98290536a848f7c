#include "airhunt/map/voxel_traversal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "airhunt/core/rng.hpp"

namespace airhunt::map {
namespace {

std::vector<VoxelKey> Walk(const Vec3d& a, const Vec3d& b, bool include_end) {
  std::vector<VoxelKey> out;
  TraverseSegment(a, b, include_end, [&](const VoxelKey& k, double) {
    out.push_back(k);
    return true;
  });
  return out;
}

TEST(VoxelTraversal, AxisAlignedWalkVisitsEachVoxelInOrder) {
  const auto keys = Walk(Vec3d(0.5, 0.5, 0.5), Vec3d(4.5, 0.5, 0.5), true);
  ASSERT_EQ(keys.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(keys[i], (VoxelKey{i, 0, 0}));
  EXPECT_EQ(Walk(Vec3d(0.5, 0.5, 0.5), Vec3d(4.5, 0.5, 0.5), false).size(), 4u);
}

TEST(VoxelTraversal, NegativeDirectionCrossesZero) {
  const auto keys = Walk(Vec3d(1.2, 0.5, -0.5), Vec3d(-1.7, 0.5, -0.5), true);
  ASSERT_EQ(keys.size(), 4u);
  EXPECT_EQ(keys.front(), (VoxelKey{1, 0, -1}));
  EXPECT_EQ(keys.back(), (VoxelKey{-2, 0, -1}));
}

TEST(VoxelTraversal, RandomSegmentsAreFaceConnectedAndEndAtTheEndVoxel) {
  Rng rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3d a(rng.Uniform(-20, 20), rng.Uniform(-20, 20), rng.Uniform(-5, 5));
    const Vec3d b(rng.Uniform(-20, 20), rng.Uniform(-20, 20), rng.Uniform(-5, 5));
    const auto keys = Walk(a, b, true);
    const VoxelKey ka{static_cast<int>(std::floor(a.x())), static_cast<int>(std::floor(a.y())),
                      static_cast<int>(std::floor(a.z()))};
    const VoxelKey kb{static_cast<int>(std::floor(b.x())), static_cast<int>(std::floor(b.y())),
                      static_cast<int>(std::floor(b.z()))};
    ASSERT_EQ(keys.front(), ka);
    ASSERT_EQ(keys.back(), kb);
    ASSERT_EQ(static_cast<int>(keys.size()),
              1 + std::abs(kb.x - ka.x) + std::abs(kb.y - ka.y) + std::abs(kb.z - ka.z));
    for (std::size_t i = 1; i < keys.size(); ++i) {
      const VoxelKey d = keys[i] - keys[i - 1];
      ASSERT_EQ(std::abs(d.x) + std::abs(d.y) + std::abs(d.z), 1);
    }
    // Every visited voxel is actually pierced: slab test of the segment against the voxel box.
    for (const VoxelKey& k : keys) {
      double t_lo = 0.0;
      double t_hi = 1.0;
      const double lo[3] = {k.x - 1e-9, k.y - 1e-9, k.z - 1e-9};
      for (int i = 0; i < 3; ++i) {
        const double d = b[i] - a[i];
        if (std::abs(d) < 1e-15) continue;
        double t1 = (lo[i] - a[i]) / d;
        double t2 = (lo[i] + 1 + 2e-9 - a[i]) / d;
        if (t1 > t2) std::swap(t1, t2);
        t_lo = std::max(t_lo, t1);
        t_hi = std::min(t_hi, t2);
      }
      ASSERT_LE(t_lo, t_hi + 1e-9);
    }
  }
}

TEST(VoxelTraversal, EntryFractionIncreases) {
  double last = -1.0;
  TraverseSegment(Vec3d(0.1, 0.2, 0.3), Vec3d(7.7, -3.2, 2.9), true, [&](const VoxelKey&, double t) {
    EXPECT_GE(t, last);
    EXPECT_LE(t, 1.0 + 1e-12);
    last = t;
    return true;
  });
}

}  // namespace
}  // namespace airhunt::map
