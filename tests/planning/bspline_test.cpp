#include "airhunt/planning/bspline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "airhunt/core/rng.hpp"

namespace airhunt::planning {
namespace {

std::vector<Vec3d> RandomPoints(int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3d> q;
  for (int i = 0; i < n; ++i) q.emplace_back(rng.Uniform(-3, 3), rng.Uniform(-3, 3), rng.Uniform(0, 4));
  return q;
}

// Central differences of order k-1 derivative vs the k-th derivative, at points strictly inside
// spans (derivatives of order == degree jump at knots).
void ExpectDerivativesMatchFiniteDifferences(int degree) {
  const UniformBspline dut(RandomPoints(12, 7 + degree), degree, 0.3);
  const double h = 1e-5;
  for (int order = 1; order <= degree; ++order) {
    for (double t = 0.05; t < dut.Duration() - 0.05; t += 0.137) {
      const double u = std::fmod(t, dut.knot_span_s());
      if (u < 2 * h || u > dut.knot_span_s() - 2 * h) continue;
      const Vec3d fd = (dut.Evaluate(t + h, order - 1) - dut.Evaluate(t - h, order - 1)) / (2 * h);
      const Vec3d exact = dut.Evaluate(t, order);
      EXPECT_LT((fd - exact).norm(), 1e-4 * (1.0 + exact.norm())) << "degree " << degree << " order " << order << " t " << t;
    }
  }
}

TEST(UniformBsplineTest, CubicDerivativesMatchFiniteDifferences) { ExpectDerivativesMatchFiniteDifferences(3); }
TEST(UniformBsplineTest, QuinticDerivativesMatchFiniteDifferences) { ExpectDerivativesMatchFiniteDifferences(5); }

TEST(UniformBsplineTest, CubicMatchesMatrixFormAtKnots) {
  const std::vector<Vec3d> q = RandomPoints(8, 3);
  const UniformBspline dut(q, 3, 0.5);
  EXPECT_DOUBLE_EQ(dut.Duration(), 5 * 0.5);
  for (int k = 0; k <= 5; ++k) {
    // Uniform cubic: p(k dt) = (Q_k + 4 Q_{k+1} + Q_{k+2}) / 6, v = (Q_{k+2} - Q_k) / (2 dt).
    const Vec3d p = (q[k] + 4 * q[k + 1] + q[k + 2]) / 6.0;
    const Vec3d v = (q[k + 2] - q[k]) / (2 * 0.5);
    const Vec3d a = (q[k] - 2 * q[k + 1] + q[k + 2]) / 0.25;
    EXPECT_LT((dut.Position(k * 0.5) - p).norm(), 1e-12);
    EXPECT_LT((dut.Velocity(k * 0.5) - v).norm(), 1e-12);
    EXPECT_LT((dut.Acceleration(k * 0.5) - a).norm(), 1e-10);
  }
}

TEST(UniformBsplineTest, CubicBasisWeightsReproduceEvaluation) {
  const std::vector<Vec3d> q = RandomPoints(7, 11);
  const UniformBspline dut(q, 3, 0.4);
  for (int span = 0; span < 4; ++span) {
    for (double u : {0.0, 0.25, 0.5, 0.9}) {
      const std::array<double, 4> w = CubicBasisWeights(u);
      EXPECT_NEAR(w[0] + w[1] + w[2] + w[3], 1.0, 1e-12);
      const Vec3d p = w[0] * q[span] + w[1] * q[span + 1] + w[2] * q[span + 2] + w[3] * q[span + 3];
      EXPECT_LT((dut.Position((span + u) * 0.4) - p).norm(), 1e-12);
    }
  }
}

TEST(UniformBsplineTest, StartControlPointsReproduceTheState) {
  KinematicState s;
  s.p_W = Vec3d(1, 2, 3);
  s.v_W = Vec3d(0.5, -1.0, 0.2);
  s.a_W = Vec3d(-0.3, 0.4, 1.0);
  const std::array<Vec3d, 3> head = CubicStartControlPoints(s, 0.25);
  std::vector<Vec3d> q(head.begin(), head.end());
  q.push_back(Vec3d(4, 4, 4));
  const UniformBspline dut(q, 3, 0.25);
  const KinematicState got = dut.StateAt(0.0);
  EXPECT_LT((got.p_W - s.p_W).norm(), 1e-12);
  EXPECT_LT((got.v_W - s.v_W).norm(), 1e-12);
  EXPECT_LT((got.a_W - s.a_W).norm(), 1e-12);
}

TEST(UniformBsplineTest, DerivativeControlPointsBoundTheCurve) {
  const UniformBspline dut(RandomPoints(15, 5), 3, 0.3);
  const double v_bound = dut.MaxDerivativeBound(1);
  const double a_bound = dut.MaxDerivativeBound(2);
  for (double t = 0; t <= dut.Duration(); t += 0.01) {
    EXPECT_LE(dut.Velocity(t).norm(), v_bound + 1e-9);
    EXPECT_LE(dut.Acceleration(t).norm(), a_bound + 1e-9);
  }
  const UniformBspline vel = dut.Derivative();
  EXPECT_EQ(vel.degree(), 2);
  EXPECT_LT((vel.Position(1.1) - dut.Velocity(1.1)).norm(), 1e-12);
  EXPECT_EQ(dut.Jerk(0.5), dut.Derivative(3).Position(0.5));
}

TEST(UniformBsplineTest, SampleCoversTheWholeDomain) {
  const UniformBspline dut(RandomPoints(6, 1), 3, 0.35);  // duration 1.05
  const std::vector<Vec3d> s = dut.Sample(0.5);
  ASSERT_EQ(s.size(), 4u);  // 0, 0.5, 1.0, 1.05
  EXPECT_LT((s.back() - dut.Position(dut.Duration())).norm(), 1e-12);
  // Queries outside the domain clamp.
  EXPECT_LT((dut.Position(-1.0) - dut.Position(0.0)).norm(), 1e-12);
  EXPECT_LT((dut.Position(99.0) - dut.Position(dut.Duration())).norm(), 1e-12);
}

TEST(UniformBsplineTest, RejectsBadConstruction) {
  EXPECT_THROW(UniformBspline(RandomPoints(3, 1), 3, 0.1), std::invalid_argument);
  EXPECT_THROW(UniformBspline(RandomPoints(5, 1), 3, 0.0), std::invalid_argument);
  EXPECT_THROW(UniformBspline(RandomPoints(9, 1), 6, 0.1), std::invalid_argument);
  const UniformBspline empty;
  EXPECT_TRUE(empty.empty());
  EXPECT_EQ(empty.Duration(), 0.0);
  EXPECT_THROW((void)empty.Position(0.0), std::logic_error);
}

}  // namespace
}  // namespace airhunt::planning
