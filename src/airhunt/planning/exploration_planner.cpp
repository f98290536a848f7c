#include "airhunt/planning/exploration_planner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace airhunt::planning {
namespace {

double Ms(const Clock* clock, double t0_s) { return clock != nullptr ? 1e3 * (clock->NowSeconds() - t0_s) : 0.0; }
double Now(const Clock* clock) { return clock != nullptr ? clock->NowSeconds() : 0.0; }

Aabb FlightVolume(const ViewpointOptions& o) {
  return Aabb(Vec3d(o.flight_volume_min_m[0], o.flight_volume_min_m[1], o.flight_volume_min_m[2]),
              Vec3d(o.flight_volume_max_m[0], o.flight_volume_max_m[1], o.flight_volume_max_m[2]));
}

}  // namespace

const char* ExplorationStatusName(ExplorationStatus status) {
  switch (status) {
    case ExplorationStatus::kOk: return "ok";
    case ExplorationStatus::kNoFrontiers: return "no_frontiers";
    case ExplorationStatus::kNoReachableViewpoint: return "no_reachable_viewpoint";
  }
  return "unknown";
}

std::string ExplorationOptions::Validate() const {
  if (std::string why = clusters.Validate(); !why.empty()) return "clusters." + why;
  if (std::string why = viewpoints.Validate(); !why.empty()) return "viewpoints." + why;
  if (std::string why = costs.Validate(); !why.empty()) return "costs." + why;
  if (std::string why = tour.Validate(); !why.empty()) return "tour." + why;
  if (std::string why = refinement.Validate(); !why.empty()) return "refinement." + why;
  if (!(two_stage_value_threshold >= 0.0 && two_stage_value_threshold <= 1.0)) {
    return fmt::format("two_stage_value_threshold = {}: must be in [0, 1]", two_stage_value_threshold);
  }
  if (dormant_retries_per_update < 0) {
    return fmt::format("dormant_retries_per_update = {}: must be >= 0", dormant_retries_per_update);
  }
  if (max_tour_clusters < 0) return fmt::format("max_tour_clusters = {}: must be >= 0 (0 = all)", max_tour_clusters);
  return "";
}

void VisitFields(FieldVisitor& v, ExplorationOptions& o) {
  v.Enum("strategy", &o.strategy,
         {{"sgcp", TourStrategy::kSgcp},
          {"value-greedy", TourStrategy::kValueGreedy},
          {"scalarization", TourStrategy::kScalarization},
          {"two-stage", TourStrategy::kTwoStage},
          {"geometric", TourStrategy::kGeometric}},
         "global tour strategy");
  v.Section("clusters", &o.clusters, "semantic frontier clusters (paper V-A)");
  v.Section("viewpoints", &o.viewpoints, "viewpoint generation (paper V-B)");
  v.Section("costs", &o.costs, "travel-time costs between viewpoints (paper V-C)");
  v.Section("tour", &o.tour, "global tour and SOP (paper V-C)");
  v.Section("refinement", &o.refinement, "local viewpoint refinement (paper V-D)");
  v.Field("two_stage_value_threshold", &o.two_stage_value_threshold, "two-stage: clusters below this value are skipped");
  v.Field("dormant_retries_per_update", &o.dormant_retries_per_update,
          "dormant clusters whose viewpoints are retried per update after a map change");
  v.Field("max_tour_clusters", &o.max_tour_clusters,
          "receding horizon: clusters per tour, first those the strategy may visit first (sgcp: value within tour.rho of the best), then the nearest (0 = all)");
}

std::vector<int> SelectTourHorizon(const std::vector<bool>& priority, const std::vector<double>& travel_s,
                                   int max_clusters) {
  const int n = static_cast<int>(priority.size());
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  if (max_clusters <= 0 || n <= max_clusters) return order;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (priority[a] != priority[b]) return static_cast<bool>(priority[a]);
    return travel_s[a] < travel_s[b];
  });
  order.resize(static_cast<std::size_t>(max_clusters));
  std::sort(order.begin(), order.end());
  return order;
}

ExplorationPlanner::ExplorationPlanner(const ExplorationOptions& options)
    : options_(options), clusterer_([&] {
        if (const std::string why = options.Validate(); !why.empty()) {
          throw std::invalid_argument("ExplorationOptions: " + why);
        }
        return options.clusters;
      }()) {}

ExplorationUpdateResult ExplorationPlanner::Update(const map::OccupancyMap& occupancy,
                                                   const map::FrontierTracker& frontiers, const map::ValueMap& values,
                                                   const Clock* clock) {
  const double t0 = Now(clock);
  ExplorationUpdateResult out;
  out.clusters = clusterer_.Update(frontiers, values, clock);
  std::vector<FrontierCluster>& clusters = clusterer_.mutable_clusters();
  std::vector<bool> fresh(clusters.size(), false);
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    FrontierCluster& c = clusters[i];
    if (c.viewpoints_stale) {
      GenerateViewpoints(occupancy, options_.viewpoints, &c);
      fresh[i] = true;
      ++out.viewpoints_generated;
    } else if (c.gains_stale) {
      RefreshViewpointGains(&c, options_.viewpoints);
      ++out.gains_refreshed;
    }
  }
  // A map change can free ring positions of dormant clusters: retry a few per update, round robin.
  if (occupancy.update_counter() != seen_occupancy_update_ && !clusters.empty()) {
    int retried = 0;
    for (std::size_t n = 0; n < clusters.size() && retried < options_.dormant_retries_per_update; ++n) {
      const std::size_t i = (dormant_cursor_ + n) % clusters.size();
      FrontierCluster& c = clusters[i];
      if (!c.dormant || fresh[i]) continue;
      GenerateViewpoints(occupancy, options_.viewpoints, &c);
      ++out.viewpoints_generated;
      ++retried;
      if (retried == options_.dormant_retries_per_update) dormant_cursor_ = (dormant_cursor_ + n + 1) % clusters.size();
    }
  }
  seen_occupancy_update_ = occupancy.update_counter();
  out.duration_ms = Ms(clock, t0);
  last_update_ms_ = out.duration_ms;
  return out;
}

void ExplorationPlanner::set_search_ring(const std::optional<SearchRing>& ring) {
  if (ring && !(ring->center_W.allFinite() && std::isfinite(ring->radius_m) && ring->radius_m >= 0.0 &&
                std::isfinite(ring->step_m) && ring->step_m > 0.0)) {
    throw std::invalid_argument(
        fmt::format("search ring: centre ({}, {}), radius {} m and step {} m must be finite, radius >= 0, step > 0",
                    ring->center_W.x(), ring->center_W.y(), ring->radius_m, ring->step_m));
  }
  ring_ = ring;
}

ExplorationPlan ExplorationPlanner::Plan(const PoseYaw& current_W, const map::OccupancyMap& occupancy,
                                         const Clock* clock, const Vec3d& velocity_W, const Clock* timing_clock) {
  ExplorationPlan plan;
  plan.strategy = options_.strategy;
  plan.timings.frontier_viewpoint_ms = last_update_ms_;
  const Clock* timer = clock != nullptr ? clock : timing_clock;
  const double t_tour = Now(timer);
  std::vector<FrontierCluster>& clusters = clusterer_.mutable_clusters();
  plan.clusters_total = static_cast<int>(clusters.size());
  if (clusters.empty()) {
    plan.status = ExplorationStatus::kNoFrontiers;
    plan.message = "no frontier clusters";
    return plan;
  }
  // The map may have changed under an untouched cluster's prime viewpoint since it was made.
  const Aabb volume = FlightVolume(options_.viewpoints);
  for (FrontierCluster& c : clusters) {
    if (!c.dormant && !c.viewpoints.empty() &&
        !IsSafeViewpoint(occupancy, c.viewpoints.front().pose_W.p_W, volume, options_.viewpoints.drone_radius_m)) {
      GenerateViewpoints(occupancy, options_.viewpoints, &c);
    }
  }
  std::vector<int> active;
  std::vector<std::uint64_t> live_ids;
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    if (clusters[i].dormant || clusters[i].viewpoints.empty()) {
      ++plan.clusters_dormant;
      continue;
    }
    active.push_back(static_cast<int>(i));
    live_ids.push_back(clusters[i].id);
  }
  if (active.empty()) {
    plan.status = ExplorationStatus::kNoReachableViewpoint;
    plan.message = fmt::format("all {} clusters are dormant (no safe viewpoint sees them)", clusters.size());
    plan.timings.global_tour_ms = Ms(timer, t_tour);
    return plan;
  }
  std::sort(live_ids.begin(), live_ids.end());
  // Every active cluster keeps its cached costs, also one beyond this tour's horizon or ring.
  cost_cache_.Prune(live_ids);
  if (ring_) {
    std::vector<double> distance(active.size());  // of each active cluster's centroid from the centre, in x/y
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < active.size(); ++k) {
      distance[k] = (clusters[active[k]].centroid_W.head<2>() - ring_->center_W).norm();
      nearest = std::min(nearest, distance[k]);
    }
    // Nothing left inside: the ring grows just past the nearest cluster.
    if (nearest > ring_->radius_m) ring_->radius_m = nearest + ring_->step_m;
    double best_inside = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < active.size(); ++k) {
      if (distance[k] <= ring_->radius_m) best_inside = std::max(best_inside, clusters[active[k]].mean_value);
    }
    // Beyond the ring, what the values set distinctly above everything inside (SGCP's rho).
    const bool admit = ring_->admit_distinct_values && options_.strategy != TourStrategy::kGeometric;
    std::vector<int> inside;
    for (std::size_t k = 0; k < active.size(); ++k) {
      const int i = active[k];
      if (distance[k] <= ring_->radius_m) {
        inside.push_back(i);
      } else if (admit && clusters[i].mean_value - best_inside > options_.tour.rho) {
        inside.push_back(i);
        ++plan.clusters_admitted_by_value;
      }
    }
    plan.clusters_beyond_ring = static_cast<int>(active.size() - inside.size());
    active = std::move(inside);
  }
  if (options_.max_tour_clusters > 0 && static_cast<int>(active.size()) > options_.max_tour_clusters) {
    double best = 0.0;
    for (int i : active) best = std::max(best, clusters[i].mean_value);
    std::vector<bool> priority;
    std::vector<double> travel_s;
    for (int i : active) {
      const double v = clusters[i].mean_value;
      switch (options_.strategy) {
        // Same test as the value-gap precedence (s_i - s_j > rho): outside it a cluster has a
        // predecessor, so SGCP cannot visit it first.
        case TourStrategy::kSgcp:
        case TourStrategy::kValueGreedy:
        case TourStrategy::kScalarization: priority.push_back(!(best - v > options_.tour.rho)); break;
        case TourStrategy::kTwoStage: priority.push_back(v >= options_.two_stage_value_threshold); break;
        case TourStrategy::kGeometric: priority.push_back(false); break;
      }
      travel_s.push_back(StraightLineCost(current_W, clusters[i].viewpoints.front().pose_W, options_.costs.v_max_m_s,
                                          options_.costs.omega_max_rad_s));
    }
    std::vector<int> kept;
    for (int k : SelectTourHorizon(priority, travel_s, options_.max_tour_clusters)) {
      kept.push_back(active[k]);
    }
    plan.clusters_beyond_horizon = static_cast<int>(active.size() - kept.size());
    active = std::move(kept);
  }

  // Cost matrix: 0 = current pose, k+1 = active cluster k's prime viewpoint.
  const int n = static_cast<int>(active.size());
  TourProblem problem;
  problem.values.resize(static_cast<std::size_t>(n));
  problem.costs_s.assign(static_cast<std::size_t>(n + 1) * (n + 1), 0.0);
  const auto at = [&](int a, int b) -> double& { return problem.costs_s[static_cast<std::size_t>(a) * (n + 1) + b]; };
  for (int k = 0; k < n; ++k) {
    const FrontierCluster& ck = clusters[active[k]];
    problem.values[k] = ck.mean_value;
    const PathCost from_current =
        CostFromCurrent(occupancy, current_W, velocity_W, ck.viewpoints.front().pose_W, options_.costs, clock);
    ++plan.costs_computed;
    at(0, k + 1) = from_current.time_s;
    at(k + 1, 0) = from_current.time_s;
    for (int l = 0; l < k; ++l) {
      const FrontierCluster& cl = clusters[active[l]];
      const PathCost c = cost_cache_.Get(ck.id, ck.viewpoint_version, ck.viewpoints.front().pose_W, cl.id,
                                         cl.viewpoint_version, cl.viewpoints.front().pose_W, occupancy, options_.costs,
                                         clock, &plan.costs_computed);
      at(k + 1, l + 1) = c.time_s;
      at(l + 1, k + 1) = c.time_s;
    }
  }
  plan.timings.cost_ms = Ms(timer, t_tour);
  if (options_.tour.sop_warm_start && !previous_order_.empty()) {
    std::unordered_map<std::uint64_t, int> index_of;
    index_of.reserve(active.size());
    for (int k = 0; k < n; ++k) index_of.emplace(clusters[active[k]].id, k);
    for (std::uint64_t id : previous_order_) {
      if (auto it = index_of.find(id); it != index_of.end()) problem.initial_order.push_back(it->second);
    }
    plan.warm_start_clusters = static_cast<int>(problem.initial_order.size());
  }

  SimClock still;
  TourResult tour = PlanTour(options_.strategy, problem, options_.tour, options_.two_stage_value_threshold,
                             clock != nullptr ? *clock : still);
  plan.sop_used = tour.sop_used;
  plan.sop_status = tour.sop_status;
  if (!tour.status.ok()) {
    // Cannot happen for a well-formed matrix (value-gap precedences are acyclic); should the SOP
    // still fail, the value-sorted order honours every value-gap precedence.
    plan.message = "tour fell back to value order: " + tour.status.ToString();
    tour.order.resize(static_cast<std::size_t>(n));
    std::iota(tour.order.begin(), tour.order.end(), 0);
    std::stable_sort(tour.order.begin(), tour.order.end(),
                     [&](int a, int b) { return problem.values[a] > problem.values[b]; });
  } else {
    plan.message = tour.message;
  }
  plan.tour_cost_s = TourCost(problem, tour.order);
  for (const auto& [before, after] : tour.precedences) {
    plan.precedences.emplace_back(clusters[active[before]].id, clusters[active[after]].id);
  }
  for (int k : tour.order) plan.cluster_order.push_back(clusters[active[k]].id);
  previous_order_ = plan.cluster_order;
  plan.timings.global_tour_ms = Ms(timer, t_tour);

  // Local refinement over the leading clusters of the tour (paper §V-D).
  const double t_ref = Now(timer);
  const std::size_t head =
      options_.refinement.enabled ? std::min<std::size_t>(tour.order.size(), options_.refinement.num_clusters) : 0;
  std::vector<int> choice(head, 0);
  if (head > 0) {
    std::vector<std::vector<PoseYaw>> layers(head);
    for (std::size_t k = 0; k < head; ++k) {
      for (const Viewpoint& vp : clusters[active[tour.order[k]]].viewpoints) layers[k].push_back(vp.pose_W);
    }
    const PoseYaw* next =
        head < tour.order.size() ? &clusters[active[tour.order[head]]].viewpoints.front().pose_W : nullptr;
    const RefinementResult r =
        RefineViewpoints(current_W, layers, next, options_.costs.v_max_m_s, options_.costs.omega_max_rad_s);
    if (r.choice.size() == head) choice = r.choice;
    plan.refined_cost_s = r.cost_s;
  }
  for (std::size_t k = 0; k < tour.order.size(); ++k) {
    const FrontierCluster& c = clusters[active[tour.order[k]]];
    plan.route.push_back(c.viewpoints[k < head ? static_cast<std::size_t>(choice[k]) : 0]);
  }
  plan.timings.local_refinement_ms = Ms(timer, t_ref);
  plan.tour_problem = std::move(problem);
  plan.status = ExplorationStatus::kOk;
  return plan;
}

}  // namespace airhunt::planning
