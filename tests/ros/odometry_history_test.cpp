#include "airhunt/ros/odometry_history.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "airhunt/ros/conversions.hpp"

namespace airhunt::ros1 {
namespace {

using ::testing::HasSubstr;

mission::VehicleState At(double t_s, const Vec3d& p_W, double yaw_rad = 0.0, const Vec3d& v_W = Vec3d::Zero()) {
  mission::VehicleState s;
  s.t_s = t_s;
  s.p_W = p_W;
  s.v_W = v_W;
  s.yaw_rad = yaw_rad;
  return s;
}

// A drone climbing at 4 m/s, odometry at 100 Hz from stamp 1.00 to 1.50 s (z 2 m to 4 m).
OdometryHistory Climbing() {
  OdometryHistory h;
  for (int i = 0; i <= 50; ++i) {
    const double t = 0.01 * i;
    h.Add(1.0 + t, At(t, Vec3d(0.0, 0.0, 2.0 + 4.0 * t), 0.0, Vec3d(0.0, 0.0, 4.0)));
  }
  return h;
}

TEST(OdometryHistoryTest, StateAtAStampBetweenSamplesIsInterpolated) {
  const OdometryHistory dut = Climbing();
  const std::optional<mission::VehicleState> s = dut.At(1.255);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->p_W.z(), 3.02, 1e-9);
  EXPECT_NEAR(s->v_W.z(), 4.0, 1e-9);
  EXPECT_NEAR(s->t_s, 0.255, 1e-9);
}

TEST(OdometryHistoryTest, YawIsInterpolatedAlongTheShorterArc) {
  OdometryHistory dut;
  dut.Add(1.0, At(0.0, Vec3d::Zero(), M_PI - 0.1));
  dut.Add(1.1, At(0.1, Vec3d::Zero(), -M_PI + 0.1));
  const std::optional<mission::VehicleState> s = dut.At(1.05);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(std::abs(s->yaw_rad), M_PI, 1e-9);  // through +-pi, not through 0
}

TEST(OdometryHistoryTest, StampsFarFromEverySampleHaveNoState) {
  const OdometryHistory dut = Climbing();
  EXPECT_TRUE(dut.At(1.5 + 0.09).has_value());  // just after the newest: the newest
  EXPECT_FALSE(dut.At(1.5 + 0.2).has_value());
  EXPECT_FALSE(dut.At(1.0 - 0.2).has_value());
  EXPECT_FALSE(OdometryHistory().At(1.0).has_value());
  OdometryHistory gap;
  gap.Add(1.0, At(0.0, Vec3d::Zero()));
  gap.Add(2.0, At(1.0, Vec3d::Ones()));  // one second without odometry in between
  EXPECT_FALSE(gap.At(1.5).has_value());
}

TEST(OdometryHistoryTest, OutOfOrderSamplesAreKeptInStampOrderAndOldOnesDropped) {
  OdometryHistoryOptions options;
  options.span_s = 1.0;
  OdometryHistory dut(options);
  dut.Add(1.0, At(0.0, Vec3d(0, 0, 0)));
  dut.Add(1.2, At(0.2, Vec3d(0, 0, 2)));
  dut.Add(1.1, At(0.1, Vec3d(0, 0, 1)));  // delivered late
  EXPECT_NEAR(dut.At(1.15)->p_W.z(), 1.5, 1e-9);
  dut.Add(2.15, At(1.15, Vec3d(0, 0, 5)));
  EXPECT_EQ(dut.size(), 2u);  // 1.0 and 1.1 are more than 1 s behind 2.15
}

TEST(OdometryHistoryTest, AccelerationIsTheVelocityDifferencedWithThePreviousSample) {
  OdometryHistory dut;
  EXPECT_EQ(dut.AccelerationAt(1.0, Vec3d(1, 0, 0)), Vec3d::Zero());  // nothing to difference with
  dut.Add(1.00, At(0.00, Vec3d::Zero(), 0.0, Vec3d(0.0, 1.0, 0.0)));
  const Vec3d a = dut.AccelerationAt(1.01, Vec3d(0.0, 1.02, -0.01));
  EXPECT_NEAR((a - Vec3d(0.0, 2.0, -1.0)).norm(), 0.0, 1e-9);
  EXPECT_EQ(dut.AccelerationAt(1.5, Vec3d(0.0, 9.0, 0.0)), Vec3d::Zero());  // 0.5 s gap: unknown
  EXPECT_EQ(dut.AccelerationAt(1.0, Vec3d(0.0, 9.0, 0.0)), Vec3d::Zero());  // same stamp again
}

TEST(OdometryHistoryTest, CoversAStampOnceOdometryAtOrAfterItArrived) {
  const OdometryHistory dut = Climbing();
  EXPECT_TRUE(dut.Covers(1.2));
  EXPECT_TRUE(dut.Covers(1.5));
  EXPECT_FALSE(dut.Covers(1.505));  // a cloud stamped after the newest odometry: wait for it
  EXPECT_FALSE(OdometryHistory().Covers(0.0));
}

TEST(OdometryHistoryTest, InvalidOptionsThrowNamingTheField) {
  OdometryHistoryOptions options;
  options.max_gap_s = -1.0;
  EXPECT_THAT([&] { OdometryHistory dut(options); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("max_gap_s = -1")));
}

// Regression (issue 22): the node took a cloud's origin from the latest odometry. When the node
// runs behind (two busy cores: 9-15 cm in the ci suite's neighborhood-00, measured from the bag),
// every ray of the scan started where the vehicle was later, not where the LiDAR was.
TEST(ScanAtStampTest, OriginIsWhereTheVehicleWasAtTheCloudsStamp) {
  const OdometryHistory odometry = Climbing();  // newest sample: z = 4 m at stamp 1.5
  map::Scan taken;                               // taken at stamp 1.1, z = 2.4 m
  taken.origin_W = Vec3f(0.0f, 0.0f, 2.4f);
  taken.points_W = {Vec3f(5.0f, 0.0f, 2.4f), Vec3f(0.0f, 0.0f, 13.4f)};
  msg::PointCloud2 cloud = PointCloud2FromScan(taken, ::ros::Time(1.1));
  Result<map::Scan> dut = ScanAtStamp(cloud, odometry, 10.0f);
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  EXPECT_NEAR((dut->origin_W - taken.origin_W).norm(), 0.0f, 1e-5f);
  ASSERT_EQ(dut->points_W.size(), 2u);
  // The upward no-return ray ends 11 m from the sensor: beyond the 10 m range from the true
  // origin (free space, no hit); from the latest odometry's origin (1.6 m higher) it would be a
  // return 9.4 m above, an obstacle in the sky.
  EXPECT_GT((dut->points_W[1] - dut->origin_W).norm(), dut->max_range_m);
}

TEST(ScanAtStampTest, CloudWithoutOdometryAtItsStampIsRejectedNamingTheStamp) {
  const OdometryHistory odometry = Climbing();
  map::Scan taken;
  taken.points_W = {Vec3f(1.0f, 0.0f, 0.0f)};
  Result<map::Scan> dut = ScanAtStamp(PointCloud2FromScan(taken, ::ros::Time(3.0)), odometry, 10.0f);
  ASSERT_FALSE(dut.ok());
  EXPECT_THAT(dut.status().message(), HasSubstr("header.stamp = 3.000 s"));
}

// ros-demo --test publishes an empty cloud stamped 0, long before any odometry: the rejection
// must name the cloud's fault (what an operator fixes), not the missing odometry.
TEST(ScanAtStampTest, EmptyCloudIsRejectedAsEmptyWhateverItsStamp) {
  const OdometryHistory odometry = Climbing();
  msg::PointCloud2 empty;
  empty.header.frame_id = kMapFrame;
  Result<map::Scan> dut = ScanAtStamp(empty, odometry, 10.0f);
  ASSERT_FALSE(dut.ok());
  EXPECT_THAT(dut.status().message(), HasSubstr("empty cloud"));
}

}  // namespace
}  // namespace airhunt::ros1
