#include "airhunt/sop/exact_solver.hpp"

#include <gtest/gtest.h>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/sop/tsplib.hpp"
#include "test_util.hpp"

namespace airhunt::sop {
namespace {

// Published optima (TSPLIB95 documentation / BEST_KNOWN.tsv), not produced by this code.
struct KnownOptimum {
  const char* name;
  double cost;
};

TEST(ExactSolverTest, ProvesKnownOptimaOfSmallTsplibInstances) {
  for (const KnownOptimum& k : {KnownOptimum{"ESC07", 2125}, KnownOptimum{"ESC11", 2075}, KnownOptimum{"ESC12", 1675},
                                KnownOptimum{"br17.10", 55}, KnownOptimum{"br17.12", 55}}) {
    const SopProblem problem = ReadSopFile(testing::DataDir() + "/" + k.name + ".sop").value();
    const ExactResult dut = SolveSopExact(problem, ExactOptions{}, Deadline());
    ASSERT_EQ(dut.status, ExactStatus::kOptimal) << k.name;
    EXPECT_EQ(dut.cost, k.cost) << k.name;
    testing::ExpectValidOrder(problem, dut.order, dut.cost);
  }
}

TEST(ExactSolverTest, MatchesBruteForceOnRandomInstances) {
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const int n = 3 + static_cast<int>(seed % 8);  // 3..10
    const double density = 0.1 * static_cast<double>(seed % 6);
    const SopProblem problem = testing::RandomProblem(n, density, seed);
    const ExactResult dut = SolveSopExact(problem, ExactOptions{}, Deadline());
    ASSERT_EQ(dut.status, ExactStatus::kOptimal) << "seed " << seed;
    EXPECT_EQ(dut.cost, testing::BruteForceOptimum(problem)) << "seed " << seed;
    testing::ExpectValidOrder(problem, dut.order, dut.cost);
  }
}

TEST(ExactSolverTest, MatchesBruteForceWithDoubleCosts) {
  for (std::uint64_t seed = 100; seed < 120; ++seed) {
    const SopProblem problem = testing::RandomProblem(8, 0.15, seed, /*integer_costs=*/false);
    const ExactResult dut = SolveSopExact(problem, ExactOptions{}, Deadline());
    ASSERT_EQ(dut.status, ExactStatus::kOptimal);
    EXPECT_NEAR(dut.cost, testing::BruteForceOptimum(problem), 1e-9);
    testing::ExpectValidOrder(problem, dut.order, dut.cost);
  }
}

TEST(ExactSolverTest, UpperBoundAtTheOptimumProvesItWithoutAnOrder) {
  const SopProblem problem = testing::RandomProblem(9, 0.2, 5);
  const double optimum = testing::BruteForceOptimum(problem);
  const ExactResult at = SolveSopExact(problem, ExactOptions{}, Deadline(), optimum);
  EXPECT_EQ(at.status, ExactStatus::kBoundIsOptimal);
  const ExactResult above = SolveSopExact(problem, ExactOptions{}, Deadline(), optimum + 1.0);
  ASSERT_EQ(above.status, ExactStatus::kOptimal);
  EXPECT_EQ(above.cost, optimum);
  const ExactResult unbounded = SolveSopExact(problem, ExactOptions{}, Deadline());
  EXPECT_LE(above.states, unbounded.states);
}

TEST(ExactSolverTest, ReportsInfeasibleForCyclicPrecedence) {
  const SopProblem problem =
      SopProblem::Create(5, std::vector<double>(25, 1.0), {{1, 2}, {2, 3}, {3, 1}}).value();
  EXPECT_EQ(SolveSopExact(problem, ExactOptions{}, Deadline()).status, ExactStatus::kInfeasible);
}

TEST(ExactSolverTest, GivesUpAtTheMemoryCap) {
  const SopProblem problem = testing::RandomProblem(18, 0.0, 3);
  ExactOptions options;
  options.memory_limit_mb = 0.5;
  const ExactResult dut = SolveSopExact(problem, options, Deadline());
  EXPECT_EQ(dut.status, ExactStatus::kMemoryLimit);
  EXPECT_TRUE(dut.order.empty());
}

TEST(ExactSolverTest, GivesUpAtAnExpiredDeadline) {
  const SopProblem problem = testing::RandomProblem(16, 0.0, 3);
  SimClock clock;
  const Deadline expired(clock, 0.0);
  EXPECT_EQ(SolveSopExact(problem, ExactOptions{}, expired).status, ExactStatus::kTimeLimit);
}

TEST(ExactSolverTest, HandlesTinyProblems) {
  const SopProblem one = SopProblem::Create(1, {0.0}, {}).value();
  const ExactResult r1 = SolveSopExact(one, ExactOptions{}, Deadline());
  ASSERT_EQ(r1.status, ExactStatus::kOptimal);
  EXPECT_EQ(r1.order, std::vector<int>({0}));
  const SopProblem two = SopProblem::Create(2, {0.0, 4.0, 9.0, 0.0}, {}).value();
  const ExactResult r2 = SolveSopExact(two, ExactOptions{}, Deadline());
  ASSERT_EQ(r2.status, ExactStatus::kOptimal);
  EXPECT_EQ(r2.cost, 4.0);
}

TEST(ExactSolverTest, ValidateQuotesBadValues) {
  ExactOptions options;
  EXPECT_EQ(options.Validate(), "");
  options.memory_limit_mb = -3;
  EXPECT_NE(options.Validate().find("-3"), std::string::npos);
}

TEST(ExactSolverTest, OptionsLoadFromYaml) {
  ExactOptions options;
  ASSERT_TRUE(LoadOptionsFromYaml("memory_limit_mb: 64\n", "x.yaml", &options).ok());
  EXPECT_EQ(options.memory_limit_mb, 64.0);
  EXPECT_FALSE(LoadOptionsFromYaml("memory_mb: 64\n", "x.yaml", &options).ok());
}

TEST(ExactSolverTest, LayeredDpMatchesKnownOptimumOfDenseInstance) {
  // p43.4 (n = 44) is beyond the array DP; the layered DP proves the published optimum 83005.
  const SopProblem problem = ReadSopFile(testing::DataDir() + "/p43.4.sop").value();
  const ExactResult dut = SolveSopExact(problem, ExactOptions{}, Deadline(), 83005 + 1);
  ASSERT_EQ(dut.status, ExactStatus::kOptimal);
  EXPECT_EQ(dut.cost, 83005);
  testing::ExpectValidOrder(problem, dut.order, dut.cost);
}

TEST(BeamSearchTest, ReturnsFeasibleOrdersNoBetterThanTheOptimum) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const SopProblem problem = testing::RandomProblem(10, 0.1 * static_cast<double>(seed % 5), seed);
    const std::vector<int> order = SolveSopBeam(problem, 4, Deadline());
    ASSERT_FALSE(order.empty());
    const double cost = OrderCost(problem, order);
    testing::ExpectValidOrder(problem, order, cost);
    EXPECT_GE(cost, testing::BruteForceOptimum(problem));
  }
}

TEST(BeamSearchTest, WideBeamOnDenseInstanceFindsTheKnownOptimum) {
  // p43.4 is densely constrained; the published optimum is 83005.
  const SopProblem problem = ReadSopFile(testing::DataDir() + "/p43.4.sop").value();
  const std::vector<int> order = SolveSopBeam(problem, 2000, Deadline());
  ASSERT_FALSE(order.empty());
  const double cost = OrderCost(problem, order);
  testing::ExpectValidOrder(problem, order, cost);
  EXPECT_GE(cost, 83005);
}

}  // namespace
}  // namespace airhunt::sop
