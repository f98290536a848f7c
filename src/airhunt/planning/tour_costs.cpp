#include "airhunt/planning/tour_costs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "airhunt/planning/map_adapters.hpp"

namespace airhunt::planning {

std::string CostOptions::Validate() const {
  if (!(v_max_m_s > 0.0) || !std::isfinite(v_max_m_s)) return fmt::format("v_max_m_s = {}: must be finite and > 0", v_max_m_s);
  if (!(omega_max_rad_s > 0.0) || !std::isfinite(omega_max_rad_s)) {
    return fmt::format("omega_max_rad_s = {}: must be finite and > 0", omega_max_rad_s);
  }
  if (!(drone_radius_m >= 0.0) || !std::isfinite(drone_radius_m)) {
    return fmt::format("drone_radius_m = {}: must be finite and >= 0", drone_radius_m);
  }
  if (!(cache_reuse_distance_m >= 0.0) || !std::isfinite(cache_reuse_distance_m)) {
    return fmt::format("cache_reuse_distance_m = {}: must be finite and >= 0", cache_reuse_distance_m);
  }
  if (!(cache_reuse_yaw_rad >= 0.0) || !std::isfinite(cache_reuse_yaw_rad)) {
    return fmt::format("cache_reuse_yaw_rad = {}: must be finite and >= 0", cache_reuse_yaw_rad);
  }
  if (!(direction_change_s_per_rad >= 0.0) || !std::isfinite(direction_change_s_per_rad)) {
    return fmt::format("direction_change_s_per_rad = {}: must be finite and >= 0", direction_change_s_per_rad);
  }
  if (!(astar_max_distance_m >= 0.0) || !std::isfinite(astar_max_distance_m)) {
    return fmt::format("astar_max_distance_m = {}: must be finite and >= 0", astar_max_distance_m);
  }
  if (!(detour_factor >= 1.0) || !std::isfinite(detour_factor)) {
    return fmt::format("detour_factor = {}: must be finite and >= 1", detour_factor);
  }
  if (const std::string why = path_search.Validate(); !why.empty()) return "path_search." + why;
  return "";
}

void VisitFields(FieldVisitor& v, CostOptions& o) {
  // Unit suffixes are spelled _m_s, _rad_s across the config (issue 22).
  v.Retire("v_max_mps", "renamed: use v_max_m_s");
  v.Retire("omega_max_radps", "renamed: use omega_max_rad_s");
  v.Field("v_max_m_s", &o.v_max_m_s, "v_max of the travel-time cost [m/s]");
  v.Field("omega_max_rad_s", &o.omega_max_rad_s, "omega_max of the travel-time cost [rad/s]");
  v.Field("drone_radius_m", &o.drone_radius_m, "inflation radius of segment checks and A* [m]");
  v.Field("astar_max_distance_m", &o.astar_max_distance_m, "pairs farther apart use the straight distance unchecked [m]");
  v.Field("cache_reuse_distance_m", &o.cache_reuse_distance_m,
          "a regenerated prime viewpoint that moved less than this keeps its cached costs [m]");
  v.Field("cache_reuse_yaw_rad", &o.cache_reuse_yaw_rad, "... and turned less than this [rad]");
  v.Field("detour_factor", &o.detour_factor, "length estimate of blocked pairs without an A* path (x straight)");
  v.Field("direction_change_s_per_rad", &o.direction_change_s_per_rad,
          "from the current pose: added cost per radian between the velocity and the direction to a viewpoint, x speed / v_max [s/rad]");
  v.Section("path_search", &o.path_search, "A* settings");
}

double DirectionChangeCost(const Vec3d& a_W, const Vec3d& velocity_W, const Vec3d& b_W, const CostOptions& options) {
  const double speed = velocity_W.norm();
  const Vec3d dir = b_W - a_W;
  const double distance = dir.norm();
  if (options.direction_change_s_per_rad <= 0.0 || speed < 1e-3 || distance < 1e-6) return 0.0;
  const double cos_angle = std::clamp(velocity_W.dot(dir) / (speed * distance), -1.0, 1.0);
  return options.direction_change_s_per_rad * std::acos(cos_angle) * std::min(1.0, speed / options.v_max_m_s);
}

PathCost CostFromCurrent(const map::OccupancyMap& occupancy, const PoseYaw& current_W, const Vec3d& velocity_W,
                         const PoseYaw& b, const CostOptions& options, const Clock* clock) {
  PathCost out = ViewpointCost(occupancy, current_W, b, options, clock);
  out.time_s += DirectionChangeCost(current_W.p_W, velocity_W, b.p_W, options);
  return out;
}

double StraightLineCost(const PoseYaw& a, const PoseYaw& b, double v_max_m_s, double omega_max_rad_s) {
  return std::max((a.p_W - b.p_W).norm() / v_max_m_s, AngleDistance(a.yaw_rad, b.yaw_rad) / omega_max_rad_s);
}

PathCost ViewpointCost(const map::OccupancyMap& occupancy, const PoseYaw& a, const PoseYaw& b,
                       const CostOptions& options, const Clock* clock) {
  PathCost out;
  const double straight_m = (a.p_W - b.p_W).norm();
  out.length_m = straight_m;
  if (straight_m > options.astar_max_distance_m) {
    out.estimated = true;
  } else if (occupancy.IsSegmentSafe(a.p_W, b.p_W, options.drone_radius_m, /*unknown_is_unsafe=*/false)) {
    out.straight = true;
  } else {
    Aabb box;
    box.Extend(a.p_W);
    box.Extend(b.p_W);
    const Vec3d margin = Vec3d::Constant(options.path_search.search_margin_m + options.path_search.resolution_m);
    box = Aabb(box.min - margin, box.max + margin);
    const OccupancyMapView view(occupancy, options.drone_radius_m, box);
    SimClock still;
    const PathSearchResult r = SearchPath(view, a.p_W, b.p_W, options.path_search, clock != nullptr ? *clock : still);
    if (r.ok()) {
      out.astar = true;
      out.length_m = r.length_m;
    } else {
      out.estimated = true;
      out.length_m = straight_m * options.detour_factor;
    }
  }
  out.time_s = std::max(out.length_m / options.v_max_m_s, AngleDistance(a.yaw_rad, b.yaw_rad) / options.omega_max_rad_s);
  return out;
}

PathCost TourCostCache::Get(std::uint64_t id_a, std::uint64_t version_a, const PoseYaw& pose_a, std::uint64_t id_b,
                            std::uint64_t version_b, const PoseYaw& pose_b, const map::OccupancyMap& occupancy,
                            const CostOptions& options, const Clock* clock, int* computed) {
  // Symmetric: store under (smaller id, larger id).
  const PoseYaw* pa = &pose_a;
  const PoseYaw* pb = &pose_b;
  if (id_a > id_b) {
    std::swap(id_a, id_b);
    std::swap(version_a, version_b);
    std::swap(pa, pb);
  }
  auto [it, inserted] = entries_.try_emplace({id_a, id_b});
  Entry& e = it->second;
  if (inserted) {
    partners_[id_a].push_back(id_b);
    partners_[id_b].push_back(id_a);
  }
  const auto close = [&](const PoseYaw& cached, const PoseYaw& now) {
    return (cached.p_W - now.p_W).norm() <= options.cache_reuse_distance_m &&
           AngleDistance(cached.yaw_rad, now.yaw_rad) <= options.cache_reuse_yaw_rad;
  };
  if (inserted || ((e.version_a != version_a || e.version_b != version_b) &&
                   !(close(e.pose_a, *pa) && close(e.pose_b, *pb)))) {
    e.pose_a = *pa;
    e.pose_b = *pb;
    e.cost = ViewpointCost(occupancy, *pa, *pb, options, clock);
    if (computed != nullptr) ++*computed;
  }
  e.version_a = version_a;
  e.version_b = version_b;
  return e.cost;
}

void TourCostCache::Prune(const std::vector<std::uint64_t>& live_ids) {
  for (auto it = partners_.begin(); it != partners_.end();) {
    if (std::binary_search(live_ids.begin(), live_ids.end(), it->first)) {
      ++it;
      continue;
    }
    for (std::uint64_t other : it->second) entries_.erase({std::min(it->first, other), std::max(it->first, other)});
    it = partners_.erase(it);
  }
}

}  // namespace airhunt::planning
