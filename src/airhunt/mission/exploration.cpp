#include "airhunt/mission/exploration.hpp"

#include <algorithm>
#include <sstream>

namespace airhunt::mission {

std::string ExplorationSettings::Validate() const {
  if (std::string w = planner.Validate(); !w.empty()) return "planner." + w;
  std::ostringstream s;
  if (!(replan_period_s > 0.0)) s << "replan_period_s = " << replan_period_s << ": must be > 0";
  else if (!(reached_distance_m > 0.0)) s << "reached_distance_m = " << reached_distance_m << ": must be > 0";
  else if (!(pass_through_max_distance_m >= 0.0 && pass_through_max_distance_m <= 1e3))
    s << "pass_through_max_distance_m = " << pass_through_max_distance_m << ": must be in [0, 1e3] (0 = off)";
  else if (!(min_goal_altitude_m > 0.0 && max_goal_altitude_m >= min_goal_altitude_m))
    s << "min/max_goal_altitude_m = " << min_goal_altitude_m << ", " << max_goal_altitude_m
      << ": need 0 < min <= max";
  else if (!(nothing_to_explore_after_s > 0.0 && nothing_to_explore_after_s < 1e9))
    s << "nothing_to_explore_after_s = " << nothing_to_explore_after_s << ": must be in (0, 1e9)";
  else if (!(search_half_width_m >= 0.0 && search_half_width_m <= 1e6))
    s << "search_half_width_m = " << search_half_width_m << ": must be in [0, 1e6] (0 = no search box)";
  else if (!(search_ring_start_radius_m >= 0.0 && search_ring_start_radius_m <= 1e6))
    s << "search_ring_start_radius_m = " << search_ring_start_radius_m << ": must be in [0, 1e6] (0 = no ring)";
  else if (!(search_ring_growth_m_s >= 0.0 && search_ring_growth_m_s <= 100.0))
    s << "search_ring_growth_m_s = " << search_ring_growth_m_s << ": must be in [0, 100]";
  else if (!(search_ring_step_m > 0.0 && search_ring_step_m <= 1e6))
    s << "search_ring_step_m = " << search_ring_step_m << ": must be in (0, 1e6]";
  return s.str();
}

double ExplorationSettings::SearchRingRadius(double t_since_first_plan_s) const {
  if (search_ring_start_radius_m <= 0.0) return 0.0;
  return search_ring_start_radius_m + search_ring_growth_m_s * std::max(0.0, t_since_first_plan_s);
}

void VisitFields(FieldVisitor& v, ExplorationSettings& o) {
  v.Section("planner", &o.planner, "SGCP exploration planner (strategy set by the method)");
  v.Field("replan_period_s", &o.replan_period_s, "re-plan the tour at least this often while searching [s]");
  v.Field("reached_distance_m", &o.reached_distance_m, "a goal this close is reached [m]");
  v.Field("pass_through_max_distance_m", &o.pass_through_max_distance_m,
          "fly through the goal without stopping when the route's next viewpoint is this close to it, ending there [m] (0 = off)");
  v.Field("min_goal_altitude_m", &o.min_goal_altitude_m, "mission-made goals: lowest altitude [m]");
  v.Field("max_goal_altitude_m", &o.max_goal_altitude_m, "mission-made goals: highest altitude [m]");
  v.Field("nothing_to_explore_after_s", &o.nothing_to_explore_after_s,
          "end the search when no viewpoint was left to visit for this long of planning ticks [s]");
  v.Field("search_half_width_m", &o.search_half_width_m,
          "frontiers and viewpoints within this distance of the start in x and y [m] (0 = no search box)");
  v.Field("search_ring_start_radius_m", &o.search_ring_start_radius_m,
          "expanding search: tour only clusters within this distance of the start in x/y at first [m] (0 = no ring)");
  v.Field("search_ring_growth_m_s", &o.search_ring_growth_m_s,
          "expanding search: the ring's radius grows this fast from the first plan on [m/s]");
  v.Field("search_ring_step_m", &o.search_ring_step_m,
          "expanding search: with no cluster left inside, the ring grows to the nearest one plus this [m]");
  v.Field("search_ring_admits_distinct_values", &o.search_ring_admits_distinct_values,
          "expanding search: methods that read values also tour clusters beyond the ring valued more than rho above all inside");
}

Aabb ExplorationVolume(const Aabb& scene_volume, const planning::ViewpointOptions& viewpoints,
                       const Vec3d& start_W, double search_half_width_m) {
  Aabb out;
  for (int i = 0; i < 3; ++i) {
    out.min[i] = std::max(scene_volume.min[i], viewpoints.flight_volume_min_m[static_cast<std::size_t>(i)]);
    out.max[i] = std::min(scene_volume.max[i], viewpoints.flight_volume_max_m[static_cast<std::size_t>(i)]);
  }
  if (search_half_width_m > 0.0) {
    for (int i = 0; i < 2; ++i) {
      out.min[i] = std::max(out.min[i], start_W[i] - search_half_width_m);
      out.max[i] = std::min(out.max[i], start_W[i] + search_half_width_m);
    }
  }
  return out;
}

}  // namespace airhunt::mission
