#pragma once
/// @file
/// Heuristic SOP solver for instances too large for the exact DP: precedence-aware construction
/// (randomised greedy nearest-feasible-node starts and a restricted DP / beam search), then iterated
/// local search: SOP-3-exchange to a local optimum, a perturbation of a few random feasible segment
/// swaps, and an acceptance test; the search returns to the best order after a run of iterations
/// without improvement. Deterministic for a seed when only the iteration limit stops it.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/rng.hpp"
#include "airhunt/sop/problem.hpp"

namespace airhunt::sop {

/// Checks a solve budget shared by HeuristicOptions and SopOptions: time_limit_s >= 0 and finite,
/// max_iterations >= 0, and not both zero (an unbounded run). "" when valid, else the message.
[[nodiscard]] std::string ValidateSolveBudget(double time_limit_s, std::int64_t max_iterations);

/// Settings of the heuristic. Values the literature leaves open were tuned on the TSPLIB SOP set.
struct HeuristicOptions {
  /// Wall-time budget [s] (measured on the injected clock); 0 = no time limit.
  double time_limit_s = 1.0;
  /// ILS iterations (perturbation + local search); 0 = no limit. One of the two limits must be set.
  std::int64_t max_iterations = 0;
  std::uint64_t seed = 1;
  /// Greedy constructions, the first deterministic, the rest randomised (each followed by local
  /// search); the best of them and the initial order seeds the ILS. 0 = none when an initial order
  /// is given (a warm start alone); without one the deterministic greedy still runs.
  int greedy_starts = 4;
  /// Probability of taking the 2nd or 3rd cheapest feasible node instead of the cheapest in a
  /// randomised greedy start.
  double greedy_noise = 0.1;
  /// Restricted-DP construction: widths 64, 512, 4096, ... up to this, while time allows; 0 = off.
  int beam_max_width = 4096;
  /// Share of the time budget the beam constructions may use.
  double beam_time_fraction = 0.25;
  /// Also try segment reversals (2-opt) in the local search (see local_search.hpp).
  bool reversal_moves = true;
  /// Also try the reversed-segment 3-opt reconnections (R L', R' L, L' R'; see local_search.hpp),
  /// but only on instances whose CostAsymmetry() is at most `reversed_exchange_max_asymmetry`:
  /// on asymmetric instances reversing a segment nearly always costs more, and the extra
  /// evaluations would only slow the search down.
  bool reversed_exchanges = true;
  /// Threshold for `reversed_exchanges`. 0.05 (chosen here) admits the instances whose usable arcs
  /// are symmetric (ESC12, prob.42, prob.100: asymmetry 0) and none of the other TSPLIB SOP files.
  double reversed_exchange_max_asymmetry = 0.05;
  /// Longest segment the local search swaps (0 = no limit).
  int max_segment_length = 0;
  /// Swap search only where the new arc at the anchor is cheaper (see local_search.hpp).
  bool gain_filter = false;
  /// Random feasible segment swaps per perturbation.
  int perturbation_swaps = 2;
  /// Longest segment a perturbation swap moves.
  int perturbation_max_segment = 10;
  /// A worse local optimum is accepted when its cost exceeds the current one by less than this
  /// many average arcs (current cost / (n - 1)). Accepting slightly worse orders lets the search
  /// leave deep basins; measuring the slack in arcs keeps it comparable across instances whose
  /// total costs differ by orders of magnitude. Tuned on TSPLIB (0 stalled at +4..6 % on kro124p).
  double accept_worse_arcs = 1.0;
  /// Return to the best order after this many iterations without improving it.
  int restart_after_iterations = 1000;
  /// On instances whose CostAsymmetry() is at most `candidate_max_asymmetry`, the iterated local
  /// search uses the neighbour-list 2-opt / Or-opt of candidate_search.hpp (O(k) per searched
  /// node) with double-bridge kicks instead of the SOP-3-exchange, whose O(n^2) scans dominate on
  /// weakly constrained symmetric instances (prob.100). New best orders are polished with the
  /// SOP-3-exchange.
  bool candidate_search = true;
  /// Threshold for `candidate_search`; 0.05 (chosen here) selects ESC12, prob.42 and prob.100.
  double candidate_max_asymmetry = 0.05;
  /// Candidate-list length k (cheapest usable arcs per node and direction).
  int candidate_neighbours = 10;
  /// Longest segment an Or-opt move of the candidate search relocates.
  int candidate_max_segment = 10;
  /// Measure the candidate ILS's acceptance slack from the best cost instead of the current one
  /// (bounds how far the walk drifts up).
  bool candidate_accept_from_best = true;
  /// Like `restart_after_iterations`, for the candidate ILS (its iterations are ~50x cheaper).
  int candidate_restart_after_iterations = 5000;
  /// Polish each new best order of the candidate ILS with the SOP-3-exchange.
  bool candidate_polish = true;
  /// Also try the candidate-driven segment swaps (Or-3opt, any segment length) of the candidate search.
  bool candidate_segment_swaps = true;
  /// Longest segment a double-bridge kick of the candidate ILS moves.
  int candidate_kick_segment = 10;
  /// Like `accept_worse_arcs`, for the candidate ILS (0 = better-or-equal acceptance). 3, measured
  /// from the best cost, tuned on prob.100 (medians over seeds 1-10 in 1 CPU-s: 0 -> +15 %,
  /// 1 -> +9 %, 2 from the current cost -> +2.5 %, 3 from the best -> +2.2 %).
  double candidate_accept_worse_arcs = 3.0;
  /// Depth-2 chains of the candidate search (CandidateSearch::SetChainMaxDelta), in average arcs
  /// of the first local optimum's cost (0 = off): a node without an improving move tries its best
  /// move that costs less than this, followed by a move next to it that more than pays for it.
  /// 12 (chosen here) on prob.100, 1 CPU-s, medians: off 1188 (seeds 1-20); 5 arcs 1167, 8 arcs
  /// 1172, 12 arcs 1163.5 (seeds 1-30) and 1166 (seeds 1-40); 20 arcs with k = 8 1164 (1-40).
  /// Chains of three moves (tried) were no better: 1176 against 1172 at 8 arcs (seeds 1-30).
  double candidate_chain_max_arcs = 12.0;
  /// Skip the beam constructions on instances that use the candidate search (weakly constrained:
  /// the restricted DP is far off there, +48 % on prob.100, and the ILS fixes any start quickly).
  bool candidate_skip_beam = true;

  [[nodiscard]] std::string Validate() const;
};

void VisitFields(FieldVisitor& v, HeuristicOptions& o);

struct HeuristicResult {
  bool found = false;  ///< false only when the problem is infeasible or the deadline passed at once
  double cost = std::numeric_limits<double>::infinity();
  std::vector<int> order;
  std::int64_t iterations = 0;       ///< ILS iterations run
  std::int64_t improving_moves = 0;  ///< local-search moves applied
  bool used_candidate_search = false;  ///< the ILS ran on the neighbour-list search
  double construction_cost = std::numeric_limits<double>::infinity();  ///< best start after local search
};

/// Runs the heuristic. `initial` (optional, feasible) is used as an extra start.
[[nodiscard]] HeuristicResult SolveSopHeuristic(const SopProblem& problem, const HeuristicOptions& options,
                                                const Clock& clock, const std::vector<int>* initial = nullptr);

/// How asymmetric the usable costs are: sum of |c(i,j) - c(j,i)| over pairs whose arcs are both
/// allowed, divided by the sum of (c(i,j) + c(j,i)) / 2 over them; 0 for symmetric costs (and when
/// no pair is usable both ways, or all such costs are 0).
[[nodiscard]] double CostAsymmetry(const SopProblem& problem);

/// Greedy nearest feasible node: from the start, repeatedly go to the cheapest node whose
/// predecessors are all visited (with probability `noise`, to the 2nd or 3rd cheapest instead).
[[nodiscard]] std::vector<int> GreedyOrder(const SopProblem& problem, Rng* rng = nullptr, double noise = 0.0);

}  // namespace airhunt::sop
