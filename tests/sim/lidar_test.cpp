#include "airhunt/sim/lidar.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <stdexcept>

#include "airhunt/world/mesh_builder.hpp"

namespace airhunt::sim {
namespace {

using world::LabelOf;
using world::Paint;
using world::SurfaceClass;

world::Scene GroundAndWall() {
  world::Scene s;
  s.size_x_m = s.size_y_m = 100.0;
  s.flight_volume = {Vec2d(-50, -50), Vec2d(50, 50), 0.5, 30.0};
  world::AddGroundRect(&s.mesh, -50, -50, 50, 50, 0.0, Paint{LabelOf(SurfaceClass::kRoad), 0, {}});
  const auto id = s.NewInstance(LabelOf(SurfaceClass::kBuilding));
  world::AddBox(&s.mesh, Vec3d(5.5, 0, 0), 0.0, Vec3d(1, 40, 10), Paint{LabelOf(SurfaceClass::kBuilding), id, {}});
  return s;
}

TEST(LidarTest, PatternsHaveTheConfiguredCountAndElevationBand) {
  LidarOptions o;
  o.rays_per_scan = 5000;
  const auto dirs = LidarDirections_B(o, 0);
  ASSERT_EQ(dirs.size(), 5000u);
  for (const Vec3f& d : dirs) {
    EXPECT_NEAR(d.norm(), 1.0f, 1e-5f);
    const double el = std::asin(d.z()) * 180.0 / kPi;
    EXPECT_GE(el, o.min_elevation_deg - 1e-3);
    EXPECT_LE(el, o.max_elevation_deg + 1e-3);
  }
  o.pattern = LidarPattern::kSpinning;
  o.beams = 16;
  o.rays_per_scan = 16 * 360;
  const auto spin = LidarDirections_B(o, 0);
  EXPECT_EQ(spin.size(), 16u * 360u);
  EXPECT_NEAR(std::asin(spin.front().z()) * 180.0 / kPi, o.min_elevation_deg, 1e-3);
  EXPECT_NEAR(std::asin(spin.back().z()) * 180.0 / kPi, o.max_elevation_deg, 1e-3);
}

TEST(LidarTest, NonRepetitivePatternChangesFromScanToScan) {
  LidarOptions o;
  o.rays_per_scan = 1000;
  const auto a = LidarDirections_B(o, 0), b = LidarDirections_B(o, 1), a2 = LidarDirections_B(o, 0);
  EXPECT_EQ(a, a2);
  int same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) same += (a[i] - b[i]).norm() < 1e-4f ? 1 : 0;
  EXPECT_EQ(same, 0);
  // Covers all azimuth quadrants.
  int quadrant[4] = {0, 0, 0, 0};
  for (const Vec3f& d : a) ++quadrant[(d.x() >= 0 ? 0 : 1) + (d.y() >= 0 ? 0 : 2)];
  for (int q : quadrant) EXPECT_GT(q, 150);
}

TEST(LidarTest, PointsLieWithinRangeAndCarryLabels) {
  const world::Scene scene = GroundAndWall();
  const auto caster = std::move(world::RayCaster::Create(scene)).value();
  LidarOptions o;
  o.rays_per_scan = 4000;
  // Low enough (0.8 m) that the lowest beams (-7°) reach the ground within 10 m.
  const PoseYaw pose{Vec3d(0, 0, 0.8), 0.0};
  const LidarScan scan = SimulateLidar(*caster, pose, o, 3, 1.25);
  EXPECT_EQ(scan.rays_cast, 4000);
  EXPECT_DOUBLE_EQ(scan.t_s, 1.25);
  ASSERT_GT(scan.points_W.size(), 500u);
  ASSERT_EQ(scan.points_W.size(), scan.class_ids.size());
  ASSERT_EQ(scan.points_W.size(), scan.instance_ids.size());
  int wall = 0, ground = 0;
  for (std::size_t i = 0; i < scan.points_W.size(); ++i) {
    const Vec3d p = scan.points_W[i].cast<double>();
    EXPECT_LE((p - pose.p_W).norm(), o.range_m + 1e-3);
    if (scan.class_ids[i] == LabelOf(SurfaceClass::kBuilding)) {
      EXPECT_NEAR(p.x(), 5.0, 1e-3) << "wall face at x = 5";
      EXPECT_EQ(scan.instance_ids[i], 1u);
      ++wall;
    } else {
      EXPECT_EQ(scan.class_ids[i], LabelOf(SurfaceClass::kRoad));
      EXPECT_NEAR(p.z(), 0.0, 1e-3);
      ++ground;
    }
  }
  EXPECT_GT(wall, 0);
  EXPECT_GT(ground, 0);
  // Nothing on the ground beyond the range: downward rays reach the ground only within
  // sqrt(range² - 0.8²) horizontally.
  for (std::size_t i = 0; i < scan.points_W.size(); ++i) {
    if (scan.class_ids[i] == LabelOf(SurfaceClass::kRoad)) {
      EXPECT_LE(scan.points_W[i].head<2>().norm(), std::sqrt(100.0 - 0.64) + 1e-3);
    }
  }
}

TEST(LidarTest, YawRotatesThePattern) {
  const world::Scene scene = GroundAndWall();
  const auto caster = std::move(world::RayCaster::Create(scene)).value();
  LidarOptions o;
  o.rays_per_scan = 2000;
  o.min_elevation_deg = -1.0;
  o.max_elevation_deg = 1.0;
  o.range_m = 8.0;
  // Horizontal rays only reach the wall at x = 5; rotating the body must not change that.
  for (double yaw : {0.0, 1.0, -2.0}) {
    const LidarScan scan = SimulateLidar(*caster, PoseYaw{Vec3d(0, 0, 2), yaw}, o, 0, 0.0);
    ASSERT_FALSE(scan.points_W.empty());
    for (const Vec3f& p : scan.points_W) EXPECT_NEAR(p.x(), 5.0f, 1e-3f);
  }
}

TEST(LidarTest, NoiseNeedsAnRngAndKeepsPointsInRange) {
  const world::Scene scene = GroundAndWall();
  const auto caster = std::move(world::RayCaster::Create(scene)).value();
  LidarOptions o;
  o.rays_per_scan = 500;
  o.range_noise_m = 0.05;
  EXPECT_THROW((void)SimulateLidar(*caster, PoseYaw{Vec3d(0, 0, 2), 0}, o, 0, 0.0), std::invalid_argument);
  Rng rng(1);
  const LidarScan scan = SimulateLidar(*caster, PoseYaw{Vec3d(0, 0, 2), 0}, o, 0, 0.0, &rng);
  for (const Vec3f& p : scan.points_W) EXPECT_LE((p.cast<double>() - Vec3d(0, 0, 2)).norm(), o.range_m + 1e-4);
  o.range_m = -1;
  EXPECT_NE(o.Validate().find("range_m = -1"), std::string::npos);
}

TEST(LidarTest, NoisyRangeIsExactWithoutNoiseAndGaussianWithIt) {
  LidarOptions o;
  EXPECT_EQ(NoisyRange(4.25f, o, nullptr), std::optional<float>(4.25f));
  o.range_noise_m = 0.1;
  EXPECT_THROW((void)NoisyRange(4.0f, o, nullptr), std::invalid_argument);
  Rng rng(7);
  double sum = 0.0, sum_sq = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const std::optional<float> t = NoisyRange(5.0f, o, &rng);
    ASSERT_TRUE(t.has_value());
    sum += *t - 5.0;
    sum_sq += (*t - 5.0) * (*t - 5.0);
  }
  EXPECT_NEAR(sum / n, 0.0, 0.005);
  EXPECT_NEAR(std::sqrt(sum_sq / n), 0.1, 0.005);
  // Returns the noise pushes outside [min_range_m, range_m] are lost.
  int lost = 0;
  for (int i = 0; i < 1000; ++i) lost += NoisyRange(static_cast<float>(o.range_m), o, &rng).has_value() ? 0 : 1;
  EXPECT_GT(lost, 400);
  EXPECT_LT(lost, 600);
}

// Regression (issue 23): sim.lidar.rate_hz: 1e9 never finished (work per simulated second is
// rate x rays); rates and rays per second are bounded.
TEST(LidarTest, RateIsBounded) {
  LidarOptions o;
  o.rate_hz = 1e9;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("rate_hz = 1e+09: must be in (0, 100]"));
  o.rate_hz = 100.0;
  o.rays_per_scan = 2000000;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("rate_hz x rays_per_scan = 100 x 2000000 must be at most"));
  o.rays_per_scan = 40000;
  EXPECT_EQ(o.Validate(), "");
}

TEST(LidarTest, OptionsLoadFromYaml) {
  LidarOptions o;
  ASSERT_TRUE(LoadOptionsFromYaml("pattern: spinning\nbeams: 32\nrays_per_scan: 3200\n", "lidar.yaml", &o).ok());
  EXPECT_EQ(o.pattern, LidarPattern::kSpinning);
  EXPECT_EQ(o.beams, 32);
  EXPECT_FALSE(LoadOptionsFromYaml("pattern: wobbly\n", "lidar.yaml", &o).ok());
}

}  // namespace
}  // namespace airhunt::sim
