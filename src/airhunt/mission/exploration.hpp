#pragma once
/// @file
/// The mission's settings around the exploration planner (planning::ExplorationPlanner, paper
/// §V): how often the tour is re-planned, when a goal counts as reached, and the altitude band of
/// the goals the mission makes itself (the verified target's viewpoint, naive-async moves).

#include <string>

#include "airhunt/core/options.hpp"
#include "airhunt/planning/exploration_planner.hpp"

namespace airhunt::mission {

struct ExplorationSettings {
  /// The planner. Its strategy is the episode's method's (airhunt → sgcp, ...), its radius and
  /// limits the vehicle's (EffectiveConfig; no keys), and its viewpoint flight volume is
  /// intersected with the scene's (ExplorationVolume). The viewpoint box's ceiling is 10 m (the
  /// exploration band; the authors' release maps 10 m): frontiers and viewpoints stay low, where
  /// the cameras resolve small ground objects, while trajectories and the verified target's goal
  /// keep the whole flight volume (roofs stay reachable). Without it the search climbs to the
  /// 60 m ceiling, because the free cone's upper surface is frontier everywhere (docs/bench.md,
  /// sessions 11 and 13).
  planning::ExplorationOptions planner = [] {
    planning::ExplorationOptions o;
    o.viewpoints.flight_volume_max_m[2] = 10.0;
    return o;
  }();
  /// Plan() again at least this often while searching [s] (new frontiers and value-map updates
  /// change the tour); also whenever the goal is reached or a VLM answer changed the values.
  double replan_period_s = 2.0;
  /// A goal closer than this is reached [m].
  double reached_distance_m = 1.5;
  /// Flying through viewpoints: when the route's next free viewpoint after the goal lies within
  /// this distance of it, the trajectory passes the goal without stopping and ends at rest at
  /// that next viewpoint (the goal stays the goal: reaching it selects the next). Each
  /// trajectory otherwise ends at rest at a viewpoint a few metres away (median 4.8 m on paper
  /// cabinlake-00) and is replaced within 2 s, so the drone flies stop-and-go at about half its
  /// speed limit (docs/bench.md, session 16) [m]; 0 = off (stop at every viewpoint).
  double pass_through_max_distance_m = 0.0;
  /// Altitude band of mission-made goals [m above z = 0]. The paper gives none; 3-8 m keeps the
  /// 10 m LiDAR on the ground and the cameras above cars and fences.
  double min_goal_altitude_m = 3.0;
  double max_goal_altitude_m = 8.0;
  /// The search ends ("nothing to explore") when the planner's route offered no viewpoint left
  /// to visit on every selecting planning tick for this long [s] (not a momentary gap between
  /// clusters). Counted in planning ticks at mission.planning_rate_hz (SearchOptions).
  double nothing_to_explore_after_s = 5.0;
  /// Frontiers and viewpoints lie within this distance of the start along x and y [m]; 0 = the
  /// whole flight volume. The authors' release searches a box of +-70 m around the start (and
  /// the paper regime's targets lie 7-61 m from it, docs/bench.md); without a box, frontier
  /// exploration of a 750 m scene leads the drone away from the start for good. Trajectories
  /// and the verified target's goal are not bound by it.
  double search_half_width_m = 0.0;
  /// Expanding search (planning::SearchRing): the tour orders only the clusters whose centroid
  /// lies within a ring around the start in x/y. Its radius starts at search_ring_start_radius_m,
  /// grows by search_ring_growth_m_s from the first exploration plan on, and, whenever no
  /// reachable cluster is left inside, jumps to the nearest one plus search_ring_step_m. 0 = no
  /// ring. Without it frontier exploration follows the frontier it started on away from the start
  /// for good (docs/bench.md, session 13), where the paper regime's targets lie 7-61 m from it;
  /// an expanding search around the last known position is search-and-rescue practice (the
  /// IAMSAR manual's expanding square search).
  double search_ring_start_radius_m = 20.0;
  double search_ring_growth_m_s = 0.05;
  double search_ring_step_m = 10.0;
  /// A method that reads values also tours the clusters beyond the ring whose value exceeds the
  /// best inside by more than the tour's rho (planning::SearchRing::admit_distinct_values): the
  /// ring holds the search only where the values do not tell the regions apart.
  bool search_ring_admits_distinct_values = false;
  /// The ring's radius by time alone, `t_since_first_plan_s` after the first plan; 0 = no ring.
  [[nodiscard]] double SearchRingRadius(double t_since_first_plan_s) const;
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, ExplorationSettings& o);

/// Where frontiers are tracked and viewpoints may lie: the scene's flight volume intersected
/// with the configured viewpoint box (`viewpoints.flight_volume_min_m/max_m`, e.g. a height band)
/// and, when search_half_width_m > 0, with the square of that half width around start_W in x/y.
/// Empty when they do not overlap.
[[nodiscard]] Aabb ExplorationVolume(const Aabb& scene_volume, const planning::ViewpointOptions& viewpoints,
                                     const Vec3d& start_W = Vec3d::Zero(), double search_half_width_m = 0.0);

}  // namespace airhunt::mission
