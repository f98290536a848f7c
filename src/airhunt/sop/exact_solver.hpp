#pragma once
/// @file
/// Dynamic programming over precedence-closed node sets ("ideals") for the SOP.
///
/// States are (set of visited nodes, last node). Layer k holds the sets of k visited inner nodes;
/// a set is only extended by nodes whose predecessors are all in it, so only precedence-feasible
/// states exist, and dense precedence makes the state space small. Each (set, last) state is
/// produced exactly once (from set \ {last}), keeping the cheapest of its predecessors' paths, which
/// is Bellman's principle for this path problem: when the DP finishes unpruned, its answer is optimal.
/// With an upper bound U (a known feasible cost) states whose cost plus a valid lower bound on the
/// rest of the path (sum of cheapest feasible in-arcs, or out-arcs, of the unvisited nodes) reaches U
/// are dropped; the DP then either finds a strictly cheaper path (optimal) or proves U optimal.
/// Weakly constrained instances (fewer than 25 % of node pairs ordered) with at most 18 inner
/// nodes use the same recursion on a flat bitmask array (Held-Karp), which is faster when most
/// sets are reachable; it is not pruned by the bound.
/// The same DP with a width limit (keep the `beam_width` cheapest states per layer) is a strong
/// construction heuristic for densely constrained instances (restricted DP / beam search).

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/sop/problem.hpp"

namespace airhunt::sop {

/// Settings of the exact DP.
struct ExactOptions {
  /// Cap on the memory of the DP tables, in MiB; the DP gives up (kMemoryLimit) beyond it.
  double memory_limit_mb = 1024.0;
  /// Relative tolerance of bound pruning: a state is dropped when cost + bound >= U * (1 - tol).
  /// Paths cheaper than U by less than this fraction may be missed (1e-9 is far below one unit of
  /// any integer TSPLIB cost).
  double prune_relative_tolerance = 1e-9;

  /// "" when valid, else what is wrong.
  [[nodiscard]] std::string Validate() const;
};

void VisitFields(FieldVisitor& v, ExactOptions& o);

enum class ExactStatus {
  kOptimal,            ///< `order` is a proven optimal path
  kBoundIsOptimal,     ///< no path is cheaper than the given upper bound: that bound is optimal
  kInfeasible,         ///< cyclic precedence
  kTimeLimit,          ///< the deadline passed first
  kMemoryLimit,        ///< the tables would exceed ExactOptions::memory_limit_mb
};

[[nodiscard]] const char* ExactStatusName(ExactStatus status);

struct ExactResult {
  ExactStatus status = ExactStatus::kTimeLimit;
  double cost = std::numeric_limits<double>::infinity();  ///< valid for kOptimal
  std::vector<int> order;                                 ///< valid for kOptimal
  std::int64_t states = 0;                                ///< (set, last) states created
  double peak_memory_mb = 0.0;
};

/// Exact DP. `upper_bound` is the cost of a known feasible path (or +inf).
[[nodiscard]] ExactResult SolveSopExact(const SopProblem& problem, const ExactOptions& options,
                                        const Deadline& deadline,
                                        double upper_bound = std::numeric_limits<double>::infinity());

/// Restricted DP (beam search): keeps the `beam_width` cheapest states per layer. Returns a feasible
/// order, or an empty vector when the deadline passed first or the problem is infeasible.
[[nodiscard]] std::vector<int> SolveSopBeam(const SopProblem& problem, int beam_width, const Deadline& deadline);

}  // namespace airhunt::sop
