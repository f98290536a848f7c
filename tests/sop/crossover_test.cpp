#include "airhunt/sop/crossover.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "airhunt/core/rng.hpp"
#include "test_util.hpp"

namespace airhunt::sop {
namespace {

// A uniformly chosen ready node at every step, from the precedence list as given (independent of
// the closure and reductions the code under test uses).
std::vector<int> RandomFeasibleOrder(const SopProblem& p, Rng& rng) {
  const int n = p.size();
  std::vector<int> missing(n, 0);
  for (const Precedence& q : p.precedences()) ++missing[q.after];
  std::vector<char> placed(n, 0);
  std::vector<int> order = {0};
  placed[0] = 1;
  while (static_cast<int>(order.size()) < n - 1) {
    std::vector<int> ready;
    for (int v = 1; v < n - 1; ++v) {
      if (!placed[v] && missing[v] == 0) ready.push_back(v);
    }
    const int v = ready[static_cast<std::size_t>(rng.UniformInt(0, static_cast<std::int64_t>(ready.size()) - 1))];
    placed[v] = 1;
    order.push_back(v);
    for (const Precedence& q : p.precedences()) {
      if (q.before == v) --missing[q.after];
    }
  }
  order.push_back(n - 1);
  return order;
}

TEST(SharedArcCrossoverTest, ChildrenOfRandomParentsAreFeasiblePermutations) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const double density = 0.05 * static_cast<double>(seed % 7);
    const SopProblem p = testing::RandomProblem(6 + static_cast<int>(seed % 15), density, seed);
    Rng rng(seed);
    const std::vector<int> a = RandomFeasibleOrder(p, rng);
    const std::vector<int> b = RandomFeasibleOrder(p, rng);
    ASSERT_TRUE(testing::FeasibleByList(p, a));
    const std::vector<int> child = SharedArcCrossover(p, a, b);
    testing::ExpectValidOrder(p, child, OrderCost(p, child));
    EXPECT_TRUE(testing::FeasibleByList(p, child)) << "seed " << seed;
  }
}

TEST(SharedArcCrossoverTest, EqualParentsGiveTheParent) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const SopProblem p = testing::RandomProblem(14, 0.1, seed);
    Rng rng(seed + 7);
    const std::vector<int> a = RandomFeasibleOrder(p, rng);
    EXPECT_EQ(SharedArcCrossover(p, a, a), a) << "seed " << seed;
  }
}

TEST(SharedArcCrossoverTest, KeepsArcsBothParentsShareWhenTheyStartTheOrder) {
  // Parents 0 1 2 3 4 5 6 7 and 0 1 2 3 7-free tail reversed: the shared prefix 0-1-2-3 must stay.
  const int n = 8;
  std::vector<double> costs(n * n, 10.0);
  const SopProblem p = SopProblem::Create(n, costs, {}).value();
  const std::vector<int> a = {0, 1, 2, 3, 4, 5, 6, 7};
  const std::vector<int> b = {0, 1, 2, 3, 6, 5, 4, 7};
  const std::vector<int> child = SharedArcCrossover(p, a, b);
  ASSERT_EQ(child.size(), a.size());
  EXPECT_EQ(std::vector<int>(child.begin(), child.begin() + 4), (std::vector<int>{0, 1, 2, 3}));
  testing::ExpectValidOrder(p, child, OrderCost(p, child));
}

TEST(SharedArcCrossoverTest, PrefersTheCheaperParentSuccessor) {
  // After 0 the parents disagree (1 vs 3); arc 0 -> 3 is cheaper, so the child goes there.
  const int n = 5;
  std::vector<double> costs(n * n, 10.0);
  costs[0 * n + 3] = 1.0;
  const SopProblem p = SopProblem::Create(n, costs, {}).value();
  const std::vector<int> child = SharedArcCrossover(p, {0, 1, 2, 3, 4}, {0, 3, 2, 1, 4});
  ASSERT_EQ(child.size(), 5U);
  EXPECT_EQ(child[1], 3);
}

}  // namespace
}  // namespace airhunt::sop
