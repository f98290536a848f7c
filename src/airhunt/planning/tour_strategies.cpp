#include "airhunt/planning/tour_strategies.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "airhunt/sop/problem.hpp"

namespace airhunt::planning {
namespace {

constexpr std::pair<const char*, TourStrategy> kStrategies[] = {
    {"sgcp", TourStrategy::kSgcp},
    {"value-greedy", TourStrategy::kValueGreedy},
    {"scalarization", TourStrategy::kScalarization},
    {"two-stage", TourStrategy::kTwoStage},
    {"geometric", TourStrategy::kGeometric},
};

// Scalarization divides by the cost; a cluster the drone already stands at would get an infinite
// utility, so costs are floored at this travel time [s].
constexpr double kMinUtilityCost_s = 1e-3;

Status CheckProblem(const TourProblem& p) {
  const std::size_t n = p.values.size();
  if (p.costs_s.size() != (n + 1) * (n + 1)) {
    return InvalidArgument(fmt::format("tour problem: {} clusters need a {} x {} cost matrix, got {} entries", n,
                                       n + 1, n + 1, p.costs_s.size()));
  }
  for (std::size_t i = 0; i < p.costs_s.size(); ++i) {
    if (!(p.costs_s[i] >= 0.0) || !std::isfinite(p.costs_s[i])) {
      return InvalidArgument(fmt::format("tour problem: cost[{}][{}] = {} must be finite and >= 0", i / (n + 1),
                                         i % (n + 1), p.costs_s[i]));
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(p.values[i])) {
      return InvalidArgument(fmt::format("tour problem: value[{}] = {} must be finite", i, p.values[i]));
    }
  }
  return Status::Ok();
}

// The SOP node order to start from: the problem's previous order of the clusters still in the
// subset, the new ones each at its cheapest insertion, then repaired for precedences that appeared
// since. Nodes: 0 = current pose, k + 1 = subset[k], last = end.
std::vector<int> WarmStartOrder(const sop::SopProblem& sp, const TourProblem& problem, const std::vector<int>& subset) {
  const int m = static_cast<int>(subset.size());
  const int n = sp.size();
  std::vector<int> node_of(problem.values.size(), -1);
  for (int k = 0; k < m; ++k) node_of[subset[k]] = k + 1;
  std::vector<bool> placed(static_cast<std::size_t>(n), false);
  std::vector<int> hint{0};
  for (int cluster : problem.initial_order) {
    if (cluster < 0 || cluster >= static_cast<int>(node_of.size())) continue;
    const int v = node_of[cluster];
    if (v > 0 && !placed[v]) {
      placed[v] = true;
      hint.push_back(v);
    }
  }
  for (int v = 1; v <= m; ++v) {
    if (placed[v]) continue;
    std::size_t best_at = hint.size();  // after the last one (the end arc costs nothing)
    double best = sp.cost(hint.back(), v);
    for (std::size_t at = 1; at < hint.size(); ++at) {
      const double d = sp.cost(hint[at - 1], v) + sp.cost(v, hint[at]) - sp.cost(hint[at - 1], hint[at]);
      if (d < best) {
        best = d;
        best_at = at;
      }
    }
    hint.insert(hint.begin() + static_cast<std::ptrdiff_t>(best_at), v);
  }
  hint.push_back(n - 1);
  return sop::RepairOrder(sp, hint);
}

// Open-path SOP over the clusters in `subset` (indices into the problem), from the current pose,
// with the given precedences (subset positions). Writes the order (problem indices) into *out.
void SolveOpenPath(const TourProblem& problem, const std::vector<int>& subset,
                   const std::vector<std::pair<int, int>>& precedences, const TourOptions& options,
                   const Clock& clock, TourResult* out) {
  const int m = static_cast<int>(subset.size());
  if (m == 0) return;
  if (m == 1) {
    out->order = subset;
    return;
  }
  // Nodes: 0 = current pose, 1..m = clusters, m+1 = end (zero cost from every cluster).
  const int n = m + 2;
  std::vector<double> costs(static_cast<std::size_t>(n) * n, 0.0);
  for (int a = 0; a <= m; ++a) {
    const int pa = a == 0 ? 0 : subset[a - 1] + 1;
    for (int b = 1; b <= m; ++b) {
      if (a == b) continue;
      costs[static_cast<std::size_t>(a) * n + b] = problem.cost(pa, subset[b - 1] + 1);
    }
  }
  std::vector<sop::Precedence> prec;
  prec.reserve(precedences.size());
  for (const auto& [before, after] : precedences) prec.push_back({before + 1, after + 1});
  Result<sop::SopProblem> sp = sop::SopProblem::Create(n, std::move(costs), std::move(prec), "exploration_tour");
  if (!sp.ok()) {
    out->status = sp.status();
    return;
  }
  const std::vector<int> initial = options.sop_warm_start && !problem.initial_order.empty() && sp->IsFeasible()
                                       ? WarmStartOrder(*sp, problem, subset)
                                       : std::vector<int>{};
  sop::SopOptions so;
  so.time_limit_s = options.sop_time_budget_s;
  so.max_iterations = options.sop_max_iterations;
  so.seed = options.sop_seed;
  so.exact_max_nodes = options.sop_exact_max_nodes;
  // No bounded exact phase after the heuristic on large instances: on a simulated clock (which does
  // not advance while planning) nothing would bound it but its memory cap.
  so.exact_time_fraction = 0.0;
  so.heuristic.beam_max_width = options.sop_beam_max_width;
  so.heuristic.candidate_polish = options.sop_polish;
  so.heuristic.greedy_starts = options.sop_greedy_starts;
  so.heuristic.max_segment_length = options.sop_max_segment_length;
  so.heuristic.candidate_chain_max_arcs = options.sop_chain_max_arcs;
  Result<sop::SopResult> r = sop::SolveSop(*sp, so, clock, initial.empty() ? nullptr : &initial);
  out->sop_used = true;
  if (!r.ok()) {
    out->status = r.status();
    return;
  }
  out->sop_status = r->status;
  out->sop_algorithm = r->algorithm;
  out->sop_proven_optimal = r->proven_optimal;
  out->message = r->message;
  if (r->status != sop::SopStatus::kOptimal && r->status != sop::SopStatus::kFeasible) {
    out->status = Internal(fmt::format("SOP gave no order: {} ({})", sop::SopStatusName(r->status), r->message));
    return;
  }
  for (int node : r->order) {
    if (node >= 1 && node <= m) out->order.push_back(subset[node - 1]);
  }
}

}  // namespace

const char* TourStrategyName(TourStrategy strategy) {
  for (const auto& [name, s] : kStrategies) {
    if (s == strategy) return name;
  }
  return "unknown";
}

Result<TourStrategy> ParseTourStrategy(std::string_view name) {
  std::string valid;
  for (const auto& [n, s] : kStrategies) {
    if (name == n) return s;
    valid += valid.empty() ? "" : ", ";
    valid += n;
  }
  return InvalidArgument(fmt::format("unknown tour strategy '{}': valid strategies are {}", name, valid));
}

std::string TourOptions::Validate() const {
  if (!(rho >= 0.0) || !std::isfinite(rho)) return fmt::format("rho = {}: must be finite and >= 0", rho);
  if (!(sop_time_budget_s >= 0.0) || !std::isfinite(sop_time_budget_s)) {
    return fmt::format("sop_time_budget_s = {}: must be finite and >= 0", sop_time_budget_s);
  }
  if (sop_max_iterations < 1) return fmt::format("sop_max_iterations = {}: must be >= 1", sop_max_iterations);
  if (!(sop_chain_max_arcs >= 0.0) || !std::isfinite(sop_chain_max_arcs)) {
    return fmt::format("sop_chain_max_arcs = {}: must be finite and >= 0", sop_chain_max_arcs);
  }
  if (sop_max_segment_length < 0) {
    return fmt::format("sop_max_segment_length = {}: must be >= 0", sop_max_segment_length);
  }
  if (sop_greedy_starts < 0) return fmt::format("sop_greedy_starts = {}: must be >= 0", sop_greedy_starts);
  if (sop_beam_max_width < 0) return fmt::format("sop_beam_max_width = {}: must be >= 0", sop_beam_max_width);
  if (sop_exact_max_nodes < 0 || sop_exact_max_nodes > 20) {
    return fmt::format("sop_exact_max_nodes = {}: must be in [0, 20]", sop_exact_max_nodes);
  }
  return "";
}

void VisitFields(FieldVisitor& v, TourOptions& o) {
  v.Field("rho", &o.rho, "value gap s_i - s_j above which cluster i must precede j");
  v.Field("sop_time_budget_s", &o.sop_time_budget_s, "SOP time budget [s] on the injected clock");
  v.Field("sop_max_iterations", &o.sop_max_iterations, "SOP heuristic iteration cap (>= 1)");
  v.Field("sop_chain_max_arcs", &o.sop_chain_max_arcs,
          "depth-2 chains of the SOP candidate search, in average arcs (0 = off)");
  v.Field("sop_exact_max_nodes", &o.sop_exact_max_nodes, "SOP instances up to this size try the exact DP first");
  v.Field("sop_beam_max_width", &o.sop_beam_max_width, "widest beam construction of the SOP heuristic (0 = off)");
  v.Field("sop_polish", &o.sop_polish, "polish new best orders of the SOP's candidate search with the SOP-3-exchange");
  v.Field("sop_max_segment_length", &o.sop_max_segment_length,
          "longest segment the SOP-3-exchange local search moves (0 = no limit)");
  v.Field("sop_warm_start", &o.sop_warm_start, "start the SOP from the previous tour (TourProblem::initial_order)");
  v.Field("sop_greedy_starts", &o.sop_greedy_starts,
          "greedy constructions of the SOP heuristic (0 = only the warm start when there is one)");
  v.Field("sop_seed", &o.sop_seed, "SOP heuristic seed");
}

std::vector<std::pair<int, int>> ValueGapPrecedences(const std::vector<double>& values, double rho) {
  std::vector<std::pair<int, int>> out;
  const int n = static_cast<int>(values.size());
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i != j && values[i] - values[j] > rho) out.emplace_back(i, j);
    }
  }
  return out;
}

double TourCost(const TourProblem& problem, const std::vector<int>& order) {
  double c = 0.0;
  int prev = 0;
  for (int i : order) {
    c += problem.cost(prev, i + 1);
    prev = i + 1;
  }
  return c;
}

TourResult PlanTour(TourStrategy strategy, const TourProblem& problem, const TourOptions& options,
                    double two_stage_value_threshold, const Clock& clock) {
  TourResult out;
  if (const std::string why = options.Validate(); !why.empty()) {
    out.status = InvalidArgument("tour options: " + why);
    return out;
  }
  out.status = CheckProblem(problem);
  if (!out.status.ok()) return out;
  const int n = problem.num_clusters();
  std::vector<int> all(static_cast<std::size_t>(n));
  std::iota(all.begin(), all.end(), 0);

  switch (strategy) {
    case TourStrategy::kSgcp: {
      out.precedences = ValueGapPrecedences(problem.values, options.rho);
      SolveOpenPath(problem, all, out.precedences, options, clock, &out);
      break;
    }
    case TourStrategy::kGeometric:
      SolveOpenPath(problem, all, {}, options, clock, &out);
      break;
    case TourStrategy::kTwoStage: {
      std::vector<int> subset;
      for (int i = 0; i < n; ++i) {
        if (problem.values[i] >= two_stage_value_threshold) subset.push_back(i);
      }
      // With no cluster above the threshold the value-based stage has nothing to say: fall back to
      // the distance tour over all of them (ApexNav's behaviour without a high-value frontier).
      if (subset.empty()) subset = all;
      SolveOpenPath(problem, subset, {}, options, clock, &out);
      break;
    }
    case TourStrategy::kValueGreedy: {
      out.order = all;
      std::stable_sort(out.order.begin(), out.order.end(), [&](int a, int b) {
        if (problem.values[a] != problem.values[b]) return problem.values[a] > problem.values[b];
        return problem.cost(0, a + 1) < problem.cost(0, b + 1);
      });
      break;
    }
    case TourStrategy::kScalarization: {
      std::vector<bool> used(static_cast<std::size_t>(n), false);
      int prev = 0;
      for (int step = 0; step < n; ++step) {
        int best = -1;
        double best_utility = -std::numeric_limits<double>::infinity();
        for (int i = 0; i < n; ++i) {
          if (used[i]) continue;
          const double u = problem.values[i] / std::max(kMinUtilityCost_s, problem.cost(prev, i + 1));
          if (u > best_utility) {
            best_utility = u;
            best = i;
          }
        }
        used[best] = true;
        out.order.push_back(best);
        prev = best + 1;
      }
      break;
    }
  }
  if (out.status.ok()) out.cost_s = TourCost(problem, out.order);
  return out;
}

}  // namespace airhunt::planning
