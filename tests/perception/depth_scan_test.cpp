#include "airhunt/perception/depth_scan.hpp"

#include <gtest/gtest.h>

#include "airhunt/map/occupancy_map.hpp"
#include "test_frames.hpp"

namespace airhunt::perception {
namespace {

using testing::FlatFrame;

TEST(DepthScan, StridedPixelsBecomeWorldPointsFromTheCameraCentre) {
  const CameraFrame frame = FlatFrame(12, 6, 8.0f, Vec3d(1, 2, 3));
  DepthScanOptions o;
  o.stride_px = 3;
  const map::Scan scan = DepthScan(frame, o);
  EXPECT_EQ(scan.points_W.size(), 4u * 2u) << "columns 1, 4, 7, 10 and rows 1, 4";
  EXPECT_TRUE(scan.origin_W.isApprox(Vec3f(1, 2, 3)));
  EXPECT_FLOAT_EQ(scan.max_range_m, 25.0f);
  for (const Vec3f& p : scan.points_W) EXPECT_NEAR(p.x(), 1.0 + 8.0, 1e-4) << "z-depth 8 m along +x";
  o.stride_px = 1;
  EXPECT_EQ(DepthScan(frame, o).points_W.size(), 72u);
}

TEST(DepthScan, PixelsWithoutDepthAreNoEvidence) {
  CameraFrame frame = FlatFrame(4, 4, 0.0f);  // all sky
  DepthScanOptions o;
  o.stride_px = 1;
  EXPECT_TRUE(DepthScan(frame, o).points_W.empty()) << "sky clears nothing";
  frame.depth_m[5] = 6.0f;
  EXPECT_EQ(DepthScan(frame, o).points_W.size(), 1u);
}

TEST(DepthScan, ReturnsBeyondTheRangeClearTheRayButMarkNoHit) {
  map::OccupancyMap near_map{map::OccupancyOptions{}};
  map::OccupancyMap far_map{map::OccupancyOptions{}};
  DepthScanOptions o;
  o.stride_px = 1;
  o.range_m = 10.0;
  const map::ScanIntegrationResult near =
      map::IntegrateScan(DepthScan(FlatFrame(1, 1, 6.0f, Vec3d(0, 0.2, 10.2)), o), &near_map);
  const map::ScanIntegrationResult far =
      map::IntegrateScan(DepthScan(FlatFrame(1, 1, 40.0f, Vec3d(0, 0.2, 10.2)), o), &far_map);
  EXPECT_EQ(near.points_hit, 1) << "one pixel, on the optical axis";
  EXPECT_EQ(near_map.State(Vec3d(6.0, 0.2, 10.2)), map::VoxelState::kOccupied);
  EXPECT_EQ(far.points_hit, 0);
  EXPECT_EQ(far.points_truncated, 1);
  EXPECT_EQ(far_map.State(Vec3d(5.0, 0.2, 10.2)), map::VoxelState::kFree) << "cleared up to the range";
  EXPECT_EQ(far_map.State(Vec3d(20.0, 0.2, 10.2)), map::VoxelState::kUnknown) << "nothing beyond the range";
}

TEST(DepthScanOptions, ValidateNamesTheField) {
  DepthScanOptions o;
  EXPECT_EQ(o.Validate(), "");
  EXPECT_FALSE(o.enabled) << "off by default: the paper maps from the LiDAR only";
  o.stride_px = 0;
  EXPECT_NE(o.Validate().find("stride_px = 0"), std::string::npos);
  o = DepthScanOptions{};
  o.range_m = std::nan("");
  EXPECT_NE(o.Validate().find("range_m"), std::string::npos);
}

}  // namespace
}  // namespace airhunt::perception
