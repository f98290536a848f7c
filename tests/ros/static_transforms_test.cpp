#include "airhunt/ros/static_transforms.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace airhunt::ros1 {
namespace {

using ::testing::HasSubstr;

msg::TransformStamped Stamped(const std::string& parent, const std::string& child, const Iso3d& X) {
  return TransformFromIsometry(parent, child, X);
}

// What the simulator bridge latches on /tf_static: base_link -> {front,left,right}_optical.
msg::TFMessage BridgeRig() {
  msg::TFMessage m;
  for (const auto& [name, yaw] : {std::pair{"front", 0.0}, std::pair{"left", 0.5 * M_PI}, std::pair{"right", -0.5 * M_PI}}) {
    m.transforms.push_back(
        Stamped(kBaseFrame, std::string(name) + "_optical", CameraPoseFromBody(PoseYaw{Vec3d::Zero(), 0.0}, yaw, Vec3d::Zero())));
  }
  return m;
}

TEST(StaticTransformsTest, AnIsometryRoundTripsThroughATransformMessage) {
  Iso3d X = Iso3d::Identity();
  X.linear() = (Eigen::AngleAxisd(0.7, Vec3d::UnitZ()) * Eigen::AngleAxisd(-0.3, Vec3d::UnitY())).toRotationMatrix();
  X.translation() = Vec3d(0.2, -0.1, 0.05);
  const msg::TransformStamped t = TransformFromIsometry("base_link", "front_optical", X);
  EXPECT_EQ(t.header.frame_id, "base_link");
  EXPECT_EQ(t.child_frame_id, "front_optical");
  Result<Iso3d> back = IsometryFromTransform(t.transform);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_TRUE(back->isApprox(X, 1e-12));
}

TEST(StaticTransformsTest, BridgeRigGivesTheFixedMountsCameraPoses) {
  StaticTransforms dut;
  ASSERT_TRUE(dut.Add(BridgeRig()).ok());
  const PoseYaw X_WB{Vec3d(3.0, -2.0, 4.5), 0.7};
  for (const auto& [name, yaw] : {std::pair{"front", 0.0}, std::pair{"left", 0.5 * M_PI}, std::pair{"right", -0.5 * M_PI}}) {
    const std::optional<Iso3d> X_BC = dut.Lookup(kBaseFrame, std::string(name) + "_optical");
    ASSERT_TRUE(X_BC.has_value()) << name;
    const Iso3d expected = CameraPoseFromBody(X_WB, yaw, Vec3d::Zero());
    EXPECT_NEAR((CameraPoseFromMount(X_WB, *X_BC).matrix() - expected.matrix()).norm(), 0.0, 1e-12) << name;
  }
}

TEST(StaticTransformsTest, ChainOfFramesComposesTiltAndOffset) {
  // base_link -> camera_link (10 cm forward, 5 cm down, pitched down 20 deg) -> camera_optical.
  Iso3d X_BL = Iso3d::Identity();
  X_BL.linear() = Eigen::AngleAxisd(20.0 * M_PI / 180.0, Vec3d::UnitY()).toRotationMatrix();  // +y pitch: x tips down
  X_BL.translation() = Vec3d(0.1, 0.0, -0.05);
  msg::TFMessage m;
  m.transforms.push_back(Stamped(kBaseFrame, "camera_link", X_BL));
  m.transforms.push_back(Stamped("camera_link", "camera_optical", CameraPoseFromBody(PoseYaw{}, 0.0, Vec3d::Zero())));
  StaticTransforms dut;
  ASSERT_TRUE(dut.Add(m).ok());
  const std::optional<Iso3d> X_BC = dut.Lookup(kBaseFrame, "camera_optical");
  ASSERT_TRUE(X_BC.has_value());
  const Iso3d X_WC = CameraPoseFromMount(PoseYaw{Vec3d(0, 0, 10), 0.5 * M_PI}, *X_BC);  // facing +y in W
  const Vec3d optical_axis_W = X_WC.linear().col(2);
  EXPECT_NEAR(optical_axis_W.z(), -std::sin(20.0 * M_PI / 180.0), 1e-12);  // looks 20 deg down
  EXPECT_NEAR(optical_axis_W.y(), std::cos(20.0 * M_PI / 180.0), 1e-12);
  EXPECT_NEAR((X_WC.translation() - Vec3d(0.0, 0.1, 9.95)).norm(), 0.0, 1e-12);
}

TEST(StaticTransformsTest, UnknownChainsAndLoopsHaveNoTransform) {
  StaticTransforms dut;
  msg::TFMessage m = BridgeRig();
  m.transforms.push_back(Stamped("a", "b", Iso3d::Identity()));
  m.transforms.push_back(Stamped("b", "a", Iso3d::Identity()));
  ASSERT_TRUE(dut.Add(m).ok());
  EXPECT_FALSE(dut.Lookup(kBaseFrame, "down_optical").has_value());
  EXPECT_FALSE(dut.Lookup(kBaseFrame, "a").has_value());
  EXPECT_TRUE(dut.Lookup(kBaseFrame, kBaseFrame).has_value());
}

TEST(StaticTransformsTest, BadTransformIsRejectedNamingItAndTheOthersKept) {
  msg::TFMessage m = BridgeRig();
  m.transforms[1].transform.rotation.w = 0.0;
  m.transforms[1].transform.rotation.z = 0.0;  // the zero quaternion
  StaticTransforms dut;
  const Status s = dut.Add(m);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("transforms[1] (base_link -> left_optical).rotation"));
  EXPECT_TRUE(dut.Lookup(kBaseFrame, "front_optical").has_value());
  EXPECT_FALSE(dut.Lookup(kBaseFrame, "left_optical").has_value());
}

}  // namespace
}  // namespace airhunt::ros1
