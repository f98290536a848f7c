#include "airhunt/mission/navigation_goal.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace airhunt::mission {

std::string NavigationGoalOptions::Validate() const {
  std::ostringstream s;
  if (!(success_radius_m > 0.0)) s << "success_radius_m = " << success_radius_m << ": must be > 0";
  else if (!(goal_standoff_m >= 0.0 && goal_standoff_m < success_radius_m))
    s << "goal_standoff_m = " << goal_standoff_m << ": must be in [0, success_radius_m)";
  else if (!(approach_min_altitude_m > 0.0)) s << "approach_min_altitude_m = " << approach_min_altitude_m << ": must be > 0";
  else if (!(min_goal_altitude_m > 0.0 && max_goal_altitude_m >= min_goal_altitude_m))
    s << "min/max_goal_altitude_m = " << min_goal_altitude_m << ", " << max_goal_altitude_m << ": need 0 < min <= max";
  else if (!(roof_clearance_m >= 0.0)) s << "roof_clearance_m = " << roof_clearance_m << ": must be >= 0";
  else if (!(camera_vfov_deg > 0.0 && camera_vfov_deg < 180.0))
    s << "camera_vfov_deg = " << camera_vfov_deg << ": must be in (0, 180)";
  else if (!(view_fov_fraction > 0.0 && view_fov_fraction <= 1.0))
    s << "view_fov_fraction = " << view_fov_fraction << ": must be in (0, 1]";
  else if (!(confirm_view_distance_m > 0.0)) s << "confirm_view_distance_m = " << confirm_view_distance_m << ": must be > 0";
  else if (!(nav_lookahead_m > 0.0)) s << "nav_lookahead_m = " << nav_lookahead_m << ": must be > 0";
  else if (!(banned_radius_m >= 0.0)) s << "banned_radius_m = " << banned_radius_m << ": must be >= 0";
  else if (!(goal_change_distance_m >= 0.0)) s << "goal_change_distance_m = " << goal_change_distance_m << ": must be >= 0";
  else if (std::string w = search.Validate(); !w.empty()) s << "search." << w;
  return s.str();
}

const char* NavigationGoalKindName(NavigationGoalKind k) {
  switch (k) {
    case NavigationGoalKind::kView: return "view";
    case NavigationGoalKind::kFinal: return "final";
    case NavigationGoalKind::kWaypoint: return "waypoint";
  }
  return "unknown";
}

NavigationGoal SelectNavigationGoal(const Vec3d& obj, const Vec3d& drone_p_W, double drone_yaw_rad, bool want_view,
                                    const planning::OccupancyQuery& map, std::span<const Vec3d> banned,
                                    const NavigationGoalOptions& options, const Clock& clock) {
  const auto usable = [&](const Vec3d& p) {
    // Known and free: an unobserved cell may be inside a roof or a tree.
    if (!map.IsKnown(p) || !map.IsFree(p)) return false;
    return std::none_of(banned.begin(), banned.end(), [&](const Vec3d& b) { return (b - p).norm() < options.banned_radius_m; });
  };
  const double lo = std::min(options.min_goal_altitude_m, options.approach_min_altitude_m);
  // Objects on roofs sit above the usual goal band: the band is raised to reach them from above.
  const double hi = std::max(options.max_goal_altitude_m, obj.z() + options.roof_clearance_m);
  const double reach = options.success_radius_m - 0.5;
  const double half_vfov_rad = 0.5 * options.camera_vfov_deg * M_PI / 180.0;
  const double in_view_rad = options.view_fov_fraction * half_vfov_rad;
  std::optional<Vec3d> best;
  double best_cost = 0.0;
  if (want_view) {
    // Before the confirmation: a free viewpoint from which the level cameras see the object,
    // up to confirm_view_distance_m away (it may lie outside the success radius: the drone
    // flies in after the close view agreed); the nearest to the drone.
    const double view_max = options.confirm_view_distance_m;
    for (const double dz : {1.0, 2.0, 0.0, 3.0}) {
      const double z = std::clamp(obj.z() + dz, lo, hi);
      for (const double d : {3.0, 4.0, 5.0, 6.0, 7.0}) {
        if (std::hypot(d, z - obj.z()) > view_max) continue;
        if (std::atan2(std::abs(z - obj.z()), d) > in_view_rad) continue;
        for (int k = 0; k < 16; ++k) {
          const double a = 2.0 * M_PI * k / 16.0;
          const Vec3d p(obj.x() + d * std::cos(a), obj.y() + d * std::sin(a), z);
          if (!usable(p)) continue;
          const double cost = (p - drone_p_W).norm();
          if (!best || cost < best_cost) {
            best = p;
            best_cost = cost;
          }
        }
      }
    }
    if (best) {
      const Vec2d look = obj.head<2>() - best->head<2>();
      return {PoseYaw{*best, std::atan2(look.y(), look.x())}, NavigationGoalKind::kView};
    }
  }
  for (const double dz : {2.0, 1.0, 3.0, 0.0, 4.0}) {
    const double z = std::clamp(obj.z() + dz, lo, hi);
    for (const double d : {options.goal_standoff_m, 2.0, 3.0, 1.5, 3.5, 1.0, 4.0}) {
      if (std::hypot(d, z - obj.z()) > reach) continue;
      for (int k = 0; k < 16; ++k) {
        const double a = 2.0 * M_PI * k / 16.0;
        const Vec3d p(obj.x() + d * std::cos(a), obj.y() + d * std::sin(a), z);
        if (!usable(p)) continue;
        // The cameras look level (±vfov/2): a goal from which the object's centre is in view
        // lets the confirmation's close frame show it; others only when no such goal is free.
        const bool in_view = std::atan2(std::abs(z - obj.z()), d) <= in_view_rad;
        const double cost = (p - drone_p_W).norm() + (in_view ? 0.0 : 1000.0);
        if (!best || cost < best_cost) {
          best = p;
          best_cost = cost;
        }
      }
    }
  }
  const NavigationGoalKind kind = best ? NavigationGoalKind::kFinal : NavigationGoalKind::kWaypoint;
  if (!best) {
    // No free goal beside the object is known yet: a waypoint toward it along an optimistic
    // path (unknown space counted free, as the trajectory planner does), the farthest
    // known-free point of it within nav_lookahead_m, else the path's point at that distance.
    // A straight line toward the object stopped at the first wall: a target verified 51 m
    // away behind a building was never reached (paper suite, downtown-12).
    const Vec3d aim(obj.x(), obj.y(), std::clamp(obj.z() + 2.0, lo, hi));
    const Vec3d from = drone_p_W;
    best = from;
    planning::PathSearchOptions search = options.search;
    search.unknown_policy = planning::UnknownSpacePolicy::kFree;
    search.time_budget_s = 0.0;  // bounded by max_expansions: deterministic
    const planning::PathSearchResult path = planning::SearchPath(map, from, aim, search, clock);
    std::vector<Vec3d> line = path.ok() ? path.path_W : std::vector<Vec3d>{from, aim};
    const double lookahead = options.nav_lookahead_m;
    std::optional<Vec3d> known_best, ahead;
    double travelled = 0.0;
    bool blocked = false;
    for (std::size_t i = 1; i < line.size() && !ahead && !blocked; ++i) {
      const double segment = (line[i] - line[i - 1]).norm();
      for (double u = 0.5; u <= segment + 1e-9; u += 0.5) {
        const Vec3d p = line[i - 1] + (line[i] - line[i - 1]) * (std::min(u, segment) / std::max(segment, 1e-9));
        const double at = travelled + std::min(u, segment);
        if (map.IsKnown(p) && !map.IsFree(p)) {  // known blocked
          blocked = true;
          break;
        }
        if (at >= 1.0 && usable(p)) known_best = p;
        if (at >= lookahead) {
          ahead = p;
          break;
        }
      }
      travelled += segment;
    }
    if (known_best && (known_best->head<2>() - from.head<2>()).norm() >= 2.0) {
      best = known_best;
    } else if (ahead) {
      best = ahead;
    } else if (known_best) {
      best = known_best;
    }
  }
  const Vec2d look = obj.head<2>() - best->head<2>();
  const double yaw = look.norm() > 1e-3 ? std::atan2(look.y(), look.x()) : drone_yaw_rad;
  return {PoseYaw{*best, yaw}, kind};
}

NavigationBehaviour::NavigationBehaviour(const NavigationGoalOptions& options) : options_(options) {
  if (const std::string why = options_.Validate(); !why.empty()) {
    throw std::invalid_argument("NavigationGoalOptions: " + why);
  }
}

NavigationStep NavigationBehaviour::Update(const Vec3d& object_W, const Vec3d& drone_p_W, double drone_yaw_rad,
                                           bool viewing, bool gave_up, const planning::OccupancyQuery& map,
                                           const Clock& clock) {
  if (gave_up) {
    // The goal could not be reached: try another candidate (this one is not picked again).
    if (goal_) banned_.push_back(goal_->p_W);
    goal_.reset();
  }
  // A confirmation viewpoint serves until the confirmation is done; a final goal inside the
  // radius serves unless a viewpoint is still wanted (one may become known on the way).
  const double goal_to_object = goal_ ? (goal_->p_W - object_W).norm() : 0.0;
  const bool current_ok = goal_ && map.IsFree(goal_->p_W) &&
                          (is_view_ ? viewing && goal_to_object <= options_.confirm_view_distance_m + 0.5
                                    : is_final_ && !viewing && goal_to_object <= options_.success_radius_m - 0.5);
  NavigationStep out;
  if (!current_ok) {
    const NavigationGoal candidate =
        SelectNavigationGoal(object_W, drone_p_W, drone_yaw_rad, viewing, map, banned_, options_, clock);
    // The kind is the candidate's even when the goal is kept (the candidate is about the goal).
    is_view_ = candidate.kind == NavigationGoalKind::kView;
    is_final_ = candidate.kind == NavigationGoalKind::kFinal;
    if (!goal_ || (goal_->p_W - candidate.pose_W.p_W).norm() > options_.goal_change_distance_m) {
      goal_ = candidate.pose_W;
      out.goal_changed = true;
    }
  }
  out.goal_W = *goal_;
  return out;
}

void NavigationBehaviour::Reset() {
  goal_.reset();
  is_view_ = false;
  banned_.clear();
}

}  // namespace airhunt::mission
