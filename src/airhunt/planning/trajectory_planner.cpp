#include "airhunt/planning/trajectory_planner.hpp"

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
  TrajectoryProblem problem;
  problem.start = request.start;
  problem.goal_W = request.goal_W;
  bool have = false;
  if (options.warm_start && request.previous != nullptr && !request.previous->empty()) {
    problem.warm_start = request.previous;
    problem.warm_start_time_s = request.previous_time_s;
    out.optimization = OptimizeTrajectory(problem, field, options.optimizer, clock);
    have = out.optimization.ok() && out.optimization.warm_started;
    problem.warm_start = nullptr;
  }
  if (!have) {
    out.search = request.goal_directed
                     ? SearchPathGoalDirected(occupancy, request.start.p_W, request.goal_W, options.search, clock)
                     : SearchPath(occupancy, request.start.p_W, request.goal_W, options.search, clock);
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
