#include "airhunt/mission/search_behaviour.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace airhunt::mission {

std::string SearchOptions::Validate() const {
  std::ostringstream s;
  if (!(replan_period_s > 0.0)) s << "replan_period_s = " << replan_period_s << ": must be > 0";
  else if (!(reached_distance_m > 0.0)) s << "reached_distance_m = " << reached_distance_m << ": must be > 0";
  else if (!(value_change_min_interval_s >= 0.0))
    s << "value_change_min_interval_s = " << value_change_min_interval_s << ": must be >= 0";
  else if (!(goal_change_distance_m >= 0.0)) s << "goal_change_distance_m = " << goal_change_distance_m << ": must be >= 0";
  else if (!(pass_through_max_distance_m >= 0.0))
    s << "pass_through_max_distance_m = " << pass_through_max_distance_m << ": must be >= 0";
  else if (!(goal_change_yaw_rad >= 0.0)) s << "goal_change_yaw_rad = " << goal_change_yaw_rad << ": must be >= 0";
  else if (!(planning_rate_hz > 0.0 && std::isfinite(planning_rate_hz)))
    s << "planning_rate_hz = " << planning_rate_hz << ": must be > 0";
  else if (!(nothing_to_explore_after_s > 0.0 && std::isfinite(nothing_to_explore_after_s)))
    s << "nothing_to_explore_after_s = " << nothing_to_explore_after_s << ": must be > 0";
  else if (nothing_to_explore_after_s * planning_rate_hz < 0.5)
    s << "nothing_to_explore_after_s = " << nothing_to_explore_after_s << ": shorter than one planning tick (1 / "
      << planning_rate_hz << " Hz)";
  return s.str();
}

std::int64_t SearchOptions::NothingToExploreTicks() const {
  return std::max<std::int64_t>(1, std::llround(nothing_to_explore_after_s * planning_rate_hz));
}

const char* SelectionStatusName(SelectionStatus s) {
  switch (s) {
    case SelectionStatus::kNoViewpoint: return "no_viewpoint";
    case SelectionStatus::kKept: return "kept";
    case SelectionStatus::kNewGoal: return "new_goal";
  }
  return "unknown";
}

SearchBehaviour::SearchBehaviour(const SearchOptions& options) : options_(options) {
  if (const std::string why = options_.Validate(); !why.empty()) throw std::invalid_argument("SearchOptions: " + why);
}

bool SearchBehaviour::SelectionDue(double now_s, const Vec3d& drone_p_W, bool gave_up) {
  const bool reached = goal_ && (drone_p_W - goal_->p_W).norm() <= options_.reached_distance_m;
  if (reached) banned_.push_back(goal_->p_W);
  const bool periodic = now_s - last_selection_s_ >= options_.replan_period_s;
  const bool values_new = value_changed_ && now_s - last_selection_s_ >= options_.value_change_min_interval_s;
  const bool due = !goal_ || reached || periodic || values_new || gave_up;
  if (due && gave_up && goal_) banned_.push_back(goal_->p_W);
  return due;
}

SelectionStatus SearchBehaviour::Select(double now_s, std::span<const planning::Viewpoint> route) {
  last_selection_s_ = now_s;
  value_changed_ = false;
  const auto is_banned = [&](const planning::Viewpoint& vp) {
    return std::any_of(banned_.begin(), banned_.end(), [&](const Vec3d& b) {
      return (b - vp.pose_W.p_W).norm() <= options_.reached_distance_m;
    });
  };
  const auto free = std::find_if_not(route.begin(), route.end(), is_banned);
  onward_.reset();
  if (free == route.end()) {
    ++failed_selections_;
    goal_.reset();
    return SelectionStatus::kNoViewpoint;
  }
  const planning::Viewpoint* next = &*free;
  if (options_.pass_through_max_distance_m > 0.0) {
    const auto after = std::find_if_not(std::next(free), route.end(), is_banned);
    if (after != route.end() &&
        (after->pose_W.p_W - next->pose_W.p_W).norm() <= options_.pass_through_max_distance_m) {
      onward_ = after->pose_W;
    }
  }
  failed_selections_ = 0;
  const bool changed = !goal_ || (goal_->p_W - next->pose_W.p_W).norm() > options_.goal_change_distance_m ||
                       AngleDistance(goal_->yaw_rad, next->pose_W.yaw_rad) > options_.goal_change_yaw_rad;
  if (!changed) return SelectionStatus::kKept;
  goal_ = next->pose_W;
  return SelectionStatus::kNewGoal;
}

void SearchBehaviour::OnGoalUnreachable() {
  if (goal_) banned_.push_back(goal_->p_W);
  goal_.reset();
  onward_.reset();
}

void SearchBehaviour::OnPassedThrough() {
  if (goal_) banned_.push_back(goal_->p_W);
  goal_.reset();
  onward_.reset();
}

void SearchBehaviour::Resume() {
  goal_.reset();
  onward_.reset();
  last_selection_s_ = -1e9;
}

std::string NaiveAsyncOptions::Validate() const {
  std::ostringstream s;
  if (!(step_m > 0.0)) s << "step_m = " << step_m << ": must be > 0";
  else if (!(volume_margin_m >= 0.0)) s << "volume_margin_m = " << volume_margin_m << ": must be >= 0";
  else if (!(min_altitude_m <= max_altitude_m))
    s << "min/max_altitude_m = " << min_altitude_m << ", " << max_altitude_m << ": need min <= max";
  return s.str();
}

NaiveAsyncSearch::NaiveAsyncSearch(const NaiveAsyncOptions& options, const Aabb& volume_W)
    : options_(options), volume_W_(volume_W) {
  if (const std::string why = options_.Validate(); !why.empty()) throw std::invalid_argument("NaiveAsyncOptions: " + why);
  if (volume_W_.IsEmpty()) throw std::invalid_argument("NaiveAsyncSearch: empty exploration volume");
}

bool NaiveAsyncSearch::Update(std::span<const ValuedKeyframe> fresh) {
  if (fresh.empty()) return false;
  const auto best = std::max_element(fresh.begin(), fresh.end(), [](const auto& a, const auto& b) { return a.value < b.value; });
  Vec3d forward = best->X_WC.linear().col(2);
  forward.z() = 0.0;
  if (forward.norm() <= 1e-6) return false;
  forward.normalize();
  const Vec3d from = best->X_WC.translation();
  Vec3d p = from + forward * options_.step_m;
  const double m = options_.volume_margin_m;
  p.x() = std::clamp(p.x(), volume_W_.min.x() + m, volume_W_.max.x() - m);
  p.y() = std::clamp(p.y(), volume_W_.min.y() + m, volume_W_.max.y() - m);
  p.z() = std::clamp(from.z(), options_.min_altitude_m, options_.max_altitude_m);
  goal_ = PoseYaw{p, std::atan2(forward.y(), forward.x())};
  return true;
}

}  // namespace airhunt::mission
