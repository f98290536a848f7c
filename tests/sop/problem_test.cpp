#include "airhunt/sop/problem.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "airhunt/core/rng.hpp"

namespace airhunt::sop {
namespace {

using ::testing::HasSubstr;

std::vector<double> Zeros(int n) { return std::vector<double>(static_cast<std::size_t>(n) * n, 0.0); }

TEST(SopProblemTest, RejectsBadSizes) {
  EXPECT_EQ(SopProblem::Create(0, {}, {}).status().code(), StatusCode::kInvalidArgument);
  const Status s = SopProblem::Create(3, std::vector<double>(8, 0.0), {}).status();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("expected n*n = 9"));
}

TEST(SopProblemTest, RejectsNegativeNanAndInfiniteCosts) {
  for (double bad : {-1.0, -0.5, std::nan(""), std::numeric_limits<double>::infinity()}) {
    std::vector<double> costs = Zeros(3);
    costs[1 * 3 + 2] = bad;
    const Status s = SopProblem::Create(3, costs, {}).status();
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << bad;
    EXPECT_THAT(s.message(), HasSubstr("cost(1, 2)"));
  }
}

// Regression (issue 23): weights of 1e308 are finite but a tour's cost overflowed to inf, and
// `sop solve` exited 0 with cost null and a misleading "infeasible".
TEST(SopProblemTest, RejectsCostsWhoseTourSumCanOverflow) {
  std::vector<double> costs(9, 1e308);
  for (int i = 0; i < 3; ++i) costs[static_cast<std::size_t>(i * 3 + i)] = 0.0;
  const Status s = SopProblem::Create(3, costs, {}).status();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("costs too large"));
  EXPECT_THAT(s.message(), HasSubstr("could overflow"));
  std::vector<double> large(9, 1e299);  // sums to 3e299: still fine
  EXPECT_TRUE(SopProblem::Create(3, large, {}).ok());
}

TEST(SopProblemTest, RejectsOutOfRangePrecedence) {
  const Status s = SopProblem::Create(4, Zeros(4), {{1, 2}, {2, 4}}).status();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("precedence #1 (2 before 4)"));
  EXPECT_EQ(SopProblem::Create(4, Zeros(4), {{-1, 2}}).status().code(), StatusCode::kInvalidArgument);
}

TEST(SopProblemTest, ClosesPrecedenceTransitivelyWithImplicitStartAndEnd) {
  const SopProblem dut = SopProblem::Create(6, Zeros(6), {{1, 2}, {2, 3}}).value();
  ASSERT_TRUE(dut.IsFeasible());
  EXPECT_TRUE(dut.MustPrecede(1, 3));
  EXPECT_TRUE(dut.MustPrecede(0, 4));
  EXPECT_TRUE(dut.MustPrecede(4, 5));
  EXPECT_FALSE(dut.MustPrecede(3, 1));
  EXPECT_FALSE(dut.MustPrecede(1, 4));
  EXPECT_FALSE(dut.ArcAllowed(3, 1));
  EXPECT_TRUE(dut.ArcAllowed(1, 3));
  // Reduction: 1 is the only immediate predecessor of 2, 2 the only one of 3.
  EXPECT_EQ(dut.ImmediatePredecessors(3), std::vector<int>({2}));
  EXPECT_EQ(dut.ImmediatePredecessors(1), std::vector<int>({0}));
  // Closed pairs: 0 before 1..5 (5), 1..4 before 5 (4), 1<2, 2<3, 1<3 (3).
  EXPECT_EQ(dut.ClosedPrecedenceCount(), 12);
}

TEST(RepairOrderTest, AFeasibleHintComesBackUnchanged) {
  const SopProblem dut = SopProblem::Create(6, Zeros(6), {{1, 2}, {2, 3}}).value();
  EXPECT_EQ(RepairOrder(dut, {0, 4, 1, 2, 3, 5}), std::vector<int>({0, 4, 1, 2, 3, 5}));
  EXPECT_EQ(RepairOrder(dut, {0, 1, 4, 2, 3, 5}), std::vector<int>({0, 1, 4, 2, 3, 5}));
}

TEST(RepairOrderTest, BrokenPrecedencesMoveOnlyTheNodesThatMustMove) {
  // 3 must precede 1: in the hint 1 comes first, so 3 is pulled forward; 4 and 2 keep their places.
  const SopProblem dut = SopProblem::Create(6, Zeros(6), {{3, 1}}).value();
  const std::vector<int> out = RepairOrder(dut, {0, 4, 1, 2, 3, 5});
  EXPECT_TRUE(CheckOrder(dut, out).ok()) << CheckOrder(dut, out).ToString();
  EXPECT_EQ(out, std::vector<int>({0, 4, 2, 3, 1, 5}));
}

TEST(RepairOrderTest, MissingRepeatedAndOutOfRangeNodesAndAMisplacedStartAndEnd) {
  const SopProblem dut = SopProblem::Create(7, Zeros(7), {{2, 5}}).value();
  // 6 (the end) first, 0 (the start) late, 4 twice, -1 and 9 unknown, 1 and 3 missing.
  const std::vector<int> out = RepairOrder(dut, {6, 5, 4, -1, 0, 4, 9, 2});
  EXPECT_TRUE(CheckOrder(dut, out).ok()) << CheckOrder(dut, out).ToString();
  EXPECT_EQ(out, std::vector<int>({0, 4, 2, 5, 1, 3, 6}));
}

TEST(RepairOrderTest, RandomHintsOnRandomPrecedencesBecomeFeasible) {
  Rng rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 4 + static_cast<int>(rng.UniformInt(0, 30));
    std::vector<int> hidden(static_cast<std::size_t>(n - 2));
    for (int v = 1; v < n - 1; ++v) hidden[v - 1] = v;
    for (int k = static_cast<int>(hidden.size()) - 1; k > 0; --k) {
      std::swap(hidden[k], hidden[static_cast<std::size_t>(rng.UniformInt(0, k))]);
    }
    std::vector<Precedence> prec;
    for (std::size_t a = 0; a < hidden.size(); ++a) {
      for (std::size_t b = a + 1; b < hidden.size(); ++b) {
        if (rng.Bernoulli(0.2)) prec.push_back({hidden[a], hidden[b]});
      }
    }
    const SopProblem dut = SopProblem::Create(n, Zeros(n), prec).value();
    std::vector<int> hint(static_cast<std::size_t>(n));
    for (int v = 0; v < n; ++v) hint[v] = v;
    for (int k = n - 1; k > 0; --k) std::swap(hint[k], hint[static_cast<std::size_t>(rng.UniformInt(0, k))]);
    hint.resize(static_cast<std::size_t>(rng.UniformInt(0, n)));
    const std::vector<int> out = RepairOrder(dut, hint);
    EXPECT_TRUE(CheckOrder(dut, out).ok()) << "trial " << trial << ": " << CheckOrder(dut, out).ToString();
  }
}

TEST(RepairOrderTest, AnInfeasibleProblemHasNoOrder) {
  const SopProblem dut = SopProblem::Create(5, Zeros(5), {{1, 2}, {2, 1}}).value();
  EXPECT_TRUE(RepairOrder(dut, {0, 1, 2, 3, 4}).empty());
}

TEST(SopProblemTest, ReportsCycleWithItsNodes) {
  const SopProblem dut = SopProblem::Create(7, Zeros(7), {{1, 2}, {3, 5}, {5, 3}}).value();
  EXPECT_FALSE(dut.IsFeasible());
  EXPECT_EQ(dut.InfeasibilityReason(), "precedence cycle 3 -> 5 -> 3");
}

TEST(SopProblemTest, ReportsLongerCycleAndSelfLoop) {
  const SopProblem three = SopProblem::Create(6, Zeros(6), {{2, 4}, {4, 1}, {1, 2}}).value();
  EXPECT_EQ(three.InfeasibilityReason(), "precedence cycle 1 -> 2 -> 4 -> 1");
  const SopProblem self = SopProblem::Create(4, Zeros(4), {{2, 2}}).value();
  EXPECT_EQ(self.InfeasibilityReason(), "precedence cycle 2 -> 2");
}

TEST(SopProblemTest, NodeBeforeStartIsACycleThroughTheStart) {
  const SopProblem dut = SopProblem::Create(4, Zeros(4), {{2, 0}}).value();
  EXPECT_FALSE(dut.IsFeasible());
  EXPECT_EQ(dut.InfeasibilityReason(), "precedence cycle 0 -> 2 -> 0");
}

TEST(SopProblemTest, CheckOrderAcceptsFeasibleAndNamesViolations) {
  const SopProblem dut = SopProblem::Create(5, Zeros(5), {{3, 1}}).value();
  EXPECT_TRUE(CheckOrder(dut, {0, 3, 1, 2, 4}).ok());
  EXPECT_THAT(CheckOrder(dut, {0, 1, 3, 2, 4}).message(), HasSubstr("node 3 must come before node 1"));
  EXPECT_THAT(CheckOrder(dut, {0, 3, 1, 4, 2}).message(), HasSubstr("does not end at node 4"));
  EXPECT_THAT(CheckOrder(dut, {3, 0, 1, 2, 4}).message(), HasSubstr("does not start at node 0"));
  EXPECT_THAT(CheckOrder(dut, {0, 3, 3, 2, 4}).message(), HasSubstr("appears twice"));
  EXPECT_THAT(CheckOrder(dut, {0, 3, 1, 4}).message(), HasSubstr("expected 5"));
  EXPECT_THAT(CheckOrder(dut, {0, 3, 9, 2, 4}).message(), HasSubstr("out of range"));
}

TEST(SopProblemTest, OrderCostSumsArcsWithoutClosingArc) {
  std::vector<double> costs = Zeros(3);
  costs[0 * 3 + 1] = 1.5;
  costs[1 * 3 + 2] = 2.25;
  costs[2 * 3 + 0] = 100.0;
  const SopProblem dut = SopProblem::Create(3, costs, {}).value();
  EXPECT_DOUBLE_EQ(OrderCost(dut, {0, 1, 2}), 3.75);
  EXPECT_DOUBLE_EQ(dut.cost(2, 0), 100.0);
}

TEST(SopProblemTest, SingleNodeProblemIsFeasible) {
  const SopProblem dut = SopProblem::Create(1, {0.0}, {}).value();
  EXPECT_TRUE(dut.IsFeasible());
  EXPECT_TRUE(CheckOrder(dut, {0}).ok());
}

}  // namespace
}  // namespace airhunt::sop
