#include "airhunt/map/esdf.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "airhunt/core/rng.hpp"

namespace airhunt::map {
namespace {

OccupancyOptions Res(double r) {
  OccupancyOptions o;
  o.resolution_m = r;
  return o;
}

EsdfOptions Box(double x, double y, double z) {
  EsdfOptions o;
  o.box_size_x_m = x;
  o.box_size_y_m = y;
  o.box_size_z_m = z;
  o.max_distance_m = 100.0;
  return o;
}

TEST(EsdfOptions, ValidateQuotesBadValues) {
  EXPECT_EQ(EsdfOptions{}.Validate(), "");
  EsdfOptions o;
  o.box_size_z_m = 0.0;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("box_size_z_m = 0"));
  o = EsdfOptions{};
  o.max_distance_m = -1;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("max_distance_m = -1"));
  EXPECT_THROW(LocalEsdf{o}, std::invalid_argument);
}

// Brute force: the definition in esdf.hpp, evaluated by comparing every pair of voxels.
double BruteForce(const LocalEsdf& dut, const std::vector<std::uint8_t>& occ, const VoxelKey& k, double res) {
  const Index3 d = dut.box_dims();
  const auto idx = [&](int x, int y, int z) { return x + d.x * (y + d.y * z); };
  const VoxelKey o = dut.box_origin();
  const bool self = occ[idx(k.x - o.x, k.y - o.y, k.z - o.z)] != 0;
  double best = std::numeric_limits<double>::infinity();
  for (int z = 0; z < d.z; ++z)
    for (int y = 0; y < d.y; ++y)
      for (int x = 0; x < d.x; ++x) {
        if ((occ[idx(x, y, z)] != 0) == self) continue;
        const double dx = x + o.x - k.x;
        const double dy = y + o.y - k.y;
        const double dz = z + o.z - k.z;
        best = std::min(best, std::sqrt(dx * dx + dy * dy + dz * dz));
      }
  if (std::isinf(best)) return self ? -100.0 : 100.0;
  return self ? -(best * res - 0.5 * res) : best * res - 0.5 * res;
}

TEST(LocalEsdf, EqualsBruteForceOnRandomMaps) {
  for (const bool unknown_is_occupied : {false, true}) {
    for (int trial = 0; trial < 3; ++trial) {
      const double res = 0.5;
      OccupancyMap map(Res(res));
      EsdfOptions eo = Box(5.0, 4.0, 3.0);
      eo.unknown_is_occupied = unknown_is_occupied;
      LocalEsdf dut(eo);
      Rng rng(100 + trial);
      // Random states around the box, leaving some voxels unknown.
      std::vector<std::pair<VoxelKey, VoxelState>> states;
      for (int z = -5; z < 5; ++z)
        for (int y = -6; y < 6; ++y)
          for (int x = -7; x < 7; ++x) {
            const double u = rng.Uniform01();
            // Trial 1 adds a solid 4^3 obstacle (occupied voxels with no free neighbour: the
            // shell search); trial 2 is mostly unknown (unknown-as-occupied: the full transform).
            const bool solid = trial == 1 && x >= -2 && x < 2 && y >= -1 && y < 3 && z >= -2 && z < 2;
            const double free_below = trial == 2 ? 0.4 : 0.9;
            if (u < 0.08 || solid) states.push_back({VoxelKey{x, y, z}, VoxelState::kOccupied});
            else if (u < free_below) states.push_back({VoxelKey{x, y, z}, VoxelState::kFree});
          }
      map.SetStates(states);
      const auto r = dut.Update(map, Vec3d(0.1, -0.2, 0.3));
      ASSERT_TRUE(r.status.ok());
      ASSERT_TRUE(r.recomputed);
      const Index3 d = dut.box_dims();
      ASSERT_EQ(d, (Index3{10, 8, 6}));
      std::vector<std::uint8_t> occ(static_cast<std::size_t>(d.x * d.y * d.z));
      const VoxelKey o = dut.box_origin();
      for (int z = 0; z < d.z; ++z)
        for (int y = 0; y < d.y; ++y)
          for (int x = 0; x < d.x; ++x) {
            const VoxelState s = map.State(VoxelKey{o.x + x, o.y + y, o.z + z});
            occ[x + d.x * (y + d.y * z)] =
                s == VoxelState::kOccupied || (unknown_is_occupied && s == VoxelState::kUnknown);
          }
      for (int z = 0; z < d.z; ++z)
        for (int y = 0; y < d.y; ++y)
          for (int x = 0; x < d.x; ++x) {
            const VoxelKey k{o.x + x, o.y + y, o.z + z};
            ASSERT_NEAR(dut.VoxelDistance(k), BruteForce(dut, occ, k, res), 1e-4)
                << "voxel " << k.x << "," << k.y << "," << k.z << " unknown_is_occupied=" << unknown_is_occupied;
          }
    }
  }
}

TEST(LocalEsdf, GradientPointsAwayFromTheObstacle) {
  OccupancyMap map(Res(0.25));
  map.SetStates({{VoxelKey{0, 0, 0}, VoxelState::kOccupied}});
  LocalEsdf dut(Box(6, 6, 6));
  ASSERT_TRUE(dut.Update(map, Vec3d(0, 0, 0)).status.ok());
  const Vec3d obstacle(0.125, 0.125, 0.125);
  for (const Vec3d& p : {Vec3d(1.5, 0.3, 0.2), Vec3d(-1.0, -1.1, 0.4), Vec3d(0.2, 0.1, -1.7)}) {
    const EsdfSample s = dut.Evaluate(p);
    ASSERT_TRUE(s.in_box);
    const Vec3d away = (p - obstacle).normalized();
    EXPECT_GT(s.gradient.normalized().dot(away), 0.97) << p.transpose();
    EXPECT_NEAR(s.gradient.norm(), 1.0, 0.1);
    EXPECT_NEAR(s.distance_m, (p - obstacle).norm() - 0.125, 0.1);
  }
}

TEST(LocalEsdf, SignFlipsAcrossAWallAndInterpolationIsContinuous) {
  OccupancyMap map(Res(0.5));
  std::vector<std::pair<VoxelKey, VoxelState>> wall;
  for (int z = -10; z < 10; ++z)
    for (int y = -10; y < 10; ++y)
      for (int x = 2; x < 6; ++x) wall.push_back({VoxelKey{x, y, z}, VoxelState::kOccupied});
  map.SetStates(wall);  // occupied for x in [1, 3) m
  LocalEsdf dut(Box(8, 4, 4));
  ASSERT_TRUE(dut.Update(map, Vec3d(0, 0, 0)).status.ok());
  EXPECT_NEAR(dut.Distance(Vec3d(0.25, 0.1, 0.1)), 0.75, 1e-6);  // 0.75 m in front of the face x = 1
  EXPECT_NEAR(dut.Distance(Vec3d(1.0, 0.1, 0.1)), 0.0, 1e-6);    // on the face
  EXPECT_NEAR(dut.Distance(Vec3d(1.75, 0.1, 0.1)), -0.75, 1e-6); // deepest centre inside
  EXPECT_LT(dut.Evaluate(Vec3d(1.5, 0.1, 0.1)).gradient.x(), 0.0);
}

TEST(LocalEsdf, OutsideTheBoxIsMaxDistance) {
  OccupancyMap map(Res(0.5));
  map.SetStates({{VoxelKey{0, 0, 0}, VoxelState::kOccupied}});
  EsdfOptions o = Box(4, 4, 4);
  o.max_distance_m = 3.0;
  LocalEsdf dut(o);
  ASSERT_TRUE(dut.Update(map, Vec3d(0, 0, 0)).status.ok());
  const EsdfSample s = dut.Evaluate(Vec3d(50, 0, 0));
  EXPECT_FALSE(s.in_box);
  EXPECT_EQ(s.distance_m, 3.0);
  EXPECT_LE(dut.Distance(Vec3d(1.9, 1.9, 1.9)), 3.0);
}

TEST(LocalEsdf, RecomputesOnlyWhenTheBoxMovesOrItsBlocksChange) {
  OccupancyMap map(Res(0.5));
  map.SetStates({{VoxelKey{0, 0, 0}, VoxelState::kOccupied}});
  LocalEsdf dut(Box(6, 6, 4));
  EXPECT_TRUE(dut.Update(map, Vec3d(0, 0, 0)).recomputed);
  EXPECT_FALSE(dut.Update(map, Vec3d(0, 0, 0)).recomputed);
  EXPECT_FALSE(dut.Update(map, Vec3d(0.4, 0.3, 0)).recomputed);  // within the re-centre threshold
  map.SetStates({{VoxelKey{100, 0, 0}, VoxelState::kOccupied}});  // far outside the box
  EXPECT_FALSE(dut.Update(map, Vec3d(0, 0, 0)).recomputed);
  map.SetStates({{VoxelKey{2, 2, 0}, VoxelState::kOccupied}});
  const auto r = dut.Update(map, Vec3d(0, 0, 0));
  EXPECT_TRUE(r.recomputed);
  EXPECT_EQ(r.changed_blocks_in_box, 1);
  EXPECT_NEAR(dut.VoxelDistance(VoxelKey{2, 1, 0}), 0.25, 1e-6);
  const auto moved = dut.Update(map, Vec3d(5, 0, 0));
  EXPECT_TRUE(moved.recomputed);
  EXPECT_TRUE(moved.box_moved);
  EXPECT_TRUE(dut.Box().Contains(Vec3d(5, 0, 0)));
}

}  // namespace
}  // namespace airhunt::map
