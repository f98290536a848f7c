#pragma once
// Shared helpers of the SOP tests: random instances and a brute-force reference solver.

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "airhunt/core/rng.hpp"
#include "airhunt/sop/problem.hpp"

namespace airhunt::sop::testing {

inline std::string DataDir() { return std::string(AIRHUNT_DATA_DIR) + "/sop"; }

// A random acyclic instance: integer costs in [0, 100], each pair of inner nodes that is ordered
// in a hidden random permutation gets a precedence with probability `density`.
inline SopProblem RandomProblem(int n, double density, std::uint64_t seed, bool integer_costs = true) {
  Rng rng(seed);
  std::vector<double> costs(static_cast<std::size_t>(n) * n);
  for (double& c : costs) c = integer_costs ? static_cast<double>(rng.UniformInt(0, 100)) : rng.Uniform(0.0, 10.0);
  std::vector<int> hidden;
  for (int v = 1; v < n - 1; ++v) hidden.push_back(v);
  for (int k = static_cast<int>(hidden.size()) - 1; k > 0; --k) {
    std::swap(hidden[k], hidden[static_cast<std::size_t>(rng.UniformInt(0, k))]);
  }
  std::vector<Precedence> prec;
  for (std::size_t a = 0; a < hidden.size(); ++a) {
    for (std::size_t b = a + 1; b < hidden.size(); ++b) {
      if (rng.Bernoulli(density)) prec.push_back({hidden[a], hidden[b]});
    }
  }
  return SopProblem::Create(n, std::move(costs), std::move(prec)).value();
}

// A random instance with symmetric integer costs in [1, 100] and the precedences of RandomProblem.
inline SopProblem SymmetricProblem(int n, double density, std::uint64_t seed) {
  const SopProblem base = RandomProblem(n, density, seed);
  Rng rng(seed + 1000);
  std::vector<double> costs(static_cast<std::size_t>(n) * n);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      costs[i * n + j] = costs[j * n + i] = static_cast<double>(rng.UniformInt(1, 100));
    }
  }
  return SopProblem::Create(n, std::move(costs), base.precedences()).value();
}

// Feasibility checked against the precedence list as given (independent of the solvers' labels).
inline bool FeasibleByList(const SopProblem& p, const std::vector<int>& order) {
  std::vector<int> pos(p.size());
  for (int q = 0; q < p.size(); ++q) pos[order[q]] = q;
  for (const Precedence& pr : p.precedences()) {
    if (pos[pr.before] > pos[pr.after]) return false;
  }
  return true;
}

// Minimum cost over all feasible orders by enumerating permutations (n <= 10), independent of the
// solvers: feasibility is checked against the precedence list as given, plus start/end.
inline double BruteForceOptimum(const SopProblem& p) {
  const int n = p.size();
  std::vector<int> inner;
  for (int v = 1; v < n - 1; ++v) inner.push_back(v);
  double best = std::numeric_limits<double>::infinity();
  do {
    std::vector<int> pos(n);
    pos[0] = 0;
    pos[n - 1] = n - 1;
    for (std::size_t k = 0; k < inner.size(); ++k) pos[inner[k]] = static_cast<int>(k) + 1;
    bool ok = true;
    for (const Precedence& q : p.precedences()) ok = ok && pos[q.before] < pos[q.after];
    if (!ok) continue;
    double c = p.cost(0, inner.empty() ? n - 1 : inner.front());
    for (std::size_t k = 1; k < inner.size(); ++k) c += p.cost(inner[k - 1], inner[k]);
    if (!inner.empty()) c += p.cost(inner.back(), n - 1);
    best = std::min(best, c);
  } while (std::next_permutation(inner.begin(), inner.end()));
  return best;
}

// Checks a returned order independently of CheckOrder: permutation, fixed ends, precedences as
// given, and that `cost` equals the recomputed path cost.
inline void ExpectValidOrder(const SopProblem& p, const std::vector<int>& order, double cost) {
  const int n = p.size();
  ASSERT_EQ(static_cast<int>(order.size()), n);
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (int v = 0; v < n; ++v) ASSERT_EQ(sorted[v], v) << "not a permutation";
  EXPECT_EQ(order.front(), 0);
  EXPECT_EQ(order.back(), n - 1);
  std::vector<int> pos(n);
  for (int k = 0; k < n; ++k) pos[order[k]] = k;
  for (const Precedence& q : p.precedences()) {
    EXPECT_LT(pos[q.before], pos[q.after]) << q.before << " must precede " << q.after;
  }
  double c = 0.0;
  for (int k = 1; k < n; ++k) c += p.cost(order[k - 1], order[k]);
  EXPECT_NEAR(c, cost, 1e-9 * (1.0 + std::abs(c)));
}

}  // namespace airhunt::sop::testing
