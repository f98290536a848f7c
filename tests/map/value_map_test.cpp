#include "airhunt/map/value_map.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "airhunt/core/rng.hpp"

namespace airhunt::map {
namespace {

OccupancyOptions Res(double r) {
  OccupancyOptions o;
  o.resolution_m = r;
  return o;
}

// A camera at p looking along +x (yaw 0), 90 x 60 deg.
ValueObservation LookAlongX(const Vec3d& p, double value, double d_max) {
  ValueObservation o;
  o.X_WC = CameraPoseLookingAlong(p, 0.0);
  o.camera = PinholeCamera::FromFov(640, 480, kPi / 2, kPi / 3);
  o.value = value;
  o.d_max_m = d_max;
  return o;
}

TEST(ValueMapOptions, ValidateQuotesBadValues) {
  EXPECT_EQ(ValueMapOptions{}.Validate(), "");
  ValueMapOptions o;
  o.occlusion_rays_x = 0;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("occlusion_rays_x = 0"));
  EXPECT_THROW((ValueMap{o, 0.5}), std::invalid_argument);
  EXPECT_THROW((ValueMap{ValueMapOptions{}, 0.0}), std::invalid_argument);
}

TEST(ValueMap, FirstObservationSetsValueAndDistanceConfidence) {
  const OccupancyMap occupancy(Res(1.0));
  ValueMap dut(ValueMapOptions{}, 1.0);
  // Camera at the centre of voxel (0,0,0); voxel (5,0,0) is 5 m away on the optical axis.
  const auto r = dut.Update(LookAlongX(Vec3d(0.5, 0.5, 0.5), 0.8, 10.0), occupancy);
  ASSERT_TRUE(r.status.ok()) << r.status.ToString();
  EXPECT_GT(r.voxels_updated, 100);
  EXPECT_NEAR(dut.At(VoxelKey{5, 0, 0}).value, 0.8, 1e-6);
  EXPECT_NEAR(dut.At(VoxelKey{5, 0, 0}).confidence, 0.5, 1e-6);  // 1 - 5/10
  EXPECT_NEAR(dut.At(VoxelKey{2, 0, 0}).confidence, 0.8, 1e-6);  // 1 - 2/10
  // Euclidean distance, not depth: voxel (4, 3, 0) is 5 m away (3-4-5), depth 4.
  EXPECT_NEAR(dut.At(VoxelKey{4, 3, 0}).confidence, 0.5, 1e-6);
}

TEST(ValueMap, FusionMatchesHandComputedValues) {
  const OccupancyMap occupancy(Res(1.0));
  ValueMap dut(ValueMapOptions{}, 1.0);
  ASSERT_TRUE(dut.Update(LookAlongX(Vec3d(0.5, 0.5, 0.5), 0.8, 10.0), occupancy).status.ok());  // c1 = 0.5
  ASSERT_TRUE(dut.Update(LookAlongX(Vec3d(3.5, 0.5, 0.5), 0.2, 10.0), occupancy).status.ok());  // c2 = 0.8
  // v = (0.5 * 0.8 + 0.8 * 0.2) / 1.3 = 0.56 / 1.3; c = (0.25 + 0.64) / 1.3 = 0.89 / 1.3.
  const ValueVoxel v = dut.At(VoxelKey{5, 0, 0});
  EXPECT_NEAR(v.value, 0.430769, 1e-5);
  EXPECT_NEAR(v.confidence, 0.684615, 1e-5);
  // Third: v_i = 1.0 at c3 = 1 - 1/4 = 0.75 (d_max 4, camera 1 m away).
  ASSERT_TRUE(dut.Update(LookAlongX(Vec3d(4.5, 0.5, 0.5), 1.0, 4.0), occupancy).status.ok());
  const ValueVoxel w = dut.At(VoxelKey{5, 0, 0});
  // v = (0.684615 * 0.430769 + 0.75 * 1.0) / 1.434615 = 1.044911 / 1.434615 = 0.728356;
  // c = (0.684615^2 + 0.75^2) / 1.434615 = 1.031198 / 1.434615 = 0.718798.
  EXPECT_NEAR(w.value, 0.728356, 1e-5);
  EXPECT_NEAR(w.confidence, 0.718798, 1e-5);
}

TEST(ValueMap, VoxelsAtOrBeyondDmaxAndOutsideTheFrustumAreUntouched) {
  const OccupancyMap occupancy(Res(1.0));
  ValueMapOptions o;
  o.unobserved_value = 0.25;
  ValueMap dut(o, 1.0);
  ASSERT_TRUE(dut.Update(LookAlongX(Vec3d(0.5, 0.5, 0.5), 0.9, 5.0), occupancy).status.ok());
  EXPECT_EQ(dut.At(VoxelKey{5, 0, 0}).confidence, 0.0f);   // d = 5 = d_max: c = 0, skipped
  EXPECT_EQ(dut.At(VoxelKey{5, 0, 0}).value, 0.25f);       // reported as unobserved
  EXPECT_GT(dut.At(VoxelKey{4, 0, 0}).confidence, 0.0f);   // d = 4
  EXPECT_EQ(dut.At(VoxelKey{-2, 0, 0}).confidence, 0.0f);  // behind the camera
  EXPECT_EQ(dut.At(VoxelKey{1, 3, 0}).confidence, 0.0f);   // 71.6 deg off-axis horizontally (> 45)
  EXPECT_EQ(dut.At(VoxelKey{2, 0, 2}).confidence, 0.0f);   // 45 deg up (> 30)
  EXPECT_GT(dut.At(VoxelKey{3, 2, 0}).confidence, 0.0f);   // 33.7 deg off-axis: inside
}

TEST(ValueMap, VoxelsBehindAWallAreOccluded) {
  OccupancyMap occupancy(Res(0.5));
  std::vector<std::pair<VoxelKey, VoxelState>> wall;
  for (int z = -20; z < 20; ++z)
    for (int y = -20; y < 20; ++y) wall.push_back({VoxelKey{8, y, z}, VoxelState::kOccupied});  // x in [4, 4.5)
  occupancy.SetStates(wall);
  ValueMap dut(ValueMapOptions{}, 0.5);
  const auto r = dut.Update(LookAlongX(Vec3d(0.25, 0.25, 0.25), 0.7, 10.0), occupancy);
  ASSERT_TRUE(r.status.ok());
  EXPECT_GT(r.voxels_occluded, 100);
  EXPECT_GT(dut.Confidence(Vec3d(3.0, 0.25, 0.25)), 0.0);   // in front
  EXPECT_GT(dut.Confidence(Vec3d(4.25, 0.25, 0.25)), 0.0);  // the wall surface itself
  EXPECT_GT(dut.Confidence(Vec3d(4.25, 2.0, 1.0)), 0.0);
  for (const Vec3d& p : {Vec3d(5.25, 0.25, 0.25), Vec3d(6.0, 1.0, -1.0), Vec3d(8.0, -3.0, 2.0)}) {
    EXPECT_EQ(dut.Confidence(p), 0.0) << p.transpose();  // behind it
  }
}

TEST(ValueMap, UnknownVoxelsCanBeExcluded) {
  OccupancyMap occupancy(Res(1.0));
  occupancy.SetStates({{VoxelKey{3, 0, 0}, VoxelState::kFree}});
  ValueMapOptions o;
  o.update_unknown_voxels = false;
  ValueMap dut(o, 1.0);
  const auto r = dut.Update(LookAlongX(Vec3d(0.5, 0.5, 0.5), 0.6, 10.0), occupancy);
  EXPECT_EQ(r.voxels_updated, 1);
  EXPECT_GT(dut.At(VoxelKey{3, 0, 0}).confidence, 0.0f);
}

TEST(ValueMap, ManyRandomUpdatesNeverProduceNaNAndStayInRange) {
  OccupancyMap occupancy(Res(1.0));
  occupancy.SetStates({{VoxelKey{4, 0, 0}, VoxelState::kOccupied}});
  ValueMap dut(ValueMapOptions{}, 1.0);
  Rng rng(9);
  for (int i = 0; i < 30; ++i) {
    ValueObservation o = LookAlongX(Vec3d(rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(-1, 1)),
                                    rng.Bernoulli(0.3) ? 0.0 : rng.Uniform01(), rng.Uniform(0.5, 8.0));
    o.X_WC = CameraPoseLookingAlong(o.X_WC.translation(), rng.Uniform(-kPi, kPi), rng.Uniform(-0.5, 0.5));
    ASSERT_TRUE(dut.Update(o, occupancy).status.ok());
  }
  for (int z = -8; z < 8; ++z)
    for (int y = -10; y < 10; ++y)
      for (int x = -10; x < 10; ++x) {
        const ValueVoxel v = dut.At(VoxelKey{x, y, z});
        ASSERT_TRUE(std::isfinite(v.value) && std::isfinite(v.confidence));
        ASSERT_GE(v.value, 0.0f);
        ASSERT_LE(v.value, 1.0f + 1e-6f);
        ASSERT_GE(v.confidence, 0.0f);
        ASSERT_LE(v.confidence, 1.0f + 1e-6f);
      }
}

// update_counter moves exactly when a voxel changed; the Reader answers as At() everywhere.
TEST(ValueMap, UpdateCounterAndReaderFollowTheStoredVoxels) {
  const OccupancyMap occupancy(Res(1.0));
  ValueMapOptions options;
  options.unobserved_value = 0.3;
  ValueMap dut(options, 1.0);
  EXPECT_EQ(dut.update_counter(), 0u);
  ASSERT_TRUE(dut.Update(LookAlongX(Vec3d(0.5, 0.5, 0.5), 0.8, 10.0), occupancy).status.ok());
  EXPECT_EQ(dut.update_counter(), 1u);
  ASSERT_TRUE(dut.Update(LookAlongX(Vec3d(-3.5, 2.5, 0.5), 0.1, 6.0), occupancy).status.ok());
  EXPECT_EQ(dut.update_counter(), 2u);
  ValueObservation bad = LookAlongX(Vec3d(0.5, 0.5, 0.5), 1.5, 10.0);
  EXPECT_FALSE(dut.Update(bad, occupancy).status.ok());
  EXPECT_EQ(dut.update_counter(), 2u);  // rejected: nothing changed
  ValueMap::Reader reader(dut);
  int observed = 0;
  for (int z = -6; z < 6; ++z) {
    for (int y = -12; y < 12; ++y) {
      for (int x = -12; x < 12; ++x) {
        const VoxelKey k{x, y, z};
        const ValueVoxel expected = dut.At(k);
        const ValueVoxel got = reader.At(k);
        ASSERT_EQ(got.value, expected.value) << x << " " << y << " " << z;
        ASSERT_EQ(got.confidence, expected.confidence);
        observed += expected.confidence > 0.0f ? 1 : 0;
        if (expected.confidence == 0.0f) {
          ASSERT_EQ(got.value, 0.3f);
        }
      }
    }
  }
  EXPECT_GT(observed, 200);
}

TEST(ValueMap, RejectsBadObservations) {
  const OccupancyMap occupancy(Res(1.0));
  ValueMap dut(ValueMapOptions{}, 1.0);
  ValueObservation o = LookAlongX(Vec3d(0, 0, 0), 1.5, 10.0);
  EXPECT_THAT(dut.Update(o, occupancy).status.message(), ::testing::HasSubstr("value = 1.5"));
  o = LookAlongX(Vec3d(0, 0, 0), 0.5, 0.0);
  EXPECT_THAT(dut.Update(o, occupancy).status.message(), ::testing::HasSubstr("d_max_m = 0"));
  o = LookAlongX(Vec3d(0, 0, 0), 0.5, 10.0);
  o.camera.fx = -1;
  EXPECT_THAT(dut.Update(o, occupancy).status.message(), ::testing::HasSubstr("fx = -1"));
  o = LookAlongX(Vec3d(0, 0, 0), 0.5, 10.0);
  o.X_WC.linear() *= 2.0;
  EXPECT_EQ(dut.Update(o, occupancy).status.code(), StatusCode::kInvalidArgument);
  const OccupancyMap other(Res(0.5));
  EXPECT_EQ(dut.Update(LookAlongX(Vec3d(0, 0, 0), 0.5, 10.0), other).status.code(), StatusCode::kInvalidArgument);
}

TEST(ValueMapOptions, VoxelFactorIsAPowerOfTwoUpToEight) {
  ValueMapOptions o;
  for (int f : {1, 2, 4, 8}) {
    o.voxel_factor = f;
    EXPECT_EQ(o.Validate(), "") << f;
  }
  for (int f : {0, 3, 16, -4}) {
    o.voxel_factor = f;
    EXPECT_THAT(o.Validate(), ::testing::HasSubstr("voxel_factor = " + std::to_string(f))) << f;
  }
}

// Value voxels four occupancy voxels wide: every key-grid voxel inside one reads that voxel.
TEST(ValueMap, CoarseVoxelsAreReadThroughTheKeyGrid) {
  const OccupancyMap occupancy(Res(0.5));
  ValueMapOptions o;
  o.voxel_factor = 4;
  ValueMap dut(o, 0.5);
  EXPECT_DOUBLE_EQ(dut.geometry().resolution_m(), 0.5);
  EXPECT_DOUBLE_EQ(dut.storage_geometry().resolution_m(), 2.0);
  ASSERT_TRUE(dut.Update(LookAlongX(Vec3d(1.0, 1.0, 1.0), 0.6, 20.0), occupancy).status.ok());
  // Stored voxel (3, 0, 0) spans x in [6, 8): key-grid voxels 12..15 along x (and -3 .. 0 at the
  // negative side of voxel (-1, ...), floor division).
  const ValueVoxel stored = dut.At(VoxelKey{12, 0, 0});
  EXPECT_NEAR(stored.value, 0.6, 1e-6);
  EXPECT_NEAR(stored.confidence, 1.0 - 6.0 / 20.0, 1e-6);  // its centre (7, 1, 1) is 6 m away
  for (int x = 12; x < 16; ++x) {
    for (int y = 0; y < 4; ++y) EXPECT_EQ(dut.At(VoxelKey{x, y, 3}).confidence, stored.confidence) << x << "," << y;
  }
  EXPECT_NE(dut.At(VoxelKey{16, 0, 0}).confidence, stored.confidence);
  int visited = 0;
  dut.ForEachObserved([&](const VoxelKey& k, const ValueVoxel&) {
    ++visited;
    EXPECT_GE(k.x, -1);  // storage keys: x spans 20 m / 2 m, never the key grid's 40
    EXPECT_LE(k.x, 11);
  });
  EXPECT_GT(visited, 50);
}

// Occlusion by the keyframe's own depth image: a surface 4 m ahead across the left half of the
// image hides what lies behind it there; the right half (sky, depth 0) hides nothing.
TEST(ValueMap, DepthOcclusionUsesTheKeyframesDepthImage) {
  const OccupancyMap occupancy(Res(0.5));
  ValueMapOptions o;
  o.occlusion = ValueOcclusion::kDepth;
  o.occlusion_margin_voxels = 1.0;
  ValueMap dut(o, 0.5);
  ValueObservation obs = LookAlongX(Vec3d(0.25, 0.25, 0.25), 0.7, 15.0);
  std::vector<float> depth(static_cast<std::size_t>(obs.camera.width) * obs.camera.height, 0.0f);
  for (int v = 0; v < obs.camera.height; ++v) {
    for (int u = 0; u < obs.camera.width / 2; ++u) depth[static_cast<std::size_t>(v) * obs.camera.width + u] = 4.0f;
  }
  EXPECT_EQ(dut.Update(obs, occupancy).status.code(), StatusCode::kInvalidArgument);  // no depth given
  obs.depth_m = depth;
  const auto r = dut.Update(obs, occupancy);
  ASSERT_TRUE(r.status.ok()) << r.status.ToString();
  EXPECT_EQ(r.occlusion_rays, 0);
  EXPECT_GT(r.voxels_occluded, 100);
  // Camera axes: x right, so the image's left half looks to the world's +y (yaw 0 looks along +x).
  EXPECT_GT(dut.Confidence(Vec3d(3.0, 1.0, 0.25)), 0.0);   // in front of the surface
  EXPECT_EQ(dut.Confidence(Vec3d(8.0, 3.0, 0.25)), 0.0);   // behind it
  EXPECT_GT(dut.Confidence(Vec3d(8.0, -3.0, 0.25)), 0.0);  // under the sky half
  EXPECT_GT(dut.Confidence(Vec3d(12.0, -2.0, 0.25)), 0.0);
}

TEST(ValueMap, RankRegionIsTheAurocOfTheRegionsValues) {
  const OccupancyMap occupancy(Res(1.0));
  ValueMap dut(ValueMapOptions{}, 1.0);
  const Aabb region(Vec3d(20, -2, -2), Vec3d(22, 2, 2));
  EXPECT_FALSE(RankRegion(dut, region, 1.0).auroc.has_value());  // nothing observed
  // Low everywhere from far back, then high from a camera that sees only around the region.
  ASSERT_TRUE(dut.Update(LookAlongX(Vec3d(0.5, 0.5, 0.5), 0.2, 15.0), occupancy).status.ok());
  EXPECT_FALSE(RankRegion(dut, region, 1.0).auroc.has_value());  // the region is beyond d_max
  ASSERT_TRUE(dut.Update(LookAlongX(Vec3d(16.5, 0.5, 0.5), 0.9, 10.0), occupancy).status.ok());
  const ValueRanking r = RankRegion(dut, region, 1.0);
  ASSERT_TRUE(r.auroc.has_value());
  EXPECT_GT(r.inside, 10);
  EXPECT_GT(r.outside, r.inside);
  // Every region voxel has only the 0.9 view; outside, voxels seen by both lie below it, and
  // voxels seen only by the second camera tie with the region's.
  EXPECT_GT(*r.auroc, 0.6);
  EXPECT_LE(*r.auroc, 1.0);
  // The same map ranks a region only the first (0.2) camera saw below everything else.
  const ValueRanking low = RankRegion(dut, Aabb(Vec3d(3, -1, -1), Vec3d(4, 1, 1)), 0.5);
  ASSERT_TRUE(low.auroc.has_value());
  EXPECT_LT(*low.auroc, 0.45);  // ties with the other 0.2 voxels count half: ~0.5 * 2600 / 3400

  // RankWhere takes any region: the same box as a predicate gives the same ranking.
  const ValueRanking same = RankWhere(dut, [&](const Vec3d& c) {
    const Vec3d q = c.cwiseMax(region.min).cwiseMin(region.max);
    return (c - q).norm() <= 1.0;
  });
  ASSERT_TRUE(same.auroc.has_value());
  EXPECT_DOUBLE_EQ(*same.auroc, *r.auroc);
  EXPECT_EQ(same.inside, r.inside);
  // Everything beyond x = 16 m was seen only by the 0.9 camera: it outranks the rest.
  const ValueRanking ahead = RankWhere(dut, [](const Vec3d& c) { return c.x() > 16.0; });
  ASSERT_TRUE(ahead.auroc.has_value());
  EXPECT_GT(*ahead.auroc, 0.9);
  EXPECT_FALSE(RankWhere(dut, [](const Vec3d&) { return true; }).auroc.has_value());  // nothing outside
}

}  // namespace
}  // namespace airhunt::map
