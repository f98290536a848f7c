#include "airhunt/sop/solver.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/sop/tsplib.hpp"
#include "test_util.hpp"

namespace airhunt::sop {
namespace {

using ::testing::HasSubstr;

TEST(SolveSopTest, SmallInstanceIsSolvedExactly) {
  const SopProblem problem = ReadSopFile(testing::DataDir() + "/br17.12.sop").value();
  SteadyClock clock;
  const SopResult dut = SolveSop(problem, SopOptions{}, clock).value();
  EXPECT_EQ(dut.status, SopStatus::kOptimal);
  EXPECT_TRUE(dut.proven_optimal);
  EXPECT_EQ(dut.algorithm, SopAlgorithm::kExact);
  EXPECT_EQ(dut.cost, 55);
  testing::ExpectValidOrder(problem, dut.order, dut.cost);
  EXPECT_GE(dut.elapsed_s, 0.0);
}

TEST(SolveSopTest, CyclicPrecedenceIsInfeasibleAndNamesTheCycle) {
  const SopProblem problem =
      SopProblem::Create(7, std::vector<double>(49, 1.0), {{3, 5}, {5, 3}}).value();
  SimClock clock;
  const SopResult dut = SolveSop(problem, SopOptions{}, clock).value();
  EXPECT_EQ(dut.status, SopStatus::kInfeasible);
  EXPECT_THAT(dut.message, HasSubstr("3 -> 5 -> 3"));
  EXPECT_TRUE(dut.order.empty());
}

TEST(SolveSopTest, InvalidOptionsAreAnError) {
  const SopProblem problem = testing::RandomProblem(5, 0.0, 1);
  SimClock clock;
  SopOptions options;
  options.time_limit_s = -2.0;
  const Status s = SolveSop(problem, options, clock).status();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("-2"));
}

TEST(SolveSopTest, LargerInstanceUsesTheHeuristicDeterministically) {
  const SopProblem problem = ReadSopFile(testing::DataDir() + "/ESC47.sop").value();
  SimClock clock;
  SopOptions options;
  options.time_limit_s = 0.0;
  options.max_iterations = 100;
  options.seed = 3;
  options.heuristic.beam_max_width = 512;
  const SopResult a = SolveSop(problem, options, clock).value();
  const SopResult b = SolveSop(problem, options, clock).value();
  EXPECT_EQ(a.status, SopStatus::kFeasible);
  EXPECT_EQ(a.algorithm, SopAlgorithm::kHeuristic);
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(a.iterations, 100);
  testing::ExpectValidOrder(problem, a.order, a.cost);
  EXPECT_GE(a.cost, 1288);  // published optimum
}

TEST(SolveSopTest, AnInfeasibleInitialOrderIsAnErrorNamingIt) {
  const SopProblem problem = SopProblem::Create(5, std::vector<double>(25, 1.0), {{2, 1}}).value();
  SimClock clock;
  const std::vector<int> initial{0, 1, 2, 3, 4};
  const Status s = SolveSop(problem, SopOptions{}, clock, &initial).status();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("initial order"));
  EXPECT_THAT(s.message(), HasSubstr("node 2 must come before node 1"));
}

TEST(SolveSopTest, AWarmStartAloneIsNeverWorsenedAndWithoutOneTheGreedyStillRuns) {
  const SopProblem problem = testing::RandomProblem(30, 0.1, 5);
  SimClock clock;
  SopOptions options;
  options.time_limit_s = 0.0;
  options.max_iterations = 5;
  options.exact_max_nodes = 0;
  const SopResult cold = SolveSop(problem, options, clock).value();
  options.heuristic.greedy_starts = 0;
  const SopResult greedy_only = SolveSop(problem, options, clock).value();  // no initial: greedy anyway
  ASSERT_EQ(greedy_only.status, SopStatus::kFeasible);
  testing::ExpectValidOrder(problem, greedy_only.order, greedy_only.cost);
  // Warm-started from the cold run's order with no other construction: the result costs no more.
  const SopResult warm = SolveSop(problem, options, clock, &cold.order).value();
  ASSERT_EQ(warm.status, SopStatus::kFeasible);
  testing::ExpectValidOrder(problem, warm.order, warm.cost);
  EXPECT_LE(warm.cost, cold.cost);
}

TEST(SolveSopTest, RandomInstancesMatchBruteForceThroughTheFacade) {
  SimClock clock;
  SopOptions options;
  options.time_limit_s = 0.0;
  options.max_iterations = 200;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const SopProblem problem = testing::RandomProblem(4 + static_cast<int>(seed % 7), 0.2, seed);
    const SopResult dut = SolveSop(problem, options, clock).value();
    ASSERT_EQ(dut.status, SopStatus::kOptimal);
    EXPECT_EQ(dut.cost, testing::BruteForceOptimum(problem));
    testing::ExpectValidOrder(problem, dut.order, dut.cost);
  }
}

TEST(SolveSopTest, FallsBackToTheHeuristicWhenTheExactDpHitsTheMemoryCap) {
  const SopProblem problem = testing::RandomProblem(18, 0.0, 8);
  SimClock clock;
  SopOptions options;
  options.time_limit_s = 0.0;
  options.max_iterations = 50;
  options.memory_limit_mb = 0.5;
  const SopResult dut = SolveSop(problem, options, clock).value();
  EXPECT_EQ(dut.status, SopStatus::kFeasible);
  EXPECT_EQ(dut.algorithm, SopAlgorithm::kExactThenHeuristic);
  EXPECT_EQ(dut.exact_status, ExactStatus::kMemoryLimit);
  testing::ExpectValidOrder(problem, dut.order, dut.cost);
}

TEST(SopOptionsTest, LoadsFromYamlAndRejectsUnknownKeys) {
  SopOptions options;
  ASSERT_TRUE(LoadOptionsFromYaml("time_limit_s: 2.5\nseed: 9\nheuristic:\n  perturbation_swaps: 4\n", "x.yaml",
                                  &options)
                  .ok());
  EXPECT_EQ(options.time_limit_s, 2.5);
  EXPECT_EQ(options.seed, 9u);
  EXPECT_EQ(options.heuristic.perturbation_swaps, 4);
  EXPECT_EQ(options.Validate(), "");
  const Status bad = LoadOptionsFromYaml("time_limit: 2\n", "x.yaml", &options);
  EXPECT_FALSE(bad.ok());
  EXPECT_THAT(bad.message(), HasSubstr("time_limit"));
}

TEST(SopOptionsTest, ValidateNamesTheField) {
  SopOptions options;
  options.exact_time_fraction = 1.5;
  EXPECT_THAT(options.Validate(), HasSubstr("exact_time_fraction"));
  options = SopOptions{};
  options.heuristic.perturbation_swaps = 0;
  EXPECT_THAT(options.Validate(), HasSubstr("heuristic.perturbation_swaps"));
}

TEST(SopStatusTest, NamesAreStable) {
  EXPECT_STREQ(SopStatusName(SopStatus::kOptimal), "optimal");
  EXPECT_STREQ(SopStatusName(SopStatus::kFeasible), "feasible");
  EXPECT_STREQ(SopStatusName(SopStatus::kInfeasible), "infeasible");
  EXPECT_STREQ(SopStatusName(SopStatus::kTimeLimitWithoutSolution), "time_limit_without_solution");
}

}  // namespace
}  // namespace airhunt::sop
