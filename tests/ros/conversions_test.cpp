#include "airhunt/ros/conversions.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "airhunt/ros/topic_detector.hpp"

namespace airhunt::ros1 {
namespace {

using ::testing::HasSubstr;

msg::Odometry GoodOdometry() {
  mission::VehicleState s;
  s.p_W = {1.0, 2.0, 3.0};
  s.v_W = {0.0, 1.0, 0.0};
  s.yaw_rad = 0.5 * M_PI;
  return OdometryFromVehicleState(s, ::ros::Time(10.0));
}

TEST(OdometryTest, RoundTripKeepsPoseYawAndWorldVelocity) {
  Result<mission::VehicleState> dut = VehicleStateFromOdometry(GoodOdometry(), 3.0);
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  EXPECT_NEAR((dut->p_W - Vec3d(1, 2, 3)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(dut->yaw_rad, 0.5 * M_PI, 1e-12);
  // The twist is in base_link (facing +y): forward 1 m/s there is +y in the world.
  EXPECT_NEAR((dut->v_W - Vec3d(0, 1, 0)).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(dut->t_s, 3.0);
}

TEST(OdometryTest, NanPositionIsRejectedNamingTheField) {
  msg::Odometry m = GoodOdometry();
  m.pose.pose.position.y = std::numeric_limits<double>::quiet_NaN();
  Result<mission::VehicleState> dut = VehicleStateFromOdometry(m, 0.0);
  ASSERT_FALSE(dut.ok());
  EXPECT_THAT(dut.status().message(), HasSubstr("pose.pose.position"));
}

TEST(OdometryTest, ZeroQuaternionAndForeignFrameAreRejected) {
  msg::Odometry m = GoodOdometry();
  m.pose.pose.orientation = msg::Quaternion();
  m.pose.pose.orientation.w = 0.0;
  EXPECT_THAT(VehicleStateFromOdometry(m, 0.0).status().message(), HasSubstr("orientation"));
  m = GoodOdometry();
  m.header.frame_id = "camera_init";
  EXPECT_THAT(VehicleStateFromOdometry(m, 0.0).status().message(), HasSubstr("frame_id"));
}

TEST(PointCloudTest, ScanRoundTripsThroughPointCloud2) {
  map::Scan scan;
  scan.points_W = {Vec3f(1, 2, 3), Vec3f(-4, 5, 0.5f)};
  const msg::PointCloud2 msg = PointCloud2FromScan(scan, ::ros::Time(1.0));
  Result<map::Scan> dut = ScanFromPointCloud2(msg, Vec3d(0, 0, 1), 10.0f);
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  ASSERT_EQ(dut->points_W.size(), 2u);
  EXPECT_EQ(dut->points_W[1], Vec3f(-4, 5, 0.5f));
  EXPECT_EQ(dut->origin_W, Vec3f(0, 0, 1));
  EXPECT_FLOAT_EQ(dut->max_range_m, 10.0f);
}

TEST(PointCloudTest, EmptyCloudIsRejected) {
  const msg::PointCloud2 msg = PointCloud2FromScan(map::Scan{}, ::ros::Time(1.0));
  EXPECT_THAT(ScanFromPointCloud2(msg, Vec3d::Zero(), 10.0f).status().message(), HasSubstr("empty cloud"));
}

TEST(PointCloudTest, MissingFieldShortDataAndAllNanAreRejected) {
  map::Scan scan;
  scan.points_W = {Vec3f(1, 2, 3)};
  msg::PointCloud2 msg = PointCloud2FromScan(scan, ::ros::Time(1.0));
  msg::PointCloud2 no_z = msg;
  no_z.fields.pop_back();
  EXPECT_THAT(ScanFromPointCloud2(no_z, Vec3d::Zero(), 10.0f).status().message(), HasSubstr("no 'z'"));
  msg::PointCloud2 short_data = msg;
  short_data.data.resize(4);
  EXPECT_THAT(ScanFromPointCloud2(short_data, Vec3d::Zero(), 10.0f).status().message(), HasSubstr("data"));
  map::Scan nan_scan;
  nan_scan.points_W = {Vec3f(std::nanf(""), 0, 0)};
  int skipped = 0;
  EXPECT_THAT(ScanFromPointCloud2(PointCloud2FromScan(nan_scan, ::ros::Time(1.0)), Vec3d::Zero(), 10.0f, &skipped)
                  .status().message(), HasSubstr("finite"));
  EXPECT_EQ(skipped, 1);
}

perception::CameraFrame SmallFrame() {
  perception::CameraFrame f;
  f.camera = "front";
  f.intrinsics = map::PinholeCamera::FromFov(4, 3, 0.5 * M_PI, M_PI / 3.0);
  f.depth_m = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 0};
  for (int i = 0; i < 12 * 3; ++i) f.rgb.push_back(static_cast<std::uint8_t>(i));
  perception::FrameLabels l;
  for (std::uint32_t i = 0; i < 12; ++i) {
    l.class_ids.push_back(i % 3);
    l.instance_ids.push_back(i == 5 ? 77 : 0);
  }
  f.labels = l;
  return f;
}

TEST(ImageTest, FrameRoundTripsThroughImageDepthInfoAndLabels) {
  const perception::CameraFrame in = SmallFrame();
  const CameraMessages m = MessagesFromCameraFrame(in, "front_optical", ::ros::Time(2.0));
  ASSERT_TRUE(m.labels.has_value());
  Result<perception::CameraFrame> dut =
      CameraFrameFromImages("front", 1.0, m.rgb, m.depth, m.info, Iso3d::Identity(), &*m.labels);
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  EXPECT_EQ(dut->rgb, in.rgb);
  EXPECT_EQ(dut->depth_m, in.depth_m);
  EXPECT_EQ(dut->labels->instance_ids, in.labels->instance_ids);
  EXPECT_EQ(dut->labels->class_ids, in.labels->class_ids);
  EXPECT_DOUBLE_EQ(dut->intrinsics.fx, in.intrinsics.fx);
}

TEST(ImageTest, WrongEncodingAndWrongSizeAreRejected) {
  CameraMessages m = MessagesFromCameraFrame(SmallFrame(), "front_optical", ::ros::Time(2.0));
  msg::Image mono = m.rgb;
  mono.encoding = "mono8";
  EXPECT_THAT(CameraFrameFromImages("front", 0, mono, m.depth, m.info, Iso3d::Identity()).status().message(),
              HasSubstr("image.encoding"));
  msg::Image narrow = m.depth;
  narrow.width = 3;
  EXPECT_THAT(CameraFrameFromImages("front", 0, m.rgb, narrow, m.info, Iso3d::Identity()).status().message(),
              HasSubstr("camera_info says"));
  msg::Image truncated = m.rgb;
  truncated.data.resize(5);
  EXPECT_THAT(CameraFrameFromImages("front", 0, truncated, m.depth, m.info, Iso3d::Identity()).status().message(),
              HasSubstr("image.data"));
}

TEST(ImageTest, BgrIsSwappedAndMillimetreDepthScaled) {
  CameraMessages m = MessagesFromCameraFrame(SmallFrame(), "front_optical", ::ros::Time(2.0));
  m.rgb.encoding = "bgr8";
  msg::Image mm = m.depth;
  mm.encoding = "16UC1";
  mm.step = 4 * 2;
  mm.data.assign(4 * 3 * 2, 0);
  const std::uint16_t v = 2500;
  std::memcpy(mm.data.data(), &v, 2);
  Result<perception::CameraFrame> dut = CameraFrameFromImages("front", 0, m.rgb, mm, m.info, Iso3d::Identity());
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  EXPECT_EQ(dut->rgb[0], 2);
  EXPECT_EQ(dut->rgb[2], 0);
  EXPECT_FLOAT_EQ(dut->depth_m[0], 2.5f);
  EXPECT_FLOAT_EQ(dut->depth_m[1], 0.0f);
}

TEST(DetectionsTest, JsonRoundTripAndErrorsNameTheField) {
  DetectionsMessage in;
  in.camera = "left";
  in.stamp_s = 12.5;
  perception::Detection d;
  d.category = "car";
  d.score = 0.8;
  d.box = {1, 2, 3, 4};
  d.mask = {5, 6};
  d.detection_id = 9;
  in.detections.push_back(d);
  Result<DetectionsMessage> dut = DetectionsFromJson(DetectionsToJson(in));
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  ASSERT_EQ(dut->detections.size(), 1u);
  EXPECT_EQ(dut->detections[0].category, "car");
  EXPECT_EQ(dut->detections[0].detection_id, 9u);
  EXPECT_EQ(dut->detections[0].mask, (std::vector<std::uint32_t>{5, 6}));
  EXPECT_EQ(dut->detections[0].camera, "left");
  EXPECT_THAT(DetectionsFromJson("{").status().message(), HasSubstr("not a JSON object"));
  EXPECT_THAT(DetectionsFromJson(R"({"camera":"f","stamp":1,"detections":[{"category":"car","score":0.5}]})")
                  .status().message(), HasSubstr("detections[0].box"));
  EXPECT_THAT(DetectionsFromJson(R"({"camera":"f","stamp":1,"detections":[{"category":"car","score":2,"box":[0,0,1,1]}]})")
                  .status().message(), HasSubstr("score"));
}

TEST(SetpointTest, RoundTripAndNanRejected) {
  mission::FlightSetpoint in;
  in.p_W = {1, 2, 3};
  in.v_W = {0.5, 0, 0};
  in.a_W = {0, 0, 0.1};
  in.yaw_rad = -1.0;
  msg::MultiDOFJointTrajectory msg = TrajectoryFromSetpoint(in, ::ros::Time(1.0));
  Result<mission::FlightSetpoint> dut = SetpointFromTrajectory(msg);
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  EXPECT_NEAR((dut->p_W - in.p_W).norm(), 0.0, 1e-12);
  EXPECT_NEAR((dut->v_W - in.v_W).norm(), 0.0, 1e-12);
  EXPECT_NEAR((dut->a_W - in.a_W).norm(), 0.0, 1e-12);
  EXPECT_NEAR(dut->yaw_rad, -1.0, 1e-12);
  msg.points[0].transforms[0].translation.x = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(SetpointFromTrajectory(msg).ok());
}

TEST(ValueMapTest, CloudHasValueFieldWithTheVoxelsValue) {
  map::ValueMapOptions o;
  map::ValueMap values(o, 0.4);
  const msg::PointCloud2 empty = PointCloud2FromValueMap(values, ::ros::Time(1.0));
  EXPECT_EQ(empty.width, 0u);
  bool has_value = false;
  for (const auto& f : empty.fields) has_value = has_value || f.name == "value";
  EXPECT_TRUE(has_value);
}

TEST(TopicDetectorTest, ServesTheFramesDetectionsOfTheRequestedCategories) {
  TopicDetector dut;
  perception::Detection car, tent;
  car.category = "car";
  car.box = {0, 0, 2, 1};
  tent.category = "tent";
  tent.box = {1, 1, 2, 2};
  dut.Set("front", 3.0, {car, tent});
  perception::CameraFrame frame = SmallFrame();
  frame.t_s = 3.0;
  const std::vector<std::string> wanted{"car"};
  Result<std::vector<perception::Detection>> got = dut.Detect(frame, wanted);
  ASSERT_TRUE(got.ok());
  ASSERT_EQ(got->size(), 1u);
  EXPECT_EQ((*got)[0].category, "car");
  EXPECT_EQ((*got)[0].mask.size(), 2u);  // the box's pixels stand in for the missing mask
  frame.t_s = 3.5;  // another frame of the camera: nothing
  EXPECT_TRUE(dut.Detect(frame, wanted)->empty());
}

}  // namespace
}  // namespace airhunt::ros1
