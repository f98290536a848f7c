#include "airhunt/planning/trajectory_planner.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace airhunt::planning {

std::string TrajectoryPlannerOptions::Validate() const {
  if (std::string why = search.Validate(); !why.empty()) return "search." + why;
  if (std::string why = optimizer.Validate(); !why.empty()) return "optimizer." + why;
  if (std::string why = yaw.Validate(); !why.empty()) return "yaw." + why;
  return "";
}

void VisitFields(FieldVisitor& v, TrajectoryPlannerOptions& o) {
  v.Section("search", &o.search, "A* front end");
  v.Section("optimizer", &o.optimizer, "B-spline back end");
  v.Section("yaw", &o.yaw, "yaw planning");
  v.Field("warm_start", &o.warm_start, "warm-start from the flown trajectory when the goal is unchanged");
}

const char* PlanStatusName(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOk: return "ok";
    case PlanStatus::kInvalidInput: return "invalid_input";
    case PlanStatus::kNoPath: return "no_path";
    case PlanStatus::kTrajectoryFailed: return "trajectory_failed";
  }
  return "unknown";
}

// A* leg by leg through the via points; one result with the legs' paths joined (each leg's
// first point is the previous leg's last) and their counts summed. A failed leg is the result,
// its message naming the leg.
PathSearchResult SearchPathThrough(const OccupancyQuery& occupancy, const Vec3d& start_W,
                                   const std::vector<Vec3d>& via_W, const Vec3d& goal_W,
                                   const PathSearchOptions& options, const Clock& clock) {
  if (via_W.empty()) return SearchPath(occupancy, start_W, goal_W, options, clock);
  PathSearchResult all;
  Vec3d from = start_W;
  for (std::size_t leg = 0; leg <= via_W.size(); ++leg) {
    const Vec3d& to = leg < via_W.size() ? via_W[leg] : goal_W;
    PathSearchResult r = SearchPath(occupancy, from, to, options, clock);
    all.expansions += r.expansions;
    all.search_time_s += r.search_time_s;
    all.total_time_s += r.total_time_s;
    if (!r.ok()) {
      r.message = fmt::format("leg {} of {}: {}", leg + 1, via_W.size() + 1, r.message);
      r.expansions = all.expansions;
      r.search_time_s = all.search_time_s;
      r.total_time_s = all.total_time_s;
      return r;
    }
    const std::size_t skip = all.path_W.empty() ? 0 : 1;
    all.path_W.insert(all.path_W.end(), r.path_W.begin() + static_cast<std::ptrdiff_t>(std::min(skip, r.path_W.size())),
                      r.path_W.end());
    const std::size_t raw_skip = all.raw_path_W.empty() ? 0 : 1;
    all.raw_path_W.insert(all.raw_path_W.end(),
                          r.raw_path_W.begin() + static_cast<std::ptrdiff_t>(std::min(raw_skip, r.raw_path_W.size())),
                          r.raw_path_W.end());
    all.length_m += r.length_m;
    all.status = r.status;
    from = to;
  }
  return all;
}

PlannedTrajectory PlanTrajectory(const TrajectoryRequest& request, const OccupancyQuery& occupancy,
                                 const DistanceField& field, const TrajectoryPlannerOptions& options,
                                 const Clock& clock) {
  const Stopwatch total(clock);
  PlannedTrajectory out;
  if (const std::string why = options.Validate(); !why.empty()) {
    out.message = "trajectory planner options: " + why;
    out.total_time_s = total.ElapsedSeconds();
    return out;
  }
  if (request.goal_directed && !request.via_W.empty()) {
    out.message = "a goal-directed request takes no via points";
    out.total_time_s = total.ElapsedSeconds();
    return out;
  }
  for (std::size_t i = 0; i < request.via_W.size(); ++i) {
    if (!request.via_W[i].allFinite()) {
      out.message = fmt::format("via point {} is not finite", i);
      out.total_time_s = total.ElapsedSeconds();
      return out;
    }
  }
  TrajectoryProblem problem;
  problem.start = request.start;
  problem.goal_W = request.goal_W;
  bool have = false;
  // No warm start through via points: the flown trajectory need not pass them.
  if (options.warm_start && request.via_W.empty() && request.previous != nullptr && !request.previous->empty()) {
    problem.warm_start = request.previous;
    problem.warm_start_time_s = request.previous_time_s;
    out.optimization = OptimizeTrajectory(problem, field, options.optimizer, clock);
    have = out.optimization.ok() && out.optimization.warm_started;
    problem.warm_start = nullptr;
  }
  if (!have) {
    out.search = request.goal_directed
                     ? SearchPathGoalDirected(occupancy, request.start.p_W, request.goal_W, options.search, clock)
                     : SearchPathThrough(occupancy, request.start.p_W, request.via_W, request.goal_W, options.search,
                                         clock);
    if (!out.search.ok()) {
      out.status = out.search.status == PathSearchStatus::kInvalidOptions ? PlanStatus::kInvalidInput : PlanStatus::kNoPath;
      out.message = fmt::format("front end: {}: {}", PathSearchStatusName(out.search.status), out.search.message);
      out.total_time_s = total.ElapsedSeconds();
      return out;
    }
    problem.guide_path_W = out.search.path_W;
    out.optimization = OptimizeTrajectory(problem, field, options.optimizer, clock);
    if (!out.optimization.ok()) {
      out.status = out.optimization.status == TrajectoryStatus::kInvalidInput ? PlanStatus::kInvalidInput
                                                                             : PlanStatus::kTrajectoryFailed;
      out.message = fmt::format("back end: {}: {}", TrajectoryStatusName(out.optimization.status),
                                out.optimization.message);
      out.position = out.optimization.trajectory;
      out.total_time_s = total.ElapsedSeconds();
      return out;
    }
  }
  out.position = out.optimization.trajectory;
  const YawPlanResult yaw = PlanYaw(request.start_yaw_rad, request.goal_yaw_rad, out.position, options.yaw);
  if (!yaw.ok) {
    out.status = PlanStatus::kInvalidInput;
    out.message = "yaw: " + yaw.message;
    out.total_time_s = total.ElapsedSeconds();
    return out;
  }
  out.yaw = yaw.yaw;
  out.status = PlanStatus::kOk;
  out.total_time_s = total.ElapsedSeconds();
  return out;
}

}  // namespace airhunt::planning
