#pragma once
/// @file
/// Neighbour-list local search for weakly constrained, (nearly) symmetric SOP instances such as
/// prob.100, where the O(n^2)-per-anchor SOP-3-exchange scan of local_search.hpp spends most of
/// its time on moves that cannot gain.
///
/// Each node keeps its k cheapest outgoing and incoming usable arcs (candidate lists). Searching
/// from an anchor node v only tries moves that create an arc between v and one of its
/// candidates, so one search costs O(k * max_segment) instead of O(n^2):
///  - 2-opt: reverse order[s..e] (new arcs o[s-1] -> o[e] and o[s] -> o[e+1]); v is o[s-1] (new
///    arc to an out-candidate) or o[e+1] (new arc from an in-candidate), and the new arc must be
///    cheaper than the arc it replaces at v (Lin-Kernighan gain criterion);
///  - Or-opt: move the segment order[s..e] (1..max_segment nodes, v at one of its ends) between two
///    neighbouring nodes elsewhere, forwards or reversed, with v next to one of its candidates;
///    the new arc at v must cost less than what removing the segment saves;
///  - segment swap (optional, `segment_swaps`; Or-3opt): v's new arc to a candidate w cuts out the
///    segment between them (v -> w with w later: order[p+1..q-1]; w -> v with w earlier:
///    order[q+1..p-1]), which then moves, forwards or reversed, to a place where one of its end
///    nodes meets one of its candidates: any segment length, O(k^2) per anchor.
/// Every cost change is O(1): prefix sums of the arc costs along the order and along the reversed
/// order give the inner cost of any segment in either direction. Feasibility is checked only for
/// improving moves (these are rare compared with evaluations), by looking at the immediate
/// precedence successors of the nodes that change sides, which suffices because the order is
/// feasible before the move. Don't-look bits: only nodes next to a changed arc are searched
/// again.
///
/// Chains (optional, SetChainMaxDelta; an LK-style deepening): a node with no improving move
/// applies its best feasible non-improving move of the same neighbourhood (if it costs less than
/// the limit), then searches the nodes next to that move's new arcs for a move that more than pays
/// for it. A chain that does not end in a net gain is undone (the state is restored from a copy, O(n)). The first
/// moves are the ones the gain rules above already evaluate, so a chain costs a few extra node
/// searches. On prob.100 this lowers the 1 CPU-s ILS median by about 2 % (1188 -> 1166).
///
/// `Kick` is the perturbation of an iterated local search: a random feasible swap of two short
/// adjacent segments (for a path, the double-bridge move) near a random position.

#include <cstdint>
#include <span>
#include <vector>

#include "airhunt/sop/node_queue.hpp"
#include "airhunt/core/clock.hpp"
#include "airhunt/core/rng.hpp"
#include "airhunt/sop/problem.hpp"

namespace airhunt::sop {

class CandidateSearch {
 public:
  /// `problem` must be feasible and outlive this object. `neighbours` (>= 1) is k, the length of
  /// each candidate list; `max_segment` (>= 1) the longest segment an Or-opt move relocates.
  CandidateSearch(const SopProblem& problem, int neighbours, int max_segment, bool segment_swaps = true);

  /// Depth-2 chains (0 = off): when a searched node has no improving move, its best non-improving
  /// move costing less than `max_delta` is tried, followed by a move at one of the nodes next to
  /// its new arcs that gains more than the first one cost; both are kept only when such a move exists.
  void SetChainMaxDelta(double max_delta) { chain_max_delta_ = max_delta; }

  /// Sets the current order (must be feasible: checked with AIRHUNT_CHECK) and queues every node.
  void SetOrder(const std::vector<int>& order);
  /// Sets a remembered feasible order and its cost without checks, with an empty queue.
  void Restore(const std::vector<int>& order, double cost);
  /// Applies improving moves (first improvement) until no queued node yields one or the deadline
  /// passes. Returns the number of moves applied.
  std::int64_t Optimize(const Deadline& deadline);
  /// Swaps two random adjacent segments of 1..max_length nodes each, when feasible (a few tries),
  /// and queues the nodes at the changed arcs. Returns false when no feasible swap was found.
  bool Kick(Rng& rng, int max_length);

  /// Cost change of reversing order[s..e] (1 <= s < e <= n-2).
  [[nodiscard]] double ReversalDelta(int s, int e) const;
  /// True when order[s..e] holds no precedence pair (so reversing it keeps the order feasible).
  [[nodiscard]] bool ReversalFeasible(int s, int e) const;
  void ApplyReversal(int s, int e);
  /// Cost change of moving order[s..e] (1 <= s <= e <= n-2) between order[q] and order[q+1]
  /// (0 <= q <= n-2, q < s-1 or q > e), reversed when `reversed`.
  [[nodiscard]] double MoveDelta(int s, int e, int q, bool reversed) const;
  [[nodiscard]] bool MoveFeasible(int s, int e, int q, bool reversed) const;
  void ApplyMove(int s, int e, int q, bool reversed);

  [[nodiscard]] const std::vector<int>& order() const { return order_; }
  [[nodiscard]] double cost() const { return cost_; }
  /// Cost recomputed from scratch.
  [[nodiscard]] double RecomputeCost();
  /// The out-candidates of `v` (cheapest usable arcs v -> w first).
  [[nodiscard]] const std::vector<int>& OutCandidates(int v) const { return out_[v]; }
  [[nodiscard]] const std::vector<int>& InCandidates(int v) const { return in_[v]; }

 private:
  bool Search(int v);
  bool SearchAt(int p);
  bool TryReversal(int s, int e);
  // Queues `v` for another search, or, inside a tentative chain, records it.
  void Touch(int v) {
    if (!record_) {
      queue_.Push(v);
    } else if (touched_count_ < kMaxTouched) {
      touched_[touched_count_++] = v;
    }
  }
  struct Arc {
    int node = 0;
    double cost = 0.0;
  };
  // The candidate lists with their arc costs, contiguous (the hot loops read nothing else).
  [[nodiscard]] std::span<const Arc> OutArcs(int v) const {
    return {out_arcs_.data() + static_cast<std::size_t>(v) * k_, static_cast<std::size_t>(out_count_[v])};
  }
  [[nodiscard]] std::span<const Arc> InArcs(int v) const {
    return {in_arcs_.data() + static_cast<std::size_t>(v) * k_, static_cast<std::size_t>(in_count_[v])};
  }
  struct Move {
    bool reversal = false;
    int s = 0;
    int e = 0;
    int q = 0;
    bool reversed = false;
    double delta = 0.0;
  };
  bool SearchReversal(int p);
  bool SearchOrOpt(int p);
  bool SearchSegmentSwap(int p);
  // Applies the move when its delta is below need_ and it is feasible; while collecting, remembers
  // the best feasible move that is not.
  bool TryMove(int s, int e, int q, bool reversed);
  // True when no node of order[s..e] must precede a node of order[e+1..k] (so the two adjacent
  // segments can trade places).
  [[nodiscard]] bool CanSwap(int s, int e, int k) const;
  void Rebuild(int from, int to);
  [[nodiscard]] double c(int a, int b) const { return costs_[static_cast<std::size_t>(a) * n_ + b]; }
  // Inner cost of order[s..e] walked forwards / backwards.
  [[nodiscard]] double Forward(int s, int e) const { return fwd_[e] - fwd_[s]; }
  [[nodiscard]] double Backward(int s, int e) const { return bwd_[e] - bwd_[s]; }

  const SopProblem& problem_;
  int n_;
  int max_segment_;
  bool segment_swaps_;
  const double* costs_;
  std::vector<std::vector<int>> out_;
  std::vector<std::vector<int>> in_;
  int k_ = 1;
  std::vector<Arc> out_arcs_;
  std::vector<Arc> in_arcs_;
  std::vector<int> out_count_;
  std::vector<int> in_count_;
  std::vector<int> order_;
  std::vector<int> pos_;
  std::vector<double> fwd_;  // fwd_[p] = sum of c(o[t], o[t+1]) for t < p
  std::vector<double> bwd_;  // bwd_[p] = sum of c(o[t+1], o[t]) for t < p
  NodeQueue queue_;
  double cost_ = 0.0;
  // A move is applied when its delta is below this (-epsilon, or what a chain's first move costs).
  double need_ = 0.0;
  double chain_max_delta_ = 0.0;
  bool collect_ = false;  // remember the best feasible non-improving move in first_
  Move first_;
  bool record_ = false;
  static constexpr int kMaxTouched = 12;  // the end nodes of a chain's two moves
  int touched_[kMaxTouched] = {};
  int touched_count_ = 0;
  std::vector<int> saved_order_;
  std::vector<int> saved_pos_;
  std::vector<double> saved_fwd_;
  std::vector<double> saved_bwd_;
};

}  // namespace airhunt::sop
