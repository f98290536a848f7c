#include "airhunt/sop/candidate_search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "airhunt/sop/heuristic_solver.hpp"
#include "test_util.hpp"

namespace airhunt::sop {
namespace {

using testing::FeasibleByList;
using testing::SymmetricProblem;

// Built independently of the code under test.
std::vector<int> Reversed(std::vector<int> order, int s, int e) {
  std::reverse(order.begin() + s, order.begin() + e + 1);
  return order;
}

std::vector<int> Moved(const std::vector<int>& order, int s, int e, int q, bool reversed) {
  std::vector<int> seg(order.begin() + s, order.begin() + e + 1);
  if (reversed) std::reverse(seg.begin(), seg.end());
  std::vector<int> out;
  for (int p = 0; p < static_cast<int>(order.size()); ++p) {
    if (p >= s && p <= e) continue;
    out.push_back(order[p]);
    if (p == q) out.insert(out.end(), seg.begin(), seg.end());
  }
  return out;
}

TEST(CandidateSearchTest, CandidateListsHoldTheCheapestUsableArcs) {
  const SopProblem p = SymmetricProblem(12, 0.2, 5);
  const CandidateSearch cs(p, 4, 3);
  for (int v = 0; v < p.size() - 1; ++v) {
    const std::vector<int>& out = cs.OutCandidates(v);
    ASSERT_EQ(out.size(), 4U) << v;
    double worst_kept = 0.0;
    for (int w : out) {
      EXPECT_TRUE(p.ArcAllowed(v, w));
      EXPECT_NE(w, 0);
      worst_kept = std::max(worst_kept, p.cost(v, w));
    }
    for (int w = 1; w < p.size(); ++w) {
      if (!p.ArcAllowed(v, w) || std::find(out.begin(), out.end(), w) != out.end()) continue;
      EXPECT_GE(p.cost(v, w), worst_kept) << v << " -> " << w;
    }
  }
  EXPECT_TRUE(cs.OutCandidates(p.size() - 1).empty());
  EXPECT_TRUE(cs.InCandidates(0).empty());
}

TEST(CandidateSearchTest, EveryMoveDeltaMatchesTheRecomputedCostAndFeasibilityMatchesTheList) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    for (double density : {0.0, 0.15, 0.4}) {
      const int n = 10;
      const SopProblem p = seed % 2 == 0 ? SymmetricProblem(n, density, seed) : testing::RandomProblem(n, density, seed);
      CandidateSearch cs(p, 3, 3);
      const std::vector<int> base = GreedyOrder(p);
      cs.SetOrder(base);
      const double base_cost = OrderCost(p, base);
      for (int s = 1; s <= n - 2; ++s) {
        for (int e = s + 1; e <= n - 2; ++e) {
          const std::vector<int> want = Reversed(base, s, e);
          EXPECT_NEAR(cs.ReversalDelta(s, e), OrderCost(p, want) - base_cost, 1e-9);
          EXPECT_EQ(cs.ReversalFeasible(s, e), FeasibleByList(p, want)) << s << ".." << e;
        }
      }
      for (int s = 1; s <= n - 2; ++s) {
        for (int e = s; e <= std::min(n - 2, s + 3); ++e) {
          for (int q = 0; q <= n - 2; ++q) {
            if (q >= s - 1 && q <= e) continue;
            for (bool rev : {false, true}) {
              const std::vector<int> want = Moved(base, s, e, q, rev);
              EXPECT_NEAR(cs.MoveDelta(s, e, q, rev), OrderCost(p, want) - base_cost, 1e-9);
              EXPECT_EQ(cs.MoveFeasible(s, e, q, rev), FeasibleByList(p, want))
                  << "seed " << seed << " move " << s << ".." << e << " after " << q << " rev " << rev;
              if (cs.MoveFeasible(s, e, q, rev)) {
                cs.ApplyMove(s, e, q, rev);
                EXPECT_EQ(cs.order(), want);
                EXPECT_NEAR(cs.cost(), OrderCost(p, want), 1e-9);
                cs.Restore(base, base_cost);
              }
            }
          }
        }
      }
    }
  }
}

TEST(CandidateSearchTest, ApplyReversalBuildsTheReversedOrder) {
  const SopProblem p = SymmetricProblem(9, 0.0, 3);
  CandidateSearch cs(p, 3, 2);
  const std::vector<int> base = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  cs.SetOrder(base);
  cs.ApplyReversal(2, 6);
  const std::vector<int> want = {0, 1, 6, 5, 4, 3, 2, 7, 8};
  EXPECT_EQ(cs.order(), want);
  EXPECT_NEAR(cs.cost(), OrderCost(p, want), 1e-9);
}

// With candidate lists holding every node (k = n), a local optimum has no improving feasible
// 2-opt move (with symmetric costs every improving one has a cheaper new arc at one end, which the
// search tries) and no improving feasible Or-opt move of its neighbourhood: those where a new arc
// at an end of the moved segment costs less than removing the segment saves.
TEST(CandidateSearchTest, LocalOptimumHasNoImprovingMoveOfItsNeighbourhood) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const int n = 11;
    const SopProblem p = SymmetricProblem(n, seed % 3 == 0 ? 0.0 : 0.15, seed);
    const int max_seg = 3;
    CandidateSearch cs(p, n, max_seg);
    cs.SetOrder(GreedyOrder(p));
    // Don't-look bits may leave a node unsearched after a distant change; a full pass that finds
    // nothing is a local optimum.
    for (int pass = 0; pass < 100; ++pass) {
      cs.SetOrder(cs.order());
      if (cs.Optimize(Deadline()) == 0) break;
    }
    const std::vector<int> o = cs.order();
    ASSERT_TRUE(FeasibleByList(p, o));
    const double base = OrderCost(p, o);
    EXPECT_NEAR(cs.cost(), base, 1e-9);
    for (int s = 1; s <= n - 2; ++s) {
      for (int e = s + 1; e <= n - 2; ++e) {
        const std::vector<int> r = Reversed(o, s, e);
        // 2-opt with symmetric costs: an improving move has a cheaper new arc at o[s-1] or o[e+1].
        if (FeasibleByList(p, r)) {
          EXPECT_GE(OrderCost(p, r), base - 1e-9) << "reversal " << s << ".." << e;
        }
      }
    }
    for (int s = 1; s <= n - 2; ++s) {
      for (int e = s; e <= std::min(n - 2, s + max_seg - 1); ++e) {
        const double gain = p.cost(o[s - 1], o[s]) + p.cost(o[e], o[e + 1]) - p.cost(o[s - 1], o[e + 1]);
        for (int q = 0; q <= n - 2; ++q) {
          if (q >= s - 1 && q <= e) continue;
          for (bool rev : {false, true}) {
            if (rev && e == s) continue;
            const int head = rev ? o[e] : o[s];
            const int tail = rev ? o[s] : o[e];
            // The neighbourhood: one of the two new arcs at the segment is cheaper than the gain.
            if (p.cost(o[q], head) >= gain && p.cost(tail, o[q + 1]) >= gain) continue;
            const std::vector<int> m = Moved(o, s, e, q, rev);
            if (FeasibleByList(p, m)) {
              EXPECT_GE(OrderCost(p, m), base - 1e-9) << "seed " << seed << " move " << s << ".." << e << " after " << q;
            }
          }
        }
      }
    }
  }
}

TEST(CandidateSearchTest, KicksAndSearchKeepRandomOrdersFeasibleAndCostsExact) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const int n = 40;
    const SopProblem p = seed % 2 == 0 ? SymmetricProblem(n, 0.05, seed) : testing::RandomProblem(n, 0.1, seed);
    CandidateSearch cs(p, 6, 3);
    cs.SetOrder(GreedyOrder(p));
    Rng rng(seed);
    double last = 0.0;
    for (int it = 0; it < 200; ++it) {
      (void)cs.Kick(rng, 8);
      ASSERT_TRUE(FeasibleByList(p, cs.order()));
      cs.Optimize(Deadline());
      ASSERT_TRUE(FeasibleByList(p, cs.order())) << "seed " << seed << " iteration " << it;
      ASSERT_TRUE(CheckOrder(p, cs.order()).ok());
      last = cs.cost();
      ASSERT_NEAR(last, OrderCost(p, cs.order()), 1e-6);
    }
  }
}

TEST(CandidateSearchTest, ChainsKeepRandomOrdersFeasibleCostsExactAndRunsDeterministic) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const int n = 40;
    const SopProblem p = seed % 2 == 0 ? SymmetricProblem(n, 0.05, seed) : testing::RandomProblem(n, 0.1, seed);
    const auto run = [&]() {
      CandidateSearch cs(p, 6, 3);
      // Any first move is allowed, so every unsuccessful search tries a chain.
      cs.SetChainMaxDelta(1e9);
      cs.SetOrder(GreedyOrder(p));
      Rng rng(seed);
      std::vector<double> costs;
      for (int it = 0; it < 100; ++it) {
        (void)cs.Kick(rng, 8);
        const double before = cs.cost();
        cs.Optimize(Deadline());
        EXPECT_LE(cs.cost(), before + 1e-9) << "seed " << seed << " iteration " << it;
        EXPECT_TRUE(FeasibleByList(p, cs.order())) << "seed " << seed << " iteration " << it;
        EXPECT_NEAR(cs.cost(), OrderCost(p, cs.order()), 1e-6);
        costs.push_back(cs.cost());
      }
      return std::make_pair(cs.order(), costs);
    };
    EXPECT_EQ(run(), run()) << "seed " << seed;
  }
}

// A chain finds improvements that single moves cannot, so from the same starts the chained search
// ends lower in total and strictly lower on several of them.
TEST(CandidateSearchTest, ChainsReachLocalOptimaNoWorseOverall) {
  double plain_total = 0.0;
  double chained_total = 0.0;
  int chained_better = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const SopProblem p = SymmetricProblem(50, 0.02, seed);
    CandidateSearch plain(p, 8, 3);
    CandidateSearch chained(p, 8, 3);
    chained.SetChainMaxDelta(1e9);
    plain.SetOrder(GreedyOrder(p));
    chained.SetOrder(GreedyOrder(p));
    plain.Optimize(Deadline());
    chained.Optimize(Deadline());
    testing::ExpectValidOrder(p, chained.order(), chained.cost());
    plain_total += plain.cost();
    chained_total += chained.cost();
    if (chained.cost() < plain.cost() - 1e-9) ++chained_better;
  }
  EXPECT_LT(chained_total, plain_total);
  EXPECT_GE(chained_better, 3);
}

TEST(CandidateSearchTest, ImprovesAGreedyOrderOnASymmetricInstance) {
  const SopProblem p = SymmetricProblem(60, 0.02, 11);
  CandidateSearch cs(p, 8, 3);
  const std::vector<int> greedy = GreedyOrder(p);
  cs.SetOrder(greedy);
  const std::int64_t moves = cs.Optimize(Deadline());
  EXPECT_GT(moves, 0);
  EXPECT_LT(cs.cost(), OrderCost(p, greedy));
  testing::ExpectValidOrder(p, cs.order(), cs.cost());
}

}  // namespace
}  // namespace airhunt::sop
