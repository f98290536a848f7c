#include "airhunt/planning/tour_strategies.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/rng.hpp"

namespace airhunt::planning {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Clusters at planar positions; the current pose at `start`; cost = Euclidean distance [s at 1 m/s].
TourProblem FromPositions(const Vec2d& start, const std::vector<Vec2d>& p, const std::vector<double>& values) {
  TourProblem t;
  t.values = values;
  const std::size_t n = p.size() + 1;
  t.costs_s.assign(n * n, 0.0);
  const auto at = [&](std::size_t i) { return i == 0 ? start : p[i - 1]; };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) t.costs_s[i * n + j] = (at(i) - at(j)).norm();
  return t;
}

// Brute-force minimum open tour (all permutations) honouring `prec` (cluster indices).
double BruteForceBest(const TourProblem& t, const std::vector<std::pair<int, int>>& prec) {
  std::vector<int> perm(static_cast<std::size_t>(t.num_clusters()));
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    std::vector<int> pos(perm.size());
    for (std::size_t i = 0; i < perm.size(); ++i) pos[perm[i]] = static_cast<int>(i);
    bool ok = true;
    for (const auto& [a, b] : prec) ok = ok && pos[a] < pos[b];
    if (ok) best = std::min(best, TourCost(t, perm));
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

bool Honours(const std::vector<int>& order, const std::vector<std::pair<int, int>>& prec) {
  std::vector<int> pos(order.size() + 64, -1);
  for (std::size_t i = 0; i < order.size(); ++i) pos[order[i]] = static_cast<int>(i);
  for (const auto& [a, b] : prec) {
    if (pos[a] < 0 || pos[b] < 0 || pos[a] > pos[b]) return false;
  }
  return true;
}

// `n` clusters at seeded random positions in a 300 m square with random values, start at 0.
TourProblem RandomProblem(std::uint64_t seed, int n, std::vector<double>* values) {
  Rng rng = RngStreams(seed).Stream("tour");
  std::vector<Vec2d> p;
  values->clear();
  for (int i = 0; i < n; ++i) {
    p.emplace_back(rng.Uniform01() * 300 - 150, rng.Uniform01() * 300 - 150);
    values->push_back(rng.Uniform01());
  }
  return FromPositions({0, 0}, p, *values);
}

TourResult Solve(TourStrategy s, const TourProblem& t, double two_stage_threshold = 0.5) {
  SimClock clock;
  TourResult r = PlanTour(s, t, TourOptions{}, two_stage_threshold, clock);
  EXPECT_TRUE(r.status.ok()) << r.status.ToString();
  return r;
}

TEST(TourStrategyName, RoundTripsThroughParse) {
  for (TourStrategy s : {TourStrategy::kSgcp, TourStrategy::kValueGreedy, TourStrategy::kScalarization,
                         TourStrategy::kTwoStage, TourStrategy::kGeometric}) {
    Result<TourStrategy> parsed = ParseTourStrategy(TourStrategyName(s));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, s);
  }
  EXPECT_STREQ(TourStrategyName(TourStrategy::kValueGreedy), "value-greedy");
  EXPECT_STREQ(TourStrategyName(TourStrategy::kTwoStage), "two-stage");
}

TEST(ParseTourStrategy, UnknownNameListsTheValidOnes) {
  Result<TourStrategy> r = ParseTourStrategy("greedy");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), HasSubstr("'greedy'"));
  EXPECT_THAT(r.status().message(), HasSubstr("sgcp, value-greedy, scalarization, two-stage, geometric"));
}

TEST(TourOptions, ValidateQuotesBadValues) {
  EXPECT_EQ(TourOptions{}.Validate(), "");
  TourOptions o;
  o.rho = -0.1;
  EXPECT_THAT(o.Validate(), HasSubstr("rho = -0.1"));
  o = TourOptions{};
  o.sop_max_iterations = 0;
  EXPECT_THAT(o.Validate(), HasSubstr("sop_max_iterations = 0"));
  o = TourOptions{};
  o.sop_chain_max_arcs = -1.0;
  EXPECT_THAT(o.Validate(), HasSubstr("sop_chain_max_arcs = -1"));
  o = TourOptions{};
  o.sop_greedy_starts = -1;
  EXPECT_THAT(o.Validate(), HasSubstr("sop_greedy_starts = -1"));
}

TEST(PlanTour, MalformedProblemIsInvalidArgument) {
  TourProblem t;
  t.values = {0.5, 0.5};
  t.costs_s = {0, 1, 1, 1, 0, 1, 1, 1};  // 8 entries, needs 9
  SimClock clock;
  const TourResult r = PlanTour(TourStrategy::kSgcp, t, TourOptions{}, 0.5, clock);
  EXPECT_EQ(r.status.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status.message(), HasSubstr("3 x 3"));
}

TEST(ValueGapPrecedences, OnlyGapsAboveRho) {
  const auto p = ValueGapPrecedences({0.92, 0.85, 0.62}, 0.15);
  // A(0.92) before C(0.62) and B(0.85) before C; A and B are within rho (paper Fig. (a)).
  EXPECT_THAT(p, ElementsAre(std::pair<int, int>{0, 2}, std::pair<int, int>{1, 2}));
}

TEST(PlanTour, EqualValuesGiveThePureDistanceTour) {
  // Five clusters on a zig-zag; all values equal, so no precedence and sgcp == geometric optimum.
  const std::vector<Vec2d> p = {{10, 0}, {-5, 3}, {20, 2}, {-12, -1}, {4, 6}};
  const TourProblem t = FromPositions({0, 0}, p, std::vector<double>(p.size(), 0.6));
  const TourResult sgcp = Solve(TourStrategy::kSgcp, t);
  const TourResult geo = Solve(TourStrategy::kGeometric, t);
  EXPECT_TRUE(sgcp.precedences.empty());
  EXPECT_EQ(sgcp.order, geo.order);
  EXPECT_NEAR(sgcp.cost_s, BruteForceBest(t, {}), 1e-9);
}

TEST(PlanTour, FarHighValueClusterFirstUnderSgcpButNotGeometric) {
  // Three near low-value clusters to the east, one high-value cluster 30 m west.
  const std::vector<Vec2d> p = {{4, 0}, {8, 1}, {12, 0}, {-30, 0}};
  const TourProblem t = FromPositions({0, 0}, p, {0.2, 0.25, 0.2, 0.9});
  const TourResult sgcp = Solve(TourStrategy::kSgcp, t);
  const TourResult geo = Solve(TourStrategy::kGeometric, t);
  ASSERT_EQ(sgcp.order.size(), 4u);
  EXPECT_EQ(sgcp.order.front(), 3);
  EXPECT_EQ(geo.order.back(), 3);
  EXPECT_NEAR(geo.cost_s, BruteForceBest(t, {}), 1e-9);
}

TEST(PlanTour, SimilarHighValuesAreOrderedByDistance) {
  // Two high values within rho of each other: the nearer one first, then the farther one, then
  // the low-value cluster beyond them that both must precede (value-greedy would go 0, 1, 2 and
  // double back).
  const std::vector<Vec2d> p = {{20, 8}, {10, 0}, {25, 10}};
  const TourProblem t = FromPositions({0, 0}, p, {0.85, 0.8, 0.3});
  const TourResult r = Solve(TourStrategy::kSgcp, t);
  EXPECT_THAT(r.order, ElementsAre(1, 0, 2));
  EXPECT_THAT(r.precedences, ElementsAre(std::pair<int, int>{0, 2}, std::pair<int, int>{1, 2}));
}

TEST(PlanTour, SgcpAlwaysHonoursThePrecedenceSetAndIsOptimalUnderIt) {
  Rng rng = RngStreams(7).Stream("tour");
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 3 + static_cast<int>(rng.UniformInt(0, 4));  // 3..7 clusters: brute force is cheap
    std::vector<Vec2d> p;
    std::vector<double> v;
    for (int i = 0; i < n; ++i) {
      p.emplace_back(rng.Uniform01() * 60 - 30, rng.Uniform01() * 60 - 30);
      v.push_back(rng.Uniform01());
    }
    const TourProblem t = FromPositions({0, 0}, p, v);
    const TourResult r = Solve(TourStrategy::kSgcp, t);
    ASSERT_EQ(static_cast<int>(r.order.size()), n);
    EXPECT_EQ(r.precedences, ValueGapPrecedences(v, 0.15));
    EXPECT_TRUE(Honours(r.order, ValueGapPrecedences(v, 0.15))) << "trial " << trial;
    EXPECT_NEAR(r.cost_s, BruteForceBest(t, r.precedences), 1e-6) << "trial " << trial;
  }
}

TEST(PlanTour, LargeInstancesStillHonourPrecedence) {
  std::vector<double> v;
  const TourProblem t = RandomProblem(11, 40, &v);
  const TourResult r = Solve(TourStrategy::kSgcp, t);
  ASSERT_EQ(r.order.size(), 40u);
  EXPECT_TRUE(Honours(r.order, ValueGapPrecedences(v, 0.15)));
  std::vector<int> sorted = r.order;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 40; ++i) EXPECT_EQ(sorted[i], i);
}

TEST(PlanTour, WithOrWithoutThePolishTheToursAreCompleteAndHonourPrecedence) {
  std::vector<double> v;
  const TourProblem t = RandomProblem(12, 60, &v);
  for (bool polish : {false, true}) {
    TourOptions o;
    o.sop_polish = polish;
    for (TourStrategy s : {TourStrategy::kSgcp, TourStrategy::kGeometric}) {
      SimClock clock;
      const TourResult r = PlanTour(s, t, o, 0.5, clock);
      ASSERT_TRUE(r.status.ok()) << r.status.ToString();
      std::vector<int> sorted = r.order;
      std::sort(sorted.begin(), sorted.end());
      ASSERT_EQ(sorted.size(), 60u);
      for (int i = 0; i < 60; ++i) EXPECT_EQ(sorted[i], i);
      if (s == TourStrategy::kSgcp) {
        EXPECT_TRUE(Honours(r.order, ValueGapPrecedences(v, 0.15))) << "polish " << polish;
      }
    }
  }
}

TEST(PlanTour, AWarmStartIsRepairedCompletedAndNeverCostsMoreThanItself) {
  std::vector<double> v;
  const TourProblem base = RandomProblem(13, 80, &v);
  TourOptions o;
  o.sop_greedy_starts = 0;  // the warm start alone seeds the search
  SimClock clock;
  const TourResult cold = PlanTour(TourStrategy::kSgcp, base, TourOptions{}, 0.5, clock);
  ASSERT_TRUE(cold.status.ok());
  const auto complete = [](std::vector<int> order, int n) {
    std::sort(order.begin(), order.end());
    std::vector<int> all(static_cast<std::size_t>(n));
    std::iota(all.begin(), all.end(), 0);
    return order == all;
  };
  // The previous order as it is: the result is no worse than it.
  TourProblem t = base;
  t.initial_order = cold.order;
  const TourResult same = PlanTour(TourStrategy::kSgcp, t, o, 0.5, clock);
  ASSERT_TRUE(same.status.ok());
  EXPECT_LE(same.cost_s, cold.cost_s + 1e-9);
  // A previous order that breaks precedences, leaves clusters out and names unknown ones.
  t.initial_order.assign(cold.order.rbegin(), cold.order.rend());
  t.initial_order.resize(50);
  t.initial_order.push_back(500);
  t.initial_order.push_back(-3);
  for (TourStrategy s : {TourStrategy::kSgcp, TourStrategy::kGeometric, TourStrategy::kTwoStage}) {
    const TourResult r = PlanTour(s, t, o, 0.5, clock);
    ASSERT_TRUE(r.status.ok()) << TourStrategyName(s) << ": " << r.status.ToString();
    if (s != TourStrategy::kTwoStage) {
      EXPECT_TRUE(complete(r.order, 80)) << TourStrategyName(s);
    }
    if (s == TourStrategy::kSgcp) {
      EXPECT_TRUE(Honours(r.order, ValueGapPrecedences(v, 0.15)));
    }
  }
  // Off, the initial order is ignored: the same tour as with none.
  o.sop_warm_start = false;
  TourProblem plain = base;
  EXPECT_EQ(PlanTour(TourStrategy::kSgcp, t, o, 0.5, clock).order, PlanTour(TourStrategy::kSgcp, plain, o, 0.5, clock).order);
}

TEST(PlanTour, FigureCaseValueGreedyRevisitsAndScalarizationDefers) {
  // Paper Fig. (c)-(f): two comparable high-value regions A (west) and B (east) at 25 m, each
  // with a slightly lower-valued neighbour (A2, B2), and a nearby low-value cluster L.
  //   index: 0 = A(0.92), 1 = B(0.90), 2 = A2(0.88), 3 = B2(0.86), 4 = L(0.3)
  const std::vector<Vec2d> p = {{-25, 0}, {25, 0}, {-28, 4}, {28, 4}, {2, 2}};
  const std::vector<double> v = {0.92, 0.90, 0.88, 0.86, 0.3};
  const TourProblem t = FromPositions({0, 0}, p, v);

  // Value-greedy goes A, B, A2, B2: it crosses the scene three times (revisits each side).
  const TourResult greedy = Solve(TourStrategy::kValueGreedy, t);
  EXPECT_THAT(greedy.order, ElementsAre(0, 1, 2, 3, 4));
  // Scalarization takes the nearby low-value L first: it defers both high-value regions.
  const TourResult scal = Solve(TourStrategy::kScalarization, t);
  EXPECT_EQ(scal.order.front(), 4);
  // SGCP: the high values are within rho of each other, so it finishes one side before the other
  // and leaves L (far below them) for last.
  const TourResult sgcp = Solve(TourStrategy::kSgcp, t);
  ASSERT_EQ(sgcp.order.size(), 5u);
  EXPECT_EQ(sgcp.order.back(), 4);
  const auto side = [&](int i) { return p[i].x() < 0 ? -1 : 1; };
  EXPECT_EQ(side(sgcp.order[0]), side(sgcp.order[1]));
  EXPECT_EQ(side(sgcp.order[2]), side(sgcp.order[3]));
  EXPECT_LT(sgcp.cost_s, greedy.cost_s * 0.7);
}

TEST(PlanTour, TwoStageKeepsOnlyClustersAboveTheThreshold) {
  const std::vector<Vec2d> p = {{5, 0}, {10, 0}, {-5, 0}, {-10, 0}};
  const TourProblem t = FromPositions({0, 0}, p, {0.2, 0.7, 0.6, 0.1});
  const TourResult r = Solve(TourStrategy::kTwoStage, t, 0.5);
  // Only clusters 1 and 2 qualify, visited distance-optimally (nearer -5 first, then +10).
  EXPECT_THAT(r.order, ElementsAre(2, 1));
  // No cluster above the threshold: all of them, distance-optimal.
  const TourResult all = Solve(TourStrategy::kTwoStage, t, 0.95);
  EXPECT_EQ(all.order.size(), 4u);
  EXPECT_NEAR(all.cost_s, BruteForceBest(t, {}), 1e-9);
}

TEST(PlanTour, SingleAndNoCluster) {
  const TourProblem one = FromPositions({0, 0}, {{3, 4}}, {0.5});
  for (TourStrategy s : {TourStrategy::kSgcp, TourStrategy::kGeometric, TourStrategy::kValueGreedy,
                         TourStrategy::kScalarization, TourStrategy::kTwoStage}) {
    const TourResult r = Solve(s, one, 0.0);
    EXPECT_THAT(r.order, ElementsAre(0)) << TourStrategyName(s);
    EXPECT_NEAR(r.cost_s, 5.0, 1e-12);
  }
  const TourProblem none = FromPositions({0, 0}, {}, {});
  EXPECT_TRUE(Solve(TourStrategy::kSgcp, none).order.empty());
}

}  // namespace
}  // namespace airhunt::planning
