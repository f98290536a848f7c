#include "airhunt/sop/heuristic_solver.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "airhunt/sop/candidate_search.hpp"
#include "airhunt/sop/exact_solver.hpp"
#include "airhunt/sop/local_search.hpp"

namespace airhunt::sop {

std::string ValidateSolveBudget(double time_limit_s, std::int64_t max_iterations) {
  std::ostringstream os;
  if (!(time_limit_s >= 0.0) || !std::isfinite(time_limit_s)) {
    os << "time_limit_s = " << time_limit_s << ": must be >= 0 and finite";
  } else if (max_iterations < 0) {
    os << "max_iterations = " << max_iterations << ": must be >= 0";
  } else if (time_limit_s == 0.0 && max_iterations == 0) {
    os << "either time_limit_s or max_iterations must be > 0 (both are 0)";
  }
  return os.str();
}

std::string HeuristicOptions::Validate() const {
  if (std::string why = ValidateSolveBudget(time_limit_s, max_iterations); !why.empty()) return why;
  std::ostringstream os;
  if (greedy_starts < 0) {
    os << "greedy_starts = " << greedy_starts << ": must be >= 0";
  } else if (!(greedy_noise >= 0.0 && greedy_noise <= 1.0)) {
    os << "greedy_noise = " << greedy_noise << ": must be in [0, 1]";
  } else if (beam_max_width < 0) {
    os << "beam_max_width = " << beam_max_width << ": must be >= 0";
  } else if (!(beam_time_fraction >= 0.0 && beam_time_fraction <= 1.0)) {
    os << "beam_time_fraction = " << beam_time_fraction << ": must be in [0, 1]";
  } else if (!(reversed_exchange_max_asymmetry >= 0.0) || !std::isfinite(reversed_exchange_max_asymmetry)) {
    os << "reversed_exchange_max_asymmetry = " << reversed_exchange_max_asymmetry << ": must be >= 0 and finite";
  } else if (max_segment_length < 0) {
    os << "max_segment_length = " << max_segment_length << ": must be >= 0";
  } else if (perturbation_swaps < 1) {
    os << "perturbation_swaps = " << perturbation_swaps << ": must be >= 1";
  } else if (perturbation_max_segment < 1) {
    os << "perturbation_max_segment = " << perturbation_max_segment << ": must be >= 1";
  } else if (!(accept_worse_arcs >= 0.0 && std::isfinite(accept_worse_arcs))) {
    os << "accept_worse_arcs = " << accept_worse_arcs << ": must be >= 0 and finite";
  } else if (restart_after_iterations < 1) {
    os << "restart_after_iterations = " << restart_after_iterations << ": must be >= 1";
  } else if (!(candidate_max_asymmetry >= 0.0) || !std::isfinite(candidate_max_asymmetry)) {
    os << "candidate_max_asymmetry = " << candidate_max_asymmetry << ": must be >= 0 and finite";
  } else if (candidate_restart_after_iterations < 1) {
    os << "candidate_restart_after_iterations = " << candidate_restart_after_iterations << ": must be >= 1";
  } else if (candidate_neighbours < 1) {
    os << "candidate_neighbours = " << candidate_neighbours << ": must be >= 1";
  } else if (candidate_max_segment < 1) {
    os << "candidate_max_segment = " << candidate_max_segment << ": must be >= 1";
  } else if (candidate_kick_segment < 1) {
    os << "candidate_kick_segment = " << candidate_kick_segment << ": must be >= 1";
  } else if (!(candidate_accept_worse_arcs >= 0.0 && std::isfinite(candidate_accept_worse_arcs))) {
    os << "candidate_accept_worse_arcs = " << candidate_accept_worse_arcs << ": must be >= 0 and finite";
  } else if (!(candidate_chain_max_arcs >= 0.0 && std::isfinite(candidate_chain_max_arcs))) {
    os << "candidate_chain_max_arcs = " << candidate_chain_max_arcs << ": must be >= 0 and finite";
  }
  return os.str();
}

void VisitFields(FieldVisitor& v, HeuristicOptions& o) {
  v.Field("time_limit_s", &o.time_limit_s, "wall-time budget [s]; 0 = none");
  v.Field("max_iterations", &o.max_iterations, "iterated-local-search iterations; 0 = no limit");
  v.Field("seed", &o.seed, "random seed");
  v.Field("greedy_starts", &o.greedy_starts, "greedy constructions (the first deterministic); 0 = only the initial order when one is given");
  v.Field("greedy_noise", &o.greedy_noise, "probability of a non-cheapest greedy step");
  v.Field("beam_max_width", &o.beam_max_width, "largest restricted-DP width; 0 = no beam construction");
  v.Field("beam_time_fraction", &o.beam_time_fraction, "share of the time budget for beam constructions");
  v.Field("reversal_moves", &o.reversal_moves, "also try segment reversals (2-opt) in the local search");
  v.Field("reversed_exchanges", &o.reversed_exchanges,
          "also try reversed-segment 3-opt reconnections on nearly symmetric instances");
  v.Field("reversed_exchange_max_asymmetry", &o.reversed_exchange_max_asymmetry,
          "largest cost asymmetry at which reversed_exchanges is used");
  v.Field("max_segment_length", &o.max_segment_length, "longest segment the local search swaps; 0 = no limit");
  v.Field("gain_filter", &o.gain_filter, "swap search only where the new arc at the anchor is cheaper");
  v.Field("perturbation_swaps", &o.perturbation_swaps, "random segment swaps per perturbation");
  v.Field("perturbation_max_segment", &o.perturbation_max_segment, "longest segment a perturbation moves");
  v.Field("accept_worse_arcs", &o.accept_worse_arcs,
          "accept a worse local optimum within this many average arc costs of the current one");
  v.Field("restart_after_iterations", &o.restart_after_iterations,
          "iterations without improvement before returning to the best order");
  v.Field("candidate_search", &o.candidate_search,
          "neighbour-list 2-opt/Or-opt ILS on nearly symmetric instances");
  v.Field("candidate_max_asymmetry", &o.candidate_max_asymmetry,
          "largest cost asymmetry at which candidate_search is used");
  v.Field("candidate_neighbours", &o.candidate_neighbours, "candidate-list length per node");
  v.Field("candidate_max_segment", &o.candidate_max_segment, "longest segment an Or-opt move relocates");
  v.Field("candidate_accept_from_best", &o.candidate_accept_from_best,
          "candidate ILS: measure the acceptance slack from the best cost, not the current one");
  v.Field("candidate_restart_after_iterations", &o.candidate_restart_after_iterations,
          "candidate ILS: iterations without improvement before returning to the best order");
  v.Field("candidate_polish", &o.candidate_polish, "candidate ILS: polish new best orders with the SOP-3-exchange");
  v.Field("candidate_segment_swaps", &o.candidate_segment_swaps,
          "candidate search: also segment swaps (Or-3opt) of any length");
  v.Field("candidate_kick_segment", &o.candidate_kick_segment, "longest segment a double-bridge kick moves");
  v.Field("candidate_accept_worse_arcs", &o.candidate_accept_worse_arcs,
          "candidate ILS: accept a worse local optimum within this many average arc costs");
  v.Field("candidate_chain_max_arcs", &o.candidate_chain_max_arcs,
          "candidate search: depth-2 chains whose first move costs less than this many average arcs; 0 = off");
  v.Field("candidate_skip_beam", &o.candidate_skip_beam,
          "no beam constructions on instances that use the candidate search");
}

double CostAsymmetry(const SopProblem& problem) {
  const int n = problem.size();
  double diff = 0.0;
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!problem.ArcAllowed(i, j) || !problem.ArcAllowed(j, i)) continue;
      const double a = problem.cost(i, j);
      const double b = problem.cost(j, i);
      diff += std::abs(a - b);
      total += 0.5 * (a + b);
    }
  }
  return total > 0.0 ? diff / total : 0.0;
}

std::vector<int> GreedyOrder(const SopProblem& problem, Rng* rng, double noise) {
  const int n = problem.size();
  if (!problem.IsFeasible()) return {};
  std::vector<int> order;
  order.reserve(n);
  order.push_back(0);
  if (n == 1) return order;
  std::vector<int> missing(n);
  for (int v = 0; v < n; ++v) missing[v] = static_cast<int>(problem.ImmediatePredecessors(v).size());
  std::vector<int> ready;
  const auto visit = [&](int v) {
    for (int s : problem.ImmediateSuccessors(v)) {
      if (--missing[s] == 0 && s != n - 1) ready.push_back(s);
    }
  };
  visit(0);
  int last = 0;
  while (!ready.empty()) {
    // The three cheapest ready nodes (by arc cost from `last`, ties by id for determinism).
    int pick[3] = {-1, -1, -1};
    const auto better = [&](int a, int b) {
      const double ca = problem.cost(last, ready[a]);
      const double cb = problem.cost(last, ready[b]);
      return ca < cb || (ca == cb && ready[a] < ready[b]);
    };
    for (int r = 0; r < static_cast<int>(ready.size()); ++r) {
      if (pick[0] < 0 || better(r, pick[0])) {
        pick[2] = pick[1];
        pick[1] = pick[0];
        pick[0] = r;
      } else if (pick[1] < 0 || better(r, pick[1])) {
        pick[2] = pick[1];
        pick[1] = r;
      } else if (pick[2] < 0 || better(r, pick[2])) {
        pick[2] = r;
      }
    }
    int chosen = pick[0];
    if (rng != nullptr && noise > 0.0 && rng->Bernoulli(noise)) {
      const int alternatives = (pick[1] >= 0 ? 1 : 0) + (pick[2] >= 0 ? 1 : 0);
      if (alternatives > 0) chosen = pick[1 + static_cast<int>(rng->UniformInt(0, alternatives - 1))];
    }
    const int v = ready[chosen];
    ready[chosen] = ready.back();
    ready.pop_back();
    order.push_back(v);
    visit(v);
    last = v;
  }
  order.push_back(n - 1);
  return order;
}

namespace {

// Iterated local search on the neighbour-list moves: double-bridge kick, local search, keep the
// result when it is not worse than the current order by more than the slack, else go back; new
// best orders get a SOP-3-exchange polish (its larger neighbourhood, rarely run).
void RunCandidateIls(const SopProblem& problem, const HeuristicOptions& options, const Deadline& deadline, Rng& rng,
                     Sop3Exchange& polish, HeuristicResult& result) {
  const int n = problem.size();
  CandidateSearch cs(problem, options.candidate_neighbours, options.candidate_max_segment,
                     options.candidate_segment_swaps);
  cs.SetChainMaxDelta(options.candidate_chain_max_arcs * result.cost / static_cast<double>(n - 1));
  cs.SetOrder(result.order);
  result.improving_moves += cs.Optimize(deadline);
  std::vector<int> current = cs.order();
  double current_cost = cs.RecomputeCost();
  if (current_cost < result.cost) {
    result.cost = current_cost;
    result.order = current;
  }
  int since_improvement = 0;
  const double eps = 1e-12 * (1.0 + std::abs(result.cost));
  const std::int64_t first_iteration = result.iterations;
  while (true) {
    if (options.max_iterations > 0 && result.iterations >= options.max_iterations) break;
    // The budget clock can be a system call; an iteration is ~20 us, so look every 8th.
    if (((result.iterations - first_iteration) & 7) == 0 && deadline.Expired()) break;
    ++result.iterations;
    (void)cs.Kick(rng, options.candidate_kick_segment);
    result.improving_moves += cs.Optimize(deadline);
    double c = cs.cost();
    if (c < result.cost - eps) {
      if (options.candidate_polish) {
        polish.SetOrder(cs.order());
        result.improving_moves += polish.Optimize(deadline);
        if (polish.RecomputeCost() < c - eps) cs.SetOrder(polish.order());
      }
      c = cs.RecomputeCost();
      result.cost = c;
      result.order = cs.order();
      since_improvement = 0;
    } else {
      ++since_improvement;
    }
    const double reference = options.candidate_accept_from_best ? result.cost : current_cost;
    const double slack = options.candidate_accept_worse_arcs * reference / static_cast<double>(n - 1);
    if (c <= reference + slack + eps) {
      current = cs.order();
      current_cost = c;
    } else {
      cs.Restore(current, current_cost);
    }
    if (since_improvement >= options.candidate_restart_after_iterations) {
      current = result.order;
      current_cost = result.cost;
      cs.Restore(current, current_cost);
      since_improvement = 0;
    }
  }
}

}  // namespace

HeuristicResult SolveSopHeuristic(const SopProblem& problem, const HeuristicOptions& options, const Clock& clock,
                                  const std::vector<int>* initial) {
  HeuristicResult result;
  if (!problem.IsFeasible()) return result;
  const int n = problem.size();
  const double start_s = clock.NowSeconds();
  const Deadline deadline = options.time_limit_s > 0.0 ? Deadline(clock, options.time_limit_s) : Deadline();
  if (n <= 3) {
    result.order.resize(n);
    for (int v = 0; v < n; ++v) result.order[v] = v;
    result.cost = OrderCost(problem, result.order);
    result.construction_cost = result.cost;
    result.found = true;
    return result;
  }
  Rng rng(options.seed);
  const double asymmetry = CostAsymmetry(problem);
  const bool reversed_exchanges = options.reversed_exchanges && asymmetry <= options.reversed_exchange_max_asymmetry;
  Sop3Exchange ls(problem, options.reversal_moves, options.max_segment_length, options.gain_filter,
                  reversed_exchanges);
  const auto consider = [&](const std::vector<int>& order) {
    if (order.empty()) return;
    ls.SetOrder(order);
    result.improving_moves += ls.Optimize(deadline);
    const double c = ls.RecomputeCost();
    if (!result.found || c < result.cost) {
      result.found = true;
      result.cost = c;
      result.order = ls.order();
    }
  };
  if (options.greedy_starts > 0 || initial == nullptr) consider(GreedyOrder(problem));
  if (initial != nullptr) consider(*initial);
  for (int s = 1; s < options.greedy_starts && !deadline.Expired(); ++s) {
    consider(GreedyOrder(problem, &rng, options.greedy_noise));
  }
  // Restricted DP with widening widths: strong on densely constrained instances, where few
  // sets are precedence-closed; each width gets what is left of the beam's share of the budget.
  const bool candidate_ils = options.candidate_search && asymmetry <= options.candidate_max_asymmetry;
  if (options.beam_max_width > 0 && !(candidate_ils && options.candidate_skip_beam)) {
    const double beam_end_s = options.time_limit_s * options.beam_time_fraction;
    for (int width = 64; width <= options.beam_max_width; width *= 8) {
      if (deadline.Expired()) break;
      Deadline beam_deadline;
      if (options.time_limit_s > 0.0) {
        const double left = beam_end_s - (clock.NowSeconds() - start_s);
        if (left <= 0.0) break;
        beam_deadline = Deadline(clock, left);
      }
      std::vector<int> order = SolveSopBeam(problem, width, beam_deadline);
      if (order.empty()) break;
      consider(order);
    }
  }
  result.construction_cost = result.cost;

  if (candidate_ils) {
    result.used_candidate_search = true;
    RunCandidateIls(problem, options, deadline, rng, ls, result);
    result.cost = OrderCost(problem, result.order);
    return result;
  }

  // Iterated local search.
  ls.Restore(result.order, result.cost);
  std::vector<int> current = result.order;
  double current_cost = result.cost;
  int since_improvement = 0;
  const double eps = 1e-12 * (1.0 + std::abs(result.cost));
  while (true) {
    if (options.max_iterations > 0 && result.iterations >= options.max_iterations) break;
    if (deadline.Expired()) break;
    ++result.iterations;
    for (int s = 0; s < options.perturbation_swaps; ++s) (void)ls.RandomSwap(rng, options.perturbation_max_segment);
    result.improving_moves += ls.Optimize(deadline);
    const double c = ls.cost();
    if (c < result.cost - eps) {
      const double exact = ls.RecomputeCost();
      result.cost = exact;
      result.order = ls.order();
      since_improvement = 0;
    } else {
      ++since_improvement;
    }
    const double slack = options.accept_worse_arcs * current_cost / static_cast<double>(n - 1);
    if (c <= current_cost + slack + eps) {
      current = ls.order();
      current_cost = ls.cost();
    } else {
      ls.Restore(current, current_cost);
    }
    if (since_improvement >= options.restart_after_iterations) {
      current = result.order;
      current_cost = result.cost;
      ls.Restore(current, current_cost);
      since_improvement = 0;
    }
  }
  result.cost = OrderCost(problem, result.order);
  return result;
}

}  // namespace airhunt::sop
