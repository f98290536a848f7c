#include "airhunt/sim/dynamics.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "airhunt/core/rng.hpp"

namespace airhunt::sim {
namespace {

TEST(DynamicsTest, DefaultsAreThePapersLimits) {
  const DroneOptions o;
  EXPECT_DOUBLE_EQ(o.v_max_m_s, 2.0);
  EXPECT_DOUBLE_EQ(o.a_max_m_s2, 1.5);
  EXPECT_DOUBLE_EQ(o.yaw_rate_max_rad_s, 0.9);
  EXPECT_DOUBLE_EQ(o.rate_hz, 100.0);
  EXPECT_EQ(o.Validate(), "");
}

TEST(DynamicsTest, LimitsHoldUnderAnArbitraryReference) {
  const DroneOptions o;
  Rng rng(3);
  DroneState s;
  DroneReference ref;
  for (int k = 0; k < 5000; ++k) {
    if (k % 150 == 0) {  // jump the reference around, with wild feed-forward terms
      ref.p_W = Vec3d(rng.Uniform(-50, 50), rng.Uniform(-50, 50), rng.Uniform(0, 20));
      ref.v_W = Vec3d(rng.Uniform(-9, 9), rng.Uniform(-9, 9), rng.Uniform(-9, 9));
      ref.a_W = Vec3d(rng.Uniform(-9, 9), rng.Uniform(-9, 9), rng.Uniform(-9, 9));
      ref.yaw_rad = rng.Uniform(-kPi, kPi);
    }
    const DroneState next = StepDrone(s, ref, o);
    ASSERT_LE(next.v_W.norm(), o.v_max_m_s + 1e-9) << "step " << k;
    ASSERT_LE(next.a_W.norm(), o.a_max_m_s2 + 1e-9) << "step " << k;
    ASSERT_LE((next.v_W - s.v_W).norm(), o.a_max_m_s2 / o.rate_hz + 1e-9);
    ASSERT_LE(AngleDistance(next.yaw_rad, s.yaw_rad), o.yaw_rate_max_rad_s / o.rate_hz + 1e-9);
    ASSERT_NEAR(next.t_s - s.t_s, 0.01, 1e-12);
    s = next;
  }
}

TEST(DynamicsTest, ConvergesToAHoverReference) {
  const DroneOptions o;
  DroneState s;
  const PoseYaw goal{Vec3d(6, -4, 3), 2.0};
  const auto ref = DroneReference::Hold(goal);
  for (int k = 0; k < 3000; ++k) s = StepDrone(s, ref, o);  // 30 s
  EXPECT_NEAR((s.p_W - goal.p_W).norm(), 0.0, 1e-3);
  EXPECT_NEAR(s.v_W.norm(), 0.0, 1e-3);
  EXPECT_NEAR(AngleDistance(s.yaw_rad, goal.yaw_rad), 0.0, 1e-3);
}

TEST(DynamicsTest, LongMoveCruisesAtVmax) {
  const DroneOptions o;
  DroneState s;
  const auto ref = DroneReference::Hold(PoseYaw{Vec3d(100, 0, 0), 0.0});
  double top = 0.0;
  for (int k = 0; k < 2000; ++k) {
    s = StepDrone(s, ref, o);
    top = std::max(top, s.v_W.norm());
  }
  EXPECT_NEAR(top, o.v_max_m_s, 1e-6);
  // Accelerating from rest at a_max takes v_max / a_max = 1.33 s and covers 1.33 m, then 2 m/s.
  EXPECT_NEAR(s.p_W.x(), 2.0 * 20.0 - 0.5 * 2.0 * 2.0 / 1.5, 0.3);
}

TEST(DynamicsTest, TurningHalfACircleTakesPiOverOmegaMax) {
  const DroneOptions o;
  DroneState s;
  const auto ref = DroneReference::Hold(PoseYaw{Vec3d::Zero(), kPi - 1e-3});
  int steps = 0;
  while (AngleDistance(s.yaw_rad, kPi - 1e-3) > 0.01 && steps < 10000) {
    s = StepDrone(s, ref, o);
    ++steps;
  }
  EXPECT_GE(steps * 0.01, (kPi - 0.011) / o.yaw_rate_max_rad_s - 0.02);
}

TEST(DynamicsTest, InvalidOptionsThrowWithTheField) {
  DroneOptions o;
  o.v_max_m_s = -1;
  EXPECT_NE(o.Validate().find("v_max_m_s = -1"), std::string::npos);
  EXPECT_THROW((void)StepDrone(DroneState{}, DroneReference{}, o), std::invalid_argument);
}

}  // namespace
}  // namespace airhunt::sim
