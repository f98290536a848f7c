#pragma once
/// @file
/// SOP-3-exchange local search (Gambardella & Dorigo 2000) on a feasible order.
///
/// A move swaps two adjacent segments L = order[i..j] and R = order[j+1..k] (a path-preserving
/// 3-opt move; with |L| = 1 or |R| = 1 it is an Or-opt insertion). Its cost change needs six arc
/// costs, O(1). Feasibility is checked with the labelling idea of Gambardella & Dorigo: while L
/// grows, the immediate successors of its nodes are labelled with the current search stamp; R may
/// grow only until it meets a labelled node, because a labelled node in R would be moved before one
/// of its predecessors. Checking immediate (transitively reduced) successors is enough because the
/// order is feasible before the move. Searches run forward (fixing the arc leaving order[i-1]) and
/// backward (fixing the arc entering order[k+1]), driven by a queue of "don't look" nodes: only
/// nodes next to recently changed arcs are searched again.
///
/// A second move type reverses a segment order[i..k] (2-opt). It is feasible only when no two nodes
/// of the segment are ordered by precedence (checked with the same labelling as the segment grows);
/// its cost change is kept up to date incrementally while the segment grows. It matters on
/// (nearly) symmetric, weakly constrained instances such as prob.42 / prob.100.
///
/// Optionally (`reversed_exchanges`) the swap search also tries the three other pure 3-opt
/// reconnections of the same three removed arcs: R L' (L reversed), R' L (R reversed) and L' R'
/// (both reversed in place). A reversed segment must contain no precedence pair; that is tracked
/// in O(1) per step with the same labelling (a node of L that is labelled when L reaches it has a
/// predecessor in L), and for R with a second label array. The reversed inner cost is summed
/// while the segments grow, so each variant still costs O(1). Worth it only when reversing a
/// segment does not change its inner cost much (nearly symmetric costs). They are tried only where
/// the plain swap R L is feasible as well (the scans stop where it stops), so an L' R' move that
/// is feasible only because L stays before R is not in the neighbourhood.

#include <cstdint>
#include <vector>

#include "airhunt/sop/node_queue.hpp"
#include "airhunt/core/clock.hpp"
#include "airhunt/core/rng.hpp"
#include "airhunt/sop/problem.hpp"

namespace airhunt::sop {

/// The four pure 3-opt reconnections of L = order[i..j], R = order[j+1..k] (primes mark reversal).
enum class ExchangeKind {
  kSwap,          ///< R L
  kSwapReverseL,  ///< R L'
  kSwapReverseR,  ///< R' L
  kReverseBoth,   ///< L' R'
};

class Sop3Exchange {
 public:
  /// `problem` must be feasible and outlive this object.
  /// `max_segment` (0 = no limit) caps |L| and |R| in the swap search: fewer, more local moves,
  /// but each search costs O(max_segment^2) instead of O(n^2).
  /// `gain_filter` restricts the swap search to moves whose new arc at the search anchor is cheaper
  /// than the old one (much faster; misses moves whose only gain is in the middle arc pair).
  explicit Sop3Exchange(const SopProblem& problem, bool reversals = true, int max_segment = 0,
                        bool gain_filter = false, bool reversed_exchanges = false);

  /// Sets the current order (must be feasible: checked with AIRHUNT_CHECK) and marks every node
  /// for searching.
  void SetOrder(const std::vector<int>& order);
  /// Sets the order and its cost without checks and with an empty search queue (for going back
  /// to a remembered local optimum).
  void Restore(const std::vector<int>& order, double cost);
  /// Applies improving moves (first improvement) until no queued node yields one or the deadline
  /// passes. Returns the number of moves applied.
  std::int64_t Optimize(const Deadline& deadline);
  /// Applies one random feasible segment swap with |L|, |R| <= max_segment; marks its surroundings
  /// for searching. Returns false when no feasible swap was found in a few tries.
  bool RandomSwap(Rng& rng, int max_segment);
  /// Swaps order[i..j] and order[j+1..k] (1 <= i <= j < k <= n-2); the caller guarantees feasibility.
  void ApplySwap(int i, int j, int k);
  /// Applies one reconnection of L = order[i..j], R = order[j+1..k] (1 <= i <= j < k <= n-2) and
  /// returns its cost change (computed from the arcs it changes); the caller guarantees feasibility.
  double ApplyExchange(int i, int j, int k, ExchangeKind kind);
  /// Reverses order[i..k] (1 <= i < k <= n-2); `delta` is the cost change; the caller guarantees
  /// feasibility.
  void ApplyReversal(int i, int k, double delta);

  [[nodiscard]] const std::vector<int>& order() const { return order_; }
  [[nodiscard]] double cost() const { return cost_; }
  /// Cost recomputed from scratch (drift-free; Optimize keeps cost() within rounding of it).
  [[nodiscard]] double RecomputeCost();

 private:
  bool SearchForward(int h);
  void NextStamp(std::vector<std::uint32_t>& marks, std::uint32_t& stamp);
  bool SearchBackward(int e);
  bool SearchReversal(int h);
  void Push(int position);
  [[nodiscard]] double c(int a, int b) const { return costs_[static_cast<std::size_t>(a) * n_ + b]; }

  const SopProblem& problem_;
  bool reversals_;
  bool gain_filter_;
  bool reversed_exchanges_;
  int max_segment_;
  int n_;
  const double* costs_;
  std::vector<int> order_;
  std::vector<int> position_;
  std::vector<std::uint32_t> mark_;
  std::uint32_t stamp_ = 0;
  std::vector<std::uint32_t> mark_r_;  // labels of R's internal precedences (reversed_exchanges)
  std::uint32_t stamp_r_ = 0;
  NodeQueue queue_;
  double cost_ = 0.0;
};

}  // namespace airhunt::sop
