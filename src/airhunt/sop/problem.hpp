#pragma once
/// @file
/// The Sequential Ordering Problem (SOP) instance: n nodes, an asymmetric non-negative cost matrix,
/// a fixed start (node 0) and end (node n-1), and precedence pairs "a before b". A solution is a
/// Hamiltonian path 0 -> ... -> n-1 that honours every precedence; its cost is the sum of the arc
/// costs along the path (no closing arc). Node ids are 0-based everywhere in this module.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "airhunt/core/status.hpp"

namespace airhunt::sop {

/// The local searches apply a move only when it gains more than this times (1 + the path cost),
/// so rounding noise of double costs cannot make them cycle.
inline constexpr double kRelativeMoveEpsilon = 1e-12;

/// "Node `before` must be visited before node `after`".
struct Precedence {
  int before = 0;
  int after = 0;
};

/// An immutable, validated SOP instance with its precedence relation transitively closed.
/// The implicit constraints "start before everything" and "everything before end" are part of the
/// closure. A problem whose precedences contain a cycle is still a valid object: it reports
/// `IsFeasible() == false` and names the cycle in `InfeasibilityReason()`; solvers then return
/// an infeasible status instead of searching.
class SopProblem {
 public:
  /// Builds a problem. `costs` is row-major n*n (costs[i*n + j] = cost of arc i -> j).
  /// Errors (InvalidArgument): n < 1, costs.size() != n*n, a negative, NaN or infinite cost,
  /// a precedence naming a node outside [0, n). Arcs that precedence forbids keep their cost but
  /// are never used. The diagonal is ignored.
  static Result<SopProblem> Create(int n, std::vector<double> costs, std::vector<Precedence> precedences,
                                   std::string name = "");

  [[nodiscard]] int size() const { return n_; }
  [[nodiscard]] int start() const { return 0; }
  [[nodiscard]] int end() const { return n_ - 1; }
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] double cost(int i, int j) const { return costs_[static_cast<std::size_t>(i) * n_ + j]; }
  /// Row-major n*n cost matrix.
  [[nodiscard]] const std::vector<double>& costs() const { return costs_; }
  /// The precedences as given to Create (not closed, without the implicit start/end ones).
  [[nodiscard]] const std::vector<Precedence>& precedences() const { return precedences_; }

  /// False when the precedences contain a cycle (then no order exists).
  [[nodiscard]] bool IsFeasible() const { return cycle_.empty(); }
  /// "" when feasible, else e.g. "precedence cycle 3 -> 5 -> 3".
  [[nodiscard]] std::string InfeasibilityReason() const;
  /// The nodes of one cycle, first node repeated at the end ({3, 5, 3}); empty when feasible.
  [[nodiscard]] const std::vector<int>& cycle() const { return cycle_; }

  /// True when `a` must come before `b` (transitive closure, implicit start/end included).
  /// Meaningful only for feasible problems.
  [[nodiscard]] bool MustPrecede(int a, int b) const {
    return (pred_bits_[static_cast<std::size_t>(b) * words_ + (a >> 6)] >> (a & 63)) & 1U;
  }
  /// True when arc i -> j can appear in a feasible path (i != j and j need not precede i).
  [[nodiscard]] bool ArcAllowed(int i, int j) const { return i != j && !MustPrecede(j, i); }

  /// Number of 64-bit words in one node bitset.
  [[nodiscard]] int words() const { return words_; }
  /// Bitset (words() words) of all nodes that must precede `v` (closed).
  [[nodiscard]] const std::uint64_t* PredecessorBits(int v) const {
    return &pred_bits_[static_cast<std::size_t>(v) * words_];
  }
  /// Transitive reduction of the closed relation: immediate predecessors / successors of `v`.
  /// Checking these suffices to keep a feasible order feasible under local moves.
  [[nodiscard]] const std::vector<int>& ImmediatePredecessors(int v) const { return reduced_pred_[v]; }
  [[nodiscard]] const std::vector<int>& ImmediateSuccessors(int v) const { return reduced_succ_[v]; }
  /// Number of ordered pairs (a, b), a != b, with a before b in the closure (implicit ones included).
  [[nodiscard]] std::int64_t ClosedPrecedenceCount() const { return closed_count_; }

 private:
  SopProblem() = default;
  void Close();

  int n_ = 0;
  int words_ = 0;
  std::string name_;
  std::vector<double> costs_;
  std::vector<Precedence> precedences_;
  std::vector<std::uint64_t> pred_bits_;
  std::vector<std::vector<int>> reduced_pred_;
  std::vector<std::vector<int>> reduced_succ_;
  std::vector<int> cycle_;
  std::int64_t closed_count_ = 0;
};

/// Ok when `order` is a feasible solution: a permutation of 0..n-1 starting at 0, ending at n-1,
/// honouring every precedence. Otherwise InvalidArgument saying what is wrong (the first problem).
Status CheckOrder(const SopProblem& problem, const std::vector<int>& order);

/// The feasible order closest to `hint` in this sense: nodes come in the order of their first
/// appearance in `hint` except where a precedence (or the start / end) forces one forward;
/// nodes `hint` leaves out follow in id order; out-of-range ids and repeats are ignored. A
/// feasible `hint` comes back unchanged. Empty when the problem is infeasible. O(n + reduced
/// precedences) plus a heap: a warm start from a previous solve whose precedences changed.
[[nodiscard]] std::vector<int> RepairOrder(const SopProblem& problem, const std::vector<int>& hint);

/// Sum of arc costs along `order` (no closing arc). Requires ids in range.
[[nodiscard]] double OrderCost(const SopProblem& problem, const std::vector<int>& order);

}  // namespace airhunt::sop
