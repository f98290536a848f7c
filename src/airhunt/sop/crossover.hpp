#pragma once
/// @file
/// Precedence-preserving recombination of two SOP orders for the memetic search of
/// heuristic_solver.hpp.
///
/// Shared-arc crossover (in the spirit of the greedy / edge-preserving crossovers of the TSP
/// literature): the child is built from the start node by always going to a node whose
/// predecessors are all placed ("ready"), preferring, in this order, the successor both parents
/// share, then the cheaper of the two parents' successors, then the cheapest ready node. Arcs the
/// parents agree on are kept wherever the order so far allows them; the rest is reconnected
/// greedily and left to the local search. The child is feasible by construction.

#include <vector>

#include "airhunt/sop/problem.hpp"

namespace airhunt::sop {

/// Child of the feasible orders `a` and `b` of `problem` (which must be feasible); feasible.
/// With a == b the child equals a.
[[nodiscard]] std::vector<int> SharedArcCrossover(const SopProblem& problem, const std::vector<int>& a,
                                                  const std::vector<int>& b);

}  // namespace airhunt::sop
