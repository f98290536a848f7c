#pragma once
/// @file
/// Global tour strategies over frontier clusters (paper §V-C and the SGCP ablation), on an
/// in-memory problem: n clusters with mean values s_i and a travel-time matrix whose row/column 0
/// is the current pose.
///
///  * sgcp: open-path SOP from the current pose, precedence (i, j) whenever s_i - s_j > rho,
///    minimising travel time; solved in-process by sop::SolveSop (an end node with zero cost from
///    every cluster turns the SOP's fixed end into an open path).
///  * value-greedy: highest s_i first (ties: the nearer from the current pose).
///  * scalarization: greedily the highest s_i / cost from the previous stop.
///  * two-stage (ApexNav): only clusters with s_i >= two_stage_value_threshold (all of them when
///    none qualifies), in a distance-optimal open tour.
///  * geometric (FUEL): distance-optimal open tour over all clusters, no semantics.

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/sop/solver.hpp"

namespace airhunt::planning {

enum class TourStrategy { kSgcp, kValueGreedy, kScalarization, kTwoStage, kGeometric };

/// "sgcp", "value-greedy", "scalarization", "two-stage", "geometric".
[[nodiscard]] const char* TourStrategyName(TourStrategy strategy);
/// Inverse of TourStrategyName; kInvalidArgument naming the valid names otherwise.
[[nodiscard]] Result<TourStrategy> ParseTourStrategy(std::string_view name);

struct TourOptions {
  /// rho: value gap that injects a precedence (paper default 0.15).
  double rho = 0.15;
  /// SOP time budget on the injected clock [s]. 4 ms keeps the whole global tour within the 5 ms
  /// target at 40 clusters.
  double sop_time_budget_s = 0.004;
  /// SOP iteration cap (always applies; with a simulated clock, which does not advance while
  /// planning, it alone bounds the solve, keeping runs deterministic and fast). Chosen with
  /// sop_chain_max_arcs on 1606 tours recorded in flight (`airhunt run --suite paper --episode E
  /// --record-tours F` for venice-00, downtown-03, neighborhood-05, cabinlake-02 at a 40-cluster
  /// horizon with the old setting, then `airhunt sop tours F... --config C`), against 2000
  /// iterations: 50 iterations with chains 2.63 ms median, +0.14 % tour cost (mean), the same
  /// first cluster in 95.1 % of the tours; 200 without chains 1.38 ms, +0.13 %, 95.7 %. (Scratch
  /// runs before the recorder, same tours: 150 without chains 1.14 ms, +0.17 %; 50 without 0.65 ms,
  /// +0.28 %; 25 with chains 1.53 ms, +0.21 %.)
  std::int64_t sop_max_iterations = 200;
  /// Depth-2 chains of the SOP's candidate search (sop::HeuristicOptions::candidate_chain_max_arcs,
  /// in average arcs; 0 = off). The solver's default (12) pays off in long runs on large TSPLIB
  /// instances; on exploration tours an iteration with chains costs ~8x one without, and the
  /// iterations buy more (see sop_max_iterations).
  double sop_chain_max_arcs = 0.0;
  /// Widest restricted-DP (beam) construction of the SOP heuristic; 0 = off (default). On that
  /// instance width 64 found a 2.5 % cheaper order but cost ~17 ms by itself, three times the
  /// global-tour budget, and it is bounded by nothing but its width on a simulated clock.
  int sop_beam_max_width = 0;
  /// Polish new best orders of the SOP's candidate search with the SOP-3-exchange (the solver's
  /// default; off here). Symmetric, weakly constrained tours (the geometric and two-stage
  /// baselines, SGCP when few values differ) take that path, and the polish was 55 % of a
  /// geometric episode's CPU (tour median 300-420 ms). Off: paper downtown-02 geometric 588 ->
  /// 54 s wall (with the warm start and segment limit); on 24 paper episodes SGCP SR 20.8 % on,
  /// 25.0 % off (5 vs 6 successes: noise), so nothing measurable is lost.
  bool sop_polish = false;
  /// Instances with at most this many nodes (clusters + 2) go to the exact DP first. 12: the DP's
  /// worst case (no precedence, geometric strategy) stays ~1 ms.
  int sop_exact_max_nodes = 12;
  /// Longest segment the SOP-3-exchange local search moves (sop::HeuristicOptions::
  /// max_segment_length; 0 = no limit). Paper episodes reach 150-300 clusters, where the unlimited
  /// search made the tour 54 % of an episode's CPU. bench_planning_exploration
  /// PlanTour_SgcpLarge/300 (warm): no limit 183 ms, cost 3954 s; 10: 27 ms, 3977 s; 20: 47 ms,
  /// 3921 s; 40: 50 ms, 3881 s (one instance, so the costs differ by noise; the time does not).
  int sop_max_segment_length = 20;
  /// Start the SOP from TourProblem::initial_order (the planner passes its previous tour).
  bool sop_warm_start = true;
  /// Greedy constructions of the SOP heuristic, each followed by a full SOP-3-exchange local
  /// search (sop::HeuristicOptions::greedy_starts). 0 = the warm start alone when there is one.
  int sop_greedy_starts = 1;
  std::uint64_t sop_seed = 1;

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, TourOptions& o);

struct TourProblem {
  /// s_i of the clusters (index i = 0..n-1).
  std::vector<double> values;
  /// (n+1) x (n+1) row-major travel times [s]: index 0 is the current pose, i+1 is cluster i.
  std::vector<double> costs_s;
  /// Optional warm start: cluster indices in a previous visiting order. Clusters it leaves out are
  /// inserted where they cost least, unknown indices are ignored, and precedences it breaks are
  /// repaired (sop::RepairOrder); empty = none.
  std::vector<int> initial_order;
  [[nodiscard]] int num_clusters() const { return static_cast<int>(values.size()); }
  [[nodiscard]] double cost(int from, int to) const {
    return costs_s[static_cast<std::size_t>(from) * (values.size() + 1) + to];
  }
};

struct TourResult {
  Status status;                 ///< invalid_argument for a malformed problem or options
  std::vector<int> order;        ///< cluster indices in visiting order (a subset for two-stage)
  double cost_s = 0.0;           ///< travel time along the order from the current pose
  /// Precedence pairs (cluster indices, before -> after) the strategy enforced (sgcp only).
  std::vector<std::pair<int, int>> precedences;
  bool sop_used = false;
  sop::SopStatus sop_status = sop::SopStatus::kTimeLimitWithoutSolution;
  sop::SopAlgorithm sop_algorithm = sop::SopAlgorithm::kNone;
  bool sop_proven_optimal = false;
  std::string message;
};

/// The precedence set P = {(i, j) | s_i - s_j > rho}.
[[nodiscard]] std::vector<std::pair<int, int>> ValueGapPrecedences(const std::vector<double>& values, double rho);

/// Travel time along `order` from the current pose (index 0).
[[nodiscard]] double TourCost(const TourProblem& problem, const std::vector<int>& order);

/// Orders the clusters of `problem` with `strategy`. `clock` bounds the SOP time budget.
[[nodiscard]] TourResult PlanTour(TourStrategy strategy, const TourProblem& problem, const TourOptions& options,
                                  double two_stage_value_threshold, const Clock& clock);

}  // namespace airhunt::planning
