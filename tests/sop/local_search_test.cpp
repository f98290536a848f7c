#include "airhunt/sop/local_search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "airhunt/sop/heuristic_solver.hpp"
#include "airhunt/sop/tsplib.hpp"
#include "test_util.hpp"

namespace airhunt::sop {
namespace {

// True when some feasible swap of adjacent segments lowers the cost (exhaustive check that uses
// only the precedence list, not the labelling of the code under test).
bool HasImprovingSwap(const SopProblem& p, const std::vector<int>& order) {
  const int n = p.size();
  const double base = OrderCost(p, order);
  for (int i = 1; i <= n - 3; ++i) {
    for (int j = i; j <= n - 3; ++j) {
      for (int k = j + 1; k <= n - 2; ++k) {
        std::vector<int> moved = order;
        std::rotate(moved.begin() + i, moved.begin() + j + 1, moved.begin() + k + 1);
        std::vector<int> pos(n);
        for (int q = 0; q < n; ++q) pos[moved[q]] = q;
        bool ok = true;
        for (const Precedence& pr : p.precedences()) ok = ok && pos[pr.before] < pos[pr.after];
        if (ok && OrderCost(p, moved) < base - 1e-9) return true;
      }
    }
  }
  return false;
}

using testing::FeasibleByList;
using testing::SymmetricProblem;

// The order after reconnecting L = order[i..j] and R = order[j+1..k] (built independently of the
// code under test).
std::vector<int> Reconnected(const std::vector<int>& order, int i, int j, int k, ExchangeKind kind) {
  std::vector<int> l(order.begin() + i, order.begin() + j + 1);
  std::vector<int> r(order.begin() + j + 1, order.begin() + k + 1);
  if (kind == ExchangeKind::kSwapReverseL || kind == ExchangeKind::kReverseBoth) std::reverse(l.begin(), l.end());
  if (kind == ExchangeKind::kSwapReverseR || kind == ExchangeKind::kReverseBoth) std::reverse(r.begin(), r.end());
  std::vector<int> out(order.begin(), order.begin() + i);
  const bool swapped = kind != ExchangeKind::kReverseBoth;
  for (int v : swapped ? r : l) out.push_back(v);
  for (int v : swapped ? l : r) out.push_back(v);
  out.insert(out.end(), order.begin() + k + 1, order.end());
  return out;
}

constexpr ExchangeKind kAllKinds[] = {ExchangeKind::kSwap, ExchangeKind::kSwapReverseL, ExchangeKind::kSwapReverseR,
                                      ExchangeKind::kReverseBoth};

// True when a feasible reconnection of the reversed-exchange neighbourhood lowers the cost. As
// documented in local_search.hpp, it contains the moves whose plain swap R L is feasible too.
bool HasImprovingReconnection(const SopProblem& p, const std::vector<int>& order) {
  const int n = p.size();
  const double base = OrderCost(p, order);
  for (int i = 1; i <= n - 3; ++i) {
    for (int j = i; j <= n - 3; ++j) {
      for (int k = j + 1; k <= n - 2; ++k) {
        if (!FeasibleByList(p, Reconnected(order, i, j, k, ExchangeKind::kSwap))) continue;
        for (ExchangeKind kind : kAllKinds) {
          const std::vector<int> moved = Reconnected(order, i, j, k, kind);
          if (FeasibleByList(p, moved) && OrderCost(p, moved) < base - 1e-9) return true;
        }
      }
    }
  }
  return false;
}

TEST(Sop3ExchangeTest, ApplyExchangeBuildsEachReconnectionAndReturnsItsCostChange) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const int n = 8 + static_cast<int>(seed % 5);
    const SopProblem problem = testing::RandomProblem(n, 0.0, seed);  // asymmetric costs
    Rng rng(seed);
    std::vector<int> order(n);
    for (int v = 0; v < n; ++v) order[v] = v;
    Sop3Exchange dut(problem, /*reversals=*/true, 0, false, /*reversed_exchanges=*/true);
    dut.SetOrder(order);
    for (int step = 0; step < 20; ++step) {
      const int i = static_cast<int>(rng.UniformInt(1, n - 3));
      const int j = static_cast<int>(rng.UniformInt(i, n - 3));
      const int k = static_cast<int>(rng.UniformInt(j + 1, n - 2));
      const ExchangeKind kind = kAllKinds[rng.UniformInt(0, 3)];
      const std::vector<int> before = dut.order();
      const std::vector<int> expected = Reconnected(before, i, j, k, kind);
      const double delta = dut.ApplyExchange(i, j, k, kind);
      ASSERT_EQ(dut.order(), expected) << "seed " << seed << " step " << step;
      EXPECT_NEAR(delta, OrderCost(problem, expected) - OrderCost(problem, before), 1e-9);
      EXPECT_NEAR(dut.cost(), OrderCost(problem, expected), 1e-9);
    }
  }
}

TEST(Sop3ExchangeTest, ApplyExchangeKindsOnAFixedOrder) {
  const SopProblem problem = testing::RandomProblem(8, 0.0, 4);
  const std::vector<int> identity = {0, 1, 2, 3, 4, 5, 6, 7};
  const std::pair<ExchangeKind, std::vector<int>> cases[] = {
      {ExchangeKind::kSwap, {0, 4, 5, 1, 2, 3, 6, 7}},
      {ExchangeKind::kSwapReverseL, {0, 4, 5, 3, 2, 1, 6, 7}},
      {ExchangeKind::kSwapReverseR, {0, 5, 4, 1, 2, 3, 6, 7}},
      {ExchangeKind::kReverseBoth, {0, 3, 2, 1, 5, 4, 6, 7}},
  };
  for (const auto& [kind, expected] : cases) {
    Sop3Exchange dut(problem);
    dut.SetOrder(identity);
    (void)dut.ApplyExchange(1, 3, 5, kind);
    EXPECT_EQ(dut.order(), expected);
  }
}

TEST(Sop3ExchangeTest, ReversedExchangesReachALocalOptimumOfTheirNeighbourhood) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const int n = 6 + static_cast<int>(seed % 9);
    const SopProblem problem = SymmetricProblem(n, 0.04 * static_cast<double>(seed % 6), seed);
    const std::vector<int> start = GreedyOrder(problem);
    Sop3Exchange dut(problem, /*reversals=*/true, 0, false, /*reversed_exchanges=*/true);
    dut.SetOrder(start);
    dut.Optimize(Deadline());
    testing::ExpectValidOrder(problem, dut.order(), dut.cost());
    EXPECT_LE(dut.cost(), OrderCost(problem, start));
    EXPECT_FALSE(HasImprovingReconnection(problem, dut.order())) << "seed " << seed;
  }
}

TEST(Sop3ExchangeTest, ReversedExchangesWithGainFilterStayFeasibleAndExact) {
  for (std::uint64_t seed = 1; seed <= 15; ++seed) {
    const SopProblem problem = SymmetricProblem(30, 0.02 * static_cast<double>(seed % 5), seed);
    Sop3Exchange dut(problem, /*reversals=*/true, 0, /*gain_filter=*/true, /*reversed_exchanges=*/true);
    dut.SetOrder(GreedyOrder(problem));
    Rng rng(seed);
    for (int round = 0; round < 20; ++round) {
      (void)dut.RandomSwap(rng, 6);
      dut.Optimize(Deadline());
      ASSERT_TRUE(CheckOrder(problem, dut.order()).ok()) << CheckOrder(problem, dut.order()).message();
      ASSERT_NEAR(dut.cost(), OrderCost(problem, dut.order()), 1e-6) << "seed " << seed;
    }
  }
}

TEST(Sop3ExchangeTest, ReachesALocalOptimumOfTheSwapNeighbourhood) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const int n = 6 + static_cast<int>(seed % 10);
    const SopProblem problem = testing::RandomProblem(n, 0.05 * static_cast<double>(seed % 7), seed);
    const std::vector<int> start = GreedyOrder(problem);
    Sop3Exchange dut(problem);
    dut.SetOrder(start);
    dut.Optimize(Deadline());
    testing::ExpectValidOrder(problem, dut.order(), dut.cost());
    EXPECT_LE(dut.cost(), OrderCost(problem, start));
    EXPECT_FALSE(HasImprovingSwap(problem, dut.order())) << "seed " << seed;
  }
}

TEST(Sop3ExchangeTest, RestrictedSearchVariantsStayFeasibleAndDoNotWorsen) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const SopProblem problem = testing::RandomProblem(25, 0.03 * static_cast<double>(seed % 5), seed);
    const std::vector<int> start = GreedyOrder(problem);
    for (const bool gain_filter : {false, true}) {
      Sop3Exchange dut(problem, /*reversals=*/false, /*max_segment=*/4, gain_filter);
      dut.SetOrder(start);
      dut.Optimize(Deadline());
      testing::ExpectValidOrder(problem, dut.order(), dut.cost());
      EXPECT_LE(dut.cost(), OrderCost(problem, start));
    }
  }
}

TEST(Sop3ExchangeTest, ReversalsFixASymmetricDetour) {
  // Symmetric costs on a line 0..5 visited as 0 1 4 3 2 5 (cost 9): reversing 4 3 2 reaches the
  // optimum 0 1 2 3 4 5 (cost 5) in one move.
  const int n = 6;
  std::vector<double> costs(n * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) costs[i * n + j] = std::abs(i - j);
  }
  const SopProblem problem = SopProblem::Create(n, costs, {}).value();
  Sop3Exchange dut(problem, /*reversals=*/true);
  dut.SetOrder({0, 1, 4, 3, 2, 5});
  dut.Optimize(Deadline());
  EXPECT_EQ(dut.cost(), 5.0);
  testing::ExpectValidOrder(problem, dut.order(), dut.cost());
}

TEST(Sop3ExchangeTest, ReversalRespectsPrecedenceInsideTheSegment) {
  // Same line, but 3 must precede 2: the reversed order 0 1 2 3 4 5 is forbidden; the best
  // feasible order has cost 7 (0 1 3 2 4 5: 1+2+1+2+1).
  const int n = 6;
  std::vector<double> costs(n * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) costs[i * n + j] = std::abs(i - j);
  }
  const SopProblem problem = SopProblem::Create(n, costs, {{3, 2}}).value();
  Sop3Exchange dut(problem, /*reversals=*/true);
  dut.SetOrder({0, 1, 4, 3, 2, 5});
  dut.Optimize(Deadline());
  testing::ExpectValidOrder(problem, dut.order(), dut.cost());
  EXPECT_GE(dut.cost(), 7.0);
}

TEST(Sop3ExchangeTest, RandomSwapsKeepTheOrderFeasibleAndTheCostExact) {
  const SopProblem problem = ReadSopFile(testing::DataDir() + "/rbg048a.sop").value();
  Sop3Exchange dut(problem);
  dut.SetOrder(GreedyOrder(problem));
  Rng rng(11);
  for (int k = 0; k < 300; ++k) {
    ASSERT_TRUE(dut.RandomSwap(rng, 8));
    ASSERT_TRUE(CheckOrder(problem, dut.order()).ok()) << CheckOrder(problem, dut.order()).message();
  }
  EXPECT_EQ(dut.cost(), OrderCost(problem, dut.order()));
  dut.Optimize(Deadline());
  testing::ExpectValidOrder(problem, dut.order(), dut.cost());
}

TEST(Sop3ExchangeTest, ApplySwapMovesSegmentsAndUpdatesCost) {
  const SopProblem problem = testing::RandomProblem(8, 0.0, 4);
  Sop3Exchange dut(problem);
  dut.SetOrder({0, 1, 2, 3, 4, 5, 6, 7});
  dut.ApplySwap(2, 3, 5);
  EXPECT_EQ(dut.order(), std::vector<int>({0, 1, 4, 5, 2, 3, 6, 7}));
  EXPECT_DOUBLE_EQ(dut.cost(), OrderCost(problem, dut.order()));
}

}  // namespace
}  // namespace airhunt::sop
