#include "airhunt/sop/solver.hpp"

#include <cmath>
#include <sstream>

namespace airhunt::sop {

std::string SopOptions::Validate() const {
  if (std::string why = ValidateSolveBudget(time_limit_s, max_iterations); !why.empty()) return why;
  std::ostringstream os;
  if (exact_max_nodes < 0) {
    os << "exact_max_nodes must be >= 0, got " << exact_max_nodes;
  } else if (!(exact_time_fraction >= 0.0 && exact_time_fraction < 1.0)) {
    os << "exact_time_fraction must be in [0, 1), got " << exact_time_fraction;
  } else if (!(exact_min_precedence_density >= 0.0 && exact_min_precedence_density <= 1.0)) {
    os << "exact_min_precedence_density must be in [0, 1], got " << exact_min_precedence_density;
  } else if (!(memory_limit_mb > 0.0)) {
    os << "memory_limit_mb must be > 0, got " << memory_limit_mb;
  } else {
    HeuristicOptions h = heuristic;
    h.time_limit_s = time_limit_s;
    h.max_iterations = max_iterations;
    const std::string why = h.Validate();
    if (!why.empty()) os << "heuristic." << why;
  }
  return os.str();
}

void VisitFields(FieldVisitor& v, SopOptions& o) {
  v.Field("time_limit_s", &o.time_limit_s, "total wall-time budget [s]; 0 = none (then max_iterations > 0)");
  v.Field("max_iterations", &o.max_iterations, "heuristic iteration cap; 0 = none");
  v.Field("seed", &o.seed, "random seed of the heuristic");
  v.Field("exact_max_nodes", &o.exact_max_nodes, "instances up to this size go to the exact DP first");
  v.Field("exact_time_fraction", &o.exact_time_fraction,
          "share of the budget for the bounded exact DP after the heuristic (larger instances)");
  v.Field("exact_min_precedence_density", &o.exact_min_precedence_density,
          "run that exact phase only when this share of node pairs is ordered by precedence");
  v.Field("memory_limit_mb", &o.memory_limit_mb, "memory cap of the exact DP [MiB]");
  v.Section("heuristic", &o.heuristic, "heuristic tuning");
}

const char* SopStatusName(SopStatus status) {
  switch (status) {
    case SopStatus::kOptimal: return "optimal";
    case SopStatus::kFeasible: return "feasible";
    case SopStatus::kInfeasible: return "infeasible";
    case SopStatus::kTimeLimitWithoutSolution: return "time_limit_without_solution";
  }
  return "unknown";
}

const char* SopAlgorithmName(SopAlgorithm algorithm) {
  switch (algorithm) {
    case SopAlgorithm::kNone: return "none";
    case SopAlgorithm::kExact: return "exact_dp";
    case SopAlgorithm::kHeuristic: return "heuristic_ils";
    case SopAlgorithm::kHeuristicThenExact: return "heuristic_ils+exact_dp";
    case SopAlgorithm::kExactThenHeuristic: return "exact_dp+heuristic_ils";
  }
  return "unknown";
}

Result<SopResult> SolveSop(const SopProblem& problem, const SopOptions& options, const Clock& clock,
                           const std::vector<int>* initial) {
  if (const std::string why = options.Validate(); !why.empty()) return InvalidArgument("SopOptions: " + why);
  if (initial != nullptr && problem.IsFeasible()) {
    if (Status s = CheckOrder(problem, *initial); !s.ok()) return InvalidArgument("initial order: " + s.message());
  }
  const Stopwatch watch(clock);
  SopResult result;
  if (!problem.IsFeasible()) {
    result.status = SopStatus::kInfeasible;
    result.message = problem.InfeasibilityReason();
    result.elapsed_s = watch.ElapsedSeconds();
    return result;
  }
  const bool timed = options.time_limit_s > 0.0;
  const auto remaining_s = [&] { return options.time_limit_s - watch.ElapsedSeconds(); };
  ExactOptions exact_options;
  exact_options.memory_limit_mb = options.memory_limit_mb;
  const int n = problem.size();

  if (n <= options.exact_max_nodes) {
    const Deadline deadline = timed ? Deadline(clock, options.time_limit_s) : Deadline();
    ExactResult exact = SolveSopExact(problem, exact_options, deadline);
    result.dp_states = exact.states;
    result.exact_status = exact.status;
    if (exact.status == ExactStatus::kOptimal) {
      result.status = SopStatus::kOptimal;
      result.cost = exact.cost;
      result.order = std::move(exact.order);
      result.proven_optimal = true;
      result.algorithm = SopAlgorithm::kExact;
      result.message = "exact DP finished";
      result.elapsed_s = watch.ElapsedSeconds();
      return result;
    }
    result.algorithm = SopAlgorithm::kExactThenHeuristic;
    result.message = std::string("exact DP gave up (") + ExactStatusName(exact.status) + "); ";
  }

  HeuristicOptions heuristic = options.heuristic;
  heuristic.seed = options.seed;
  heuristic.max_iterations = options.max_iterations;
  const double pairs = 0.5 * static_cast<double>(n) * static_cast<double>(n - 1);
  const double density = pairs > 0.0 ? static_cast<double>(problem.ClosedPrecedenceCount()) / pairs : 1.0;
  const bool exact_after = timed && options.exact_time_fraction > 0.0 && n > options.exact_max_nodes &&
                           density >= options.exact_min_precedence_density;
  if (timed) {
    const double share = exact_after ? 1.0 - options.exact_time_fraction : 1.0;
    // At least a sliver, so the construction always runs and yields a feasible order.
    heuristic.time_limit_s = std::max(1e-3, remaining_s() * share);
  } else {
    heuristic.time_limit_s = 0.0;
  }
  HeuristicResult h = SolveSopHeuristic(problem, heuristic, clock, initial);
  result.iterations = h.iterations;
  if (result.algorithm == SopAlgorithm::kNone) result.algorithm = SopAlgorithm::kHeuristic;
  if (!h.found) {
    result.status = SopStatus::kTimeLimitWithoutSolution;
    result.message += "no feasible order found within the budget";
    result.elapsed_s = watch.ElapsedSeconds();
    return result;
  }
  result.status = SopStatus::kFeasible;
  result.cost = h.cost;
  result.order = std::move(h.order);
  result.message += "heuristic finished";

  if (exact_after && remaining_s() > 0.0) {
    result.algorithm = SopAlgorithm::kHeuristicThenExact;
    ExactResult exact = SolveSopExact(problem, exact_options, Deadline(clock, remaining_s()), result.cost);
    result.dp_states = exact.states;
    result.exact_status = exact.status;
    if (exact.status == ExactStatus::kOptimal && exact.cost <= result.cost) {
      result.cost = exact.cost;
      result.order = std::move(exact.order);
      result.status = SopStatus::kOptimal;
      result.proven_optimal = true;
      result.message += "; bounded exact DP found the optimum";
    } else if (exact.status == ExactStatus::kBoundIsOptimal) {
      result.status = SopStatus::kOptimal;
      result.proven_optimal = true;
      result.message += "; bounded exact DP proved it optimal";
    } else {
      result.message += std::string("; bounded exact DP gave up (") + ExactStatusName(exact.status) + ")";
    }
  }
  result.elapsed_s = watch.ElapsedSeconds();
  return result;
}

}  // namespace airhunt::sop
