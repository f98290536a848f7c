#include "airhunt/mission/world_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace airhunt::mission {
namespace {

WorldModelOptions Options() {
  WorldModelOptions o;
  o.frontiers.flight_volume_min_m = {-30.0, -30.0, 0.0};
  o.frontiers.flight_volume_max_m = {30.0, 30.0, 20.0};
  return o;
}

// A ring of returns from a wall 6 m around the origin at 3 m height, plus no-return rays.
map::Scan RingScan(const Vec3f& origin) {
  map::Scan scan;
  scan.origin_W = origin;
  scan.max_range_m = 10.0f;
  for (int i = 0; i < 360; ++i) {
    const float a = static_cast<float>(i) * 3.14159265f / 180.0f;
    for (const float dz : {-1.0f, 0.0f, 1.0f}) {
      scan.points_W.push_back(origin + Vec3f(6.0f * std::cos(a), 6.0f * std::sin(a), dz));
    }
  }
  return scan;
}

TEST(WorldModel, AScanUpdatesTheOccupancyTheFrontiersAndTheEsdfTogether) {
  WorldModel dut(Options());
  const Vec3f origin(0.0f, 0.0f, 3.0f);
  const WorldModelUpdate u = dut.Integrate(RingScan(origin), origin.cast<double>(), nullptr);
  ASSERT_TRUE(u.ok()) << u.status.ToString();
  EXPECT_STREQ(u.failed_stage, "");
  EXPECT_EQ(dut.occupancy().State(Vec3d(6.0, 0.0, 3.0)), map::VoxelState::kOccupied);
  EXPECT_EQ(dut.occupancy().State(Vec3d(3.0, 0.0, 3.0)), map::VoxelState::kFree);
  EXPECT_GT(dut.frontiers().NumFrontiers(), 0u);  // the free disc's rim borders unknown space
  EXPECT_EQ(dut.frontiers().map_update(), dut.occupancy().update_counter());
  // The ESDF knows the wall: 6 m away from the origin, about 1 m from a point 5 m out.
  EXPECT_LT(dut.esdf().Distance(Vec3d(5.0, 0.0, 3.0)), 1.5);
  EXPECT_TRUE(dut.status().ok());
}

// (void)map::IntegrateScan dropped this: a scan the map rejects is an error the caller sees
// (and keeps seeing: the maps are suspect from then on), and the later stages do not run.
TEST(WorldModel, AScanTheMapRejectsIsAnErrorNotDropped) {
  WorldModel dut(Options());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  map::Scan bad = RingScan(Vec3f(0.0f, 0.0f, 3.0f));
  bad.origin_W = Vec3f(nan, 0.0f, 3.0f);
  const WorldModelUpdate u = dut.Integrate(bad, Vec3d(0.0, 0.0, 3.0), nullptr);
  EXPECT_FALSE(u.ok());
  EXPECT_STREQ(u.failed_stage, "occupancy");
  EXPECT_EQ(u.status.code(), StatusCode::kInvalidArgument) << u.status.ToString();
  EXPECT_FALSE(dut.status().ok());
  EXPECT_NE(dut.status().ToString().find("world model: occupancy"), std::string::npos) << dut.status().ToString();
  EXPECT_EQ(dut.frontiers().NumFrontiers(), 0u);
  // A good scan afterwards is integrated, but the failure stays reported.
  const WorldModelUpdate good = dut.Integrate(RingScan(Vec3f(0.0f, 0.0f, 3.0f)), Vec3d(0.0, 0.0, 3.0), nullptr);
  EXPECT_TRUE(good.ok());
  EXPECT_FALSE(dut.status().ok());
}

TEST(WorldModelOptions, ValidateNamesTheSection) {
  WorldModelOptions o = Options();
  o.frontiers.flight_volume_min_m = {10.0, 0.0, 0.0};
  o.frontiers.flight_volume_max_m = {0.0, 1.0, 1.0};
  EXPECT_EQ(o.Validate().rfind("frontiers.", 0), 0u) << o.Validate();
  EXPECT_THROW(WorldModel{o}, std::invalid_argument);
}

}  // namespace
}  // namespace airhunt::mission
