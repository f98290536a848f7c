#pragma once
/// @file
/// The exploration planner of the planning pathway (paper §V, SGCP and its baselines): semantic
/// frontier clusters, their viewpoints, the global cluster tour by the configured strategy and the
/// local viewpoint refinement, behind one stateful facade the mission loop calls at ~10 Hz.
///
/// Update() keeps clusters and viewpoints current (incremental, see frontier_clusters.hpp);
/// Plan() builds the tour from the current pose. Timings are measured with the given Clock only.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/map/frontier.hpp"
#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/map/value_map.hpp"
#include "airhunt/planning/frontier_clusters.hpp"
#include "airhunt/planning/local_refinement.hpp"
#include "airhunt/planning/tour_costs.hpp"
#include "airhunt/planning/tour_strategies.hpp"
#include "airhunt/planning/viewpoints.hpp"
#include "airhunt/sop/solver.hpp"

namespace airhunt::planning {

struct ExplorationOptions {
  TourStrategy strategy = TourStrategy::kSgcp;
  ClusterOptions clusters;
  ViewpointOptions viewpoints;
  CostOptions costs;
  TourOptions tour;
  RefinementOptions refinement;
  /// two-stage only: clusters with s_i below this are left out of the tour (ApexNav-style). The
  /// paper gives no value; 0.5 is the middle of the value range.
  double two_stage_value_threshold = 0.5;
  /// Dormant clusters retried per Update() (round robin) when the occupancy map changed: a
  /// newly observed region can make a ring position free.
  int dormant_retries_per_update = 4;
  /// Receding horizon of the tour: at most this many active clusters enter a Plan()'s cost matrix
  /// and SOP; 0 = all. Chosen first are the clusters the strategy may visit first, nearest first
  /// (sgcp, value-greedy, scalarization: value within tour.rho of the highest, the only clusters
  /// SGCP's value-gap precedences let go first; two-stage: value >= two_stage_value_threshold;
  /// geometric: none), then the nearest others, by straight-line travel time. The rest are
  /// planned when the drone comes closer: only the route's first viewpoint is flown before the
  /// next re-plan. Paper episodes reach 150-300 active clusters (FUEL-style planners see tens),
  /// and the cost matrix and the SOP grow with the square and more. 60: see the closing note of
  /// issue 8 (sim_speed and SR on 24 paper episodes with and without).
  int max_tour_clusters = 60;

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, ExplorationOptions& o);

/// Indices of the clusters Plan() puts in the tour under ExplorationOptions::max_tour_clusters
/// (all when 0 or not more than that), in increasing order: the `priority` ones before the others,
/// each by increasing `travel_s` (straight-line travel time from the current pose), ties by index.
[[nodiscard]] std::vector<int> SelectTourHorizon(const std::vector<bool>& priority, const std::vector<double>& travel_s,
                                                 int max_clusters);

/// A horizontal disc the tour stays inside (ExplorationPlanner::set_search_ring): an expanding
/// search around the start. Plan() orders only the active clusters whose centroid lies within
/// radius_m of center_W in x/y. When none does, the ring grows to the nearest active cluster's
/// distance plus step_m (so the search never stalls), and the grown radius is kept.
///
/// With `admit_distinct_values`, a strategy that reads values (every one but geometric) also
/// orders a cluster beyond the ring whose value exceeds the best value inside it by more than the
/// tour's rho: SGCP's own test for "distinctly more promising" (the value-gap precedence). The
/// ring then bounds the search only where the values do not tell the regions apart, as SGCP
/// falls back to proximity where they do not.
struct SearchRing {
  Vec2d center_W = Vec2d::Zero();
  double radius_m = 0.0;
  double step_m = 10.0;
  bool admit_distinct_values = false;
};

struct ExplorationTimings {
  double frontier_viewpoint_ms = 0;  ///< last Update(): clusters + viewpoints
  double global_tour_ms = 0;         ///< Plan(): costs + strategy (SOP)
  double local_refinement_ms = 0;    ///< Plan(): refinement
  double cost_ms = 0;                ///< part of global_tour_ms spent on the cost matrix
};

enum class ExplorationStatus { kOk, kNoFrontiers, kNoReachableViewpoint };
/// "ok", "no_frontiers", "no_reachable_viewpoint".
[[nodiscard]] const char* ExplorationStatusName(ExplorationStatus status);

struct ExplorationPlan {
  ExplorationStatus status = ExplorationStatus::kNoFrontiers;
  std::vector<std::uint64_t> cluster_order;  ///< cluster ids in visiting order
  /// Refined viewpoints in visiting order; route[0] is the next goal.
  std::vector<Viewpoint> route;
  /// What the strategy ordered: the active clusters' values, their travel-time matrix with the
  /// drone's pose as node 0 and the warm start (empty when no tour was solved). For recording
  /// and offline study of the tour (planning/tour_record.hpp).
  TourProblem tour_problem;
  ExplorationTimings timings;
  TourStrategy strategy = TourStrategy::kSgcp;
  /// Precedences the tour honoured, as cluster ids (before, after); sgcp only.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> precedences;
  bool sop_used = false;
  sop::SopStatus sop_status = sop::SopStatus::kTimeLimitWithoutSolution;
  double tour_cost_s = 0.0;     ///< travel time along the prime viewpoints of cluster_order
  double refined_cost_s = 0.0;  ///< travel time of the refined head of the route
  int clusters_total = 0;
  int clusters_dormant = 0;
  /// Active clusters left out of this tour by ExplorationOptions::max_tour_clusters.
  int clusters_beyond_horizon = 0;
  /// Active clusters left out because they lie outside the search ring (set_search_ring).
  int clusters_beyond_ring = 0;
  /// Clusters beyond the ring ordered anyway for their distinctly higher value
  /// (SearchRing::admit_distinct_values; not counted in clusters_beyond_ring).
  int clusters_admitted_by_value = 0;
  int costs_computed = 0;       ///< cache misses in this Plan()
  int warm_start_clusters = 0;  ///< clusters of the previous tour the SOP started from
  std::string message;
};

struct ExplorationUpdateResult {
  ClusterUpdateResult clusters;
  int viewpoints_generated = 0;   ///< clusters whose viewpoints were regenerated
  int gains_refreshed = 0;
  double duration_ms = 0.0;
};

class ExplorationPlanner {
 public:
  /// Throws std::invalid_argument with Validate()'s message when `options` are invalid.
  explicit ExplorationPlanner(const ExplorationOptions& options);

  /// After the occupancy map, the frontier tracker and/or the value map changed (~10 Hz).
  /// Incremental: uses frontiers.ChangesSince and re-reads the values of clustered voxels.
  /// `clock` (may be null) only times.
  ExplorationUpdateResult Update(const map::OccupancyMap& occupancy, const map::FrontierTracker& frontiers,
                                 const map::ValueMap& values, const Clock* clock = nullptr);

  /// Orders the clusters from the current pose with the configured strategy. `clock` (may be
  /// null) times and bounds the SOP and the path searches; without it the SOP's iteration cap
  /// alone bounds it. `timing_clock` (may be null) times when `clock` is null: in simulated time
  /// nothing may depend on the wall clock, yet the computation-time table wants wall times.
  /// `velocity_W` (the drone's) feeds the direction-change term of the costs from the pose.
  /// The SOP starts from the previous Plan's order (TourOptions::sop_warm_start).
  ExplorationPlan Plan(const PoseYaw& current_W, const map::OccupancyMap& occupancy, const Clock* clock = nullptr,
                       const Vec3d& velocity_W = Vec3d::Zero(), const Clock* timing_clock = nullptr);

  [[nodiscard]] const std::vector<FrontierCluster>& clusters() const { return clusterer_.clusters(); }
  [[nodiscard]] const ExplorationOptions& options() const { return options_; }
  /// Changes the strategy (benchmark ablations) without losing the clusters.
  void set_strategy(TourStrategy strategy) { options_.strategy = strategy; }
  /// Bounds the next Plan()s to a disc (SearchRing); std::nullopt (the default) = no ring.
  /// Throws std::invalid_argument when the centre or radius is not finite or the radius is < 0.
  void set_search_ring(const std::optional<SearchRing>& ring);
  [[nodiscard]] const std::optional<SearchRing>& search_ring() const { return ring_; }

 private:
  ExplorationOptions options_;
  FrontierClusterer clusterer_;
  TourCostCache cost_cache_;
  std::uint64_t seen_occupancy_update_ = 0;
  std::size_t dormant_cursor_ = 0;
  double last_update_ms_ = 0.0;
  std::vector<std::uint64_t> previous_order_;  ///< cluster ids of the last tour (the warm start)
  std::optional<SearchRing> ring_;
};

}  // namespace airhunt::planning
