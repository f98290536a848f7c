#pragma once
/// @file
/// The SOP facade: one call that picks the exact DP or the heuristic by size and budget.
///
/// Strategy: when n <= exact_max_nodes the exact DP runs first with the whole budget (it proves
/// n <= 18 instances optimal in milliseconds); if it gives up (time or memory) the heuristic uses
/// what is left. Larger instances run the heuristic on (1 - exact_time_fraction) of the budget and
/// then the exact DP, pruned by the heuristic's cost, on the rest (when the precedence relation is
/// dense, see exact_min_precedence_density; otherwise the heuristic gets it all): on such instances
/// that often proves the heuristic's order optimal or finds the optimum. The exact phase of large
/// instances needs a time limit (with time_limit_s = 0 it is skipped, so iteration-limited runs
/// stay deterministic and bounded).

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/sop/exact_solver.hpp"
#include "airhunt/sop/heuristic_solver.hpp"
#include "airhunt/sop/problem.hpp"

namespace airhunt::sop {

struct SopOptions {
  /// Total wall-time budget [s] on the injected clock; 0 = no time limit (then max_iterations > 0).
  double time_limit_s = 1.0;
  /// Heuristic ILS iteration cap; 0 = none. Use it (with time_limit_s = 0) for reproducible runs.
  std::int64_t max_iterations = 0;
  std::uint64_t seed = 1;
  /// Instances with at most this many nodes go to the exact DP first. 20 keeps the worst case (no
  /// precedence at all, ~2^18 * 18 states) under about 1 s and 300 MiB.
  int exact_max_nodes = 20;
  /// Share of the budget the bounded exact DP gets after the heuristic on larger instances; 0 = never.
  double exact_time_fraction = 0.2;
  /// ... but only when at least this fraction of the n(n-1)/2 node pairs is ordered by precedence:
  /// only densely constrained instances have few enough precedence-closed sets for the DP to
  /// finish (all TSPLIB instances the DP proves have a density of 0.44 or more; weakly constrained
  /// ones are better served by giving the heuristic the whole budget).
  double exact_min_precedence_density = 0.4;
  /// Memory cap of the exact DP tables [MiB].
  double memory_limit_mb = 1024.0;
  /// Heuristic tuning (its time_limit_s, max_iterations and seed are set from the fields above).
  HeuristicOptions heuristic;

  [[nodiscard]] std::string Validate() const;
};

void VisitFields(FieldVisitor& v, SopOptions& o);

enum class SopStatus {
  kOptimal,                   ///< proven optimal order
  kFeasible,                  ///< a feasible order, optimality not proven
  kInfeasible,                ///< cyclic precedence: no order exists (message names the cycle)
  kTimeLimitWithoutSolution,  ///< the budget ran out before any feasible order was found
};

/// "optimal", "feasible", "infeasible", "time_limit_without_solution".
[[nodiscard]] const char* SopStatusName(SopStatus status);

enum class SopAlgorithm { kNone, kExact, kHeuristic, kHeuristicThenExact, kExactThenHeuristic };
/// "none", "exact_dp", "heuristic_ils", "heuristic_ils+exact_dp", "exact_dp+heuristic_ils".
[[nodiscard]] const char* SopAlgorithmName(SopAlgorithm algorithm);

struct SopResult {
  SopStatus status = SopStatus::kTimeLimitWithoutSolution;
  double cost = std::numeric_limits<double>::infinity();
  std::vector<int> order;  ///< 0-based node ids, start (0) .. end (n-1)
  bool proven_optimal = false;
  double elapsed_s = 0.0;
  SopAlgorithm algorithm = SopAlgorithm::kNone;
  std::int64_t iterations = 0;   ///< heuristic ILS iterations
  std::int64_t dp_states = 0;    ///< exact DP states created
  ExactStatus exact_status = ExactStatus::kTimeLimit;  ///< meaningful when the exact DP ran
  std::string message;  ///< for people: why it stopped, the cycle when infeasible
};

/// Solves the SOP. Errors (InvalidArgument) only for invalid options; an infeasible problem is a
/// result with status kInfeasible.
/// `initial` (optional): a feasible order to start the heuristic from as well (a warm start, e.g.
/// the previous solve's order after RepairOrder); InvalidArgument when it is not feasible.
[[nodiscard]] Result<SopResult> SolveSop(const SopProblem& problem, const SopOptions& options, const Clock& clock,
                                         const std::vector<int>* initial = nullptr);

}  // namespace airhunt::sop
