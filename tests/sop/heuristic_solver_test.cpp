#include "airhunt/sop/heuristic_solver.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "airhunt/core/clock.hpp"
#include "airhunt/sop/tsplib.hpp"
#include "test_util.hpp"

namespace airhunt::sop {
namespace {

HeuristicOptions IterationLimited(std::int64_t iterations, std::uint64_t seed = 1) {
  HeuristicOptions options;
  options.time_limit_s = 0.0;
  options.max_iterations = iterations;
  options.seed = seed;
  options.beam_max_width = 512;  // keeps the untimed beam construction quick (also under ASan)
  return options;
}

TEST(GreedyOrderTest, IsFeasibleOnRandomAndTsplibInstances) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const SopProblem problem = testing::RandomProblem(15, 0.05 * static_cast<double>(seed % 8), seed);
    const std::vector<int> order = GreedyOrder(problem);
    testing::ExpectValidOrder(problem, order, OrderCost(problem, order));
    Rng rng(seed);
    const std::vector<int> noisy = GreedyOrder(problem, &rng, 0.5);
    testing::ExpectValidOrder(problem, noisy, OrderCost(problem, noisy));
  }
  const SopProblem rbg = ReadSopFile(testing::DataDir() + "/rbg109a.sop").value();
  const std::vector<int> order = GreedyOrder(rbg);
  testing::ExpectValidOrder(rbg, order, OrderCost(rbg, order));
}

TEST(HeuristicSolverTest, FindsBruteForceOptimaOfSmallRandomInstances) {
  SimClock clock;  // never advances: only the iteration limit stops the search
  int optimal = 0;
  int total = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const int n = 5 + static_cast<int>(seed % 6);  // 5..10
    const SopProblem problem = testing::RandomProblem(n, 0.05 * static_cast<double>(seed % 7), seed);
    HeuristicOptions options = IterationLimited(300, seed);
    options.beam_max_width = 0;  // the beam alone would be exact at this size: test the ILS
    options.greedy_starts = 1;
    const HeuristicResult dut = SolveSopHeuristic(problem, options, clock);
    ASSERT_TRUE(dut.found);
    testing::ExpectValidOrder(problem, dut.order, dut.cost);
    const double optimum = testing::BruteForceOptimum(problem);
    EXPECT_GE(dut.cost, optimum);
    optimal += dut.cost == optimum ? 1 : 0;
    ++total;
  }
  // ILS with 300 iterations on n <= 10 should essentially always be optimal.
  EXPECT_GE(optimal, total - 1);
}

TEST(HeuristicSolverTest, IsDeterministicForASeedWithAnIterationLimit) {
  const SopProblem problem = ReadSopFile(testing::DataDir() + "/ft53.1.sop").value();
  SimClock clock;
  const HeuristicResult a = SolveSopHeuristic(problem, IterationLimited(200, 7), clock);
  const HeuristicResult b = SolveSopHeuristic(problem, IterationLimited(200, 7), clock);
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.iterations, 200);
  testing::ExpectValidOrder(problem, a.order, a.cost);
  EXPECT_GE(a.cost, 7531);  // published optimum
}

TEST(HeuristicSolverTest, StopsAtTheTimeLimitOnTheInjectedClock) {
  // A clock that advances on every reading: the time limit must end the search by itself.
  class TickingClock final : public Clock {
   public:
    double NowSeconds() const override { return now_ += 1e-4; }

   private:
    mutable double now_ = 0.0;
  };
  const SopProblem problem = ReadSopFile(testing::DataDir() + "/ry48p.1.sop").value();
  TickingClock clock;
  HeuristicOptions options;
  options.time_limit_s = 0.5;
  const HeuristicResult dut = SolveSopHeuristic(problem, options, clock);
  ASSERT_TRUE(dut.found);
  EXPECT_GT(dut.iterations, 0);
  EXPECT_LT(dut.iterations, 5000);  // each iteration reads the clock at least once
  testing::ExpectValidOrder(problem, dut.order, dut.cost);
}

TEST(HeuristicSolverTest, UsesAGivenInitialOrder) {
  const SopProblem problem = testing::RandomProblem(30, 0.05, 9);
  SimClock clock;
  const std::vector<int> initial = GreedyOrder(problem);
  const HeuristicResult dut = SolveSopHeuristic(problem, IterationLimited(10), clock, &initial);
  ASSERT_TRUE(dut.found);
  EXPECT_LE(dut.cost, OrderCost(problem, initial));
}

TEST(HeuristicSolverTest, InfeasibleProblemFindsNothing) {
  const SopProblem problem = SopProblem::Create(5, std::vector<double>(25, 1.0), {{1, 2}, {2, 1}}).value();
  SimClock clock;
  EXPECT_FALSE(SolveSopHeuristic(problem, IterationLimited(5), clock).found);
}

TEST(CostAsymmetryTest, ZeroForSymmetricAndHandComputedOtherwise) {
  // n = 4: only the inner pair (1, 2) is usable both ways; c(1,2) = 1, c(2,1) = 3:
  // |1 - 3| / ((1 + 3) / 2) = 1.
  std::vector<double> costs(16, 5.0);
  costs[1 * 4 + 2] = 1.0;
  costs[2 * 4 + 1] = 3.0;
  EXPECT_DOUBLE_EQ(CostAsymmetry(SopProblem::Create(4, costs, {}).value()), 1.0);
  // The same pair ordered by precedence: no pair is usable both ways.
  EXPECT_DOUBLE_EQ(CostAsymmetry(SopProblem::Create(4, costs, {{1, 2}}).value()), 0.0);
  costs[2 * 4 + 1] = 1.0;
  EXPECT_DOUBLE_EQ(CostAsymmetry(SopProblem::Create(4, costs, {}).value()), 0.0);
  const SopProblem prob100 = ReadSopFile(testing::DataDir() + "/prob.100.sop").value();
  EXPECT_DOUBLE_EQ(CostAsymmetry(prob100), 0.0);  // README: feasible arcs symmetric
  const SopProblem kro = ReadSopFile(testing::DataDir() + "/kro124p.1.sop").value();
  EXPECT_GT(CostAsymmetry(kro), HeuristicOptions{}.reversed_exchange_max_asymmetry);
}

TEST(HeuristicSolverTest, FindsBruteForceOptimaOfSmallSymmetricInstances) {
  // Symmetric costs switch the reversed-segment exchanges on.
  SimClock clock;
  int optimal = 0;
  int total = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const int n = 6 + static_cast<int>(seed % 5);  // 6..10
    const SopProblem base = testing::RandomProblem(n, 0.05 * static_cast<double>(seed % 5), seed);
    std::vector<double> costs = base.costs();
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < i; ++j) costs[i * n + j] = costs[j * n + i];
    }
    const SopProblem problem = SopProblem::Create(n, costs, base.precedences()).value();
    ASSERT_EQ(CostAsymmetry(problem), 0.0);
    HeuristicOptions options = IterationLimited(300, seed);
    options.beam_max_width = 0;
    options.greedy_starts = 1;
    const HeuristicResult dut = SolveSopHeuristic(problem, options, clock);
    ASSERT_TRUE(dut.found);
    testing::ExpectValidOrder(problem, dut.order, dut.cost);
    const double optimum = testing::BruteForceOptimum(problem);
    EXPECT_GE(dut.cost, optimum);
    optimal += dut.cost == optimum ? 1 : 0;
    ++total;
  }
  EXPECT_GE(optimal, total - 1);
}

TEST(HeuristicSolverTest, CandidateSearchRunsOnSymmetricInstancesOnlyAndIsDeterministic) {
  SimClock clock;
  const SopProblem symmetric = ReadSopFile(testing::DataDir() + "/prob.42.sop").value();
  const HeuristicResult a = SolveSopHeuristic(symmetric, IterationLimited(300, 3), clock);
  const HeuristicResult b = SolveSopHeuristic(symmetric, IterationLimited(300, 3), clock);
  EXPECT_TRUE(a.used_candidate_search);
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.iterations, 300);
  testing::ExpectValidOrder(symmetric, a.order, a.cost);
  EXPECT_GE(a.cost, 243);  // published optimum
  EXPECT_LE(a.cost, a.construction_cost);

  HeuristicOptions off = IterationLimited(50, 3);
  off.candidate_search = false;
  EXPECT_FALSE(SolveSopHeuristic(symmetric, off, clock).used_candidate_search);
  const SopProblem asymmetric = ReadSopFile(testing::DataDir() + "/ft53.1.sop").value();
  EXPECT_FALSE(SolveSopHeuristic(asymmetric, IterationLimited(50, 3), clock).used_candidate_search);
}

TEST(HeuristicSolverTest, CandidateVariantsKeepOrdersFeasibleAndAreDeterministic) {
  SimClock clock;
  const SopProblem symmetric = ReadSopFile(testing::DataDir() + "/prob.42.sop").value();
  for (int variant = 0; variant < 3; ++variant) {
    HeuristicOptions options = IterationLimited(400, 5);
    if (variant == 0) options.candidate_skip_beam = false;
    if (variant == 1) options.candidate_chain_max_arcs = 0.0;
    if (variant == 2) options.candidate_chain_max_arcs = 1e6;
    const HeuristicResult a = SolveSopHeuristic(symmetric, options, clock);
    const HeuristicResult b = SolveSopHeuristic(symmetric, options, clock);
    EXPECT_TRUE(a.used_candidate_search) << "variant " << variant;
    EXPECT_EQ(a.order, b.order) << "variant " << variant;
    EXPECT_EQ(a.iterations, 400) << "variant " << variant;
    testing::ExpectValidOrder(symmetric, a.order, a.cost);
    EXPECT_GE(a.cost, 243);  // published optimum
    EXPECT_LE(a.cost, a.construction_cost);
  }
}

TEST(HeuristicOptionsTest, ValidateQuotesTheBadCandidateValue) {
  HeuristicOptions options;
  options.candidate_neighbours = 0;
  EXPECT_THAT(options.Validate(), ::testing::HasSubstr("candidate_neighbours = 0: must be >= 1"));
  options = HeuristicOptions{};
  options.candidate_accept_worse_arcs = -2.5;
  EXPECT_THAT(options.Validate(), ::testing::HasSubstr("-2.5"));
  options = HeuristicOptions{};
  options.candidate_kick_segment = 0;
  EXPECT_THAT(options.Validate(), ::testing::HasSubstr("candidate_kick_segment"));
  options = HeuristicOptions{};
  options.candidate_chain_max_arcs = -1.5;
  EXPECT_THAT(options.Validate(), ::testing::HasSubstr("candidate_chain_max_arcs = -1.5: must be >= 0 and finite"));

}

TEST(HeuristicOptionsTest, ValidateQuotesTheBadValue) {
  HeuristicOptions options;
  EXPECT_EQ(options.Validate(), "");
  options.time_limit_s = 0.0;
  options.max_iterations = 0;
  EXPECT_THAT(options.Validate(), ::testing::HasSubstr("either time_limit_s or max_iterations"));
  options = HeuristicOptions{};
  options.greedy_noise = 1.5;
  EXPECT_THAT(options.Validate(), ::testing::HasSubstr("1.5"));
  options = HeuristicOptions{};
  options.reversed_exchange_max_asymmetry = -0.25;
  EXPECT_THAT(options.Validate(), ::testing::HasSubstr("reversed_exchange_max_asymmetry"));
  EXPECT_THAT(options.Validate(), ::testing::HasSubstr("-0.25"));
}

}  // namespace
}  // namespace airhunt::sop
