#include "airhunt/map/camera.hpp"

#include <gtest/gtest.h>

namespace airhunt::map {
namespace {

TEST(PinholeCamera, FromFovPutsTheImageEdgesAtHalfTheFieldOfView) {
  const PinholeCamera dut = PinholeCamera::FromFov(640, 480, kPi / 2, kPi / 3);
  EXPECT_EQ(dut.Validate(), "");
  EXPECT_NEAR(dut.fx, 320.0, 1e-9);
  EXPECT_NEAR(dut.fy, 240.0 / std::tan(kPi / 6), 1e-9);
  const PinholeCamera defaults;
  EXPECT_NEAR(defaults.fy, dut.fy, 1e-9);
  const Vec3d right_edge = dut.RayThroughPixel(640, 240);
  EXPECT_NEAR(std::atan2(right_edge.x(), right_edge.z()), kPi / 4, 1e-12);
  const Vec3d top_edge = dut.RayThroughPixel(320, 0);
  EXPECT_NEAR(std::atan2(-top_edge.y(), top_edge.z()), kPi / 6, 1e-12);
}

TEST(PinholeCamera, LookingAlongYawMapsOpticalAxisAndImageAxes) {
  const Iso3d X_WC = CameraPoseLookingAlong(Vec3d(1, 2, 3), kPi / 2);
  EXPECT_TRUE((X_WC.linear() * Vec3d::UnitZ()).isApprox(Vec3d::UnitY(), 1e-12));   // forward = +y_W
  EXPECT_TRUE((X_WC.linear() * Vec3d::UnitX()).isApprox(Vec3d::UnitX(), 1e-12));   // right = +x_W
  EXPECT_TRUE((X_WC.linear() * Vec3d::UnitY()).isApprox(-Vec3d::UnitZ(), 1e-12));  // down = -z_W
  EXPECT_NEAR(X_WC.linear().determinant(), 1.0, 1e-12);
  const Iso3d pitched = CameraPoseLookingAlong(Vec3d::Zero(), 0.0, kPi / 2);
  EXPECT_TRUE((pitched.linear() * Vec3d::UnitZ()).isApprox(-Vec3d::UnitZ(), 1e-12));  // straight down
}

TEST(PinholeCamera, ValidateQuotesBadValues) {
  PinholeCamera c;
  c.width = 0;
  EXPECT_EQ(c.Validate(), "width = 0: must be in [1, 100000]");
}

}  // namespace
}  // namespace airhunt::map
