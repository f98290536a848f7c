#include "airhunt/sim/metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "airhunt/sim/episode.hpp"

namespace airhunt::sim {
namespace {

constexpr std::array<const char*, kFailureReasonCount> kNames = {"success", "collision", "max_steps",
                                                                 "wrong_object", "timeout"};

}  // namespace

const char* FailureReasonName(FailureReason reason) { return kNames.at(static_cast<std::size_t>(reason)); }

std::optional<FailureReason> FailureReasonFromName(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (name == kNames[i]) return static_cast<FailureReason>(i);
  }
  return std::nullopt;
}

std::string MetricsOptions::Validate() const {
  if (!(success_radius_m > 0.0)) return FieldError("success_radius_m", success_radius_m, "must be > 0");
  if (!(osr_sample_step_m > 0.0)) return FieldError("osr_sample_step_m", osr_sample_step_m, "must be > 0");
  return "";
}

void VisitFields(FieldVisitor& v, MetricsOptions& o) {
  v.Field("success_radius_m", &o.success_radius_m, "SR/OSR distance threshold to the target's box [m]");
  v.Field("osr_sample_step_m", &o.osr_sample_step_m, "sampling step along trajectory segments for OSR [m]");
}

double PathLength(const std::vector<Vec3d>& points_W) {
  double length = 0.0;
  for (std::size_t i = 1; i < points_W.size(); ++i) length += (points_W[i] - points_W[i - 1]).norm();
  return length;
}

Result<EpisodeMetrics> ComputeMetrics(const MetricsInput& in, const world::SceneObject& target,
                                      const MetricsOptions& o) {
  if (const std::string why = o.Validate(); !why.empty()) return InvalidArgument("metrics options: " + why);
  if (in.trajectory_W.empty()) return InvalidArgument("metrics: the trajectory is empty (need at least the start)");
  if (!(std::isfinite(in.shortest_path_m) && in.shortest_path_m >= 0.0)) {
    return InvalidArgument(fmt::format("metrics: shortest_path_m = {} must be finite and >= 0", in.shortest_path_m));
  }
  if (!(std::isfinite(in.flight_time_s) && in.flight_time_s >= 0.0)) {
    return InvalidArgument(fmt::format("metrics: flight_time_s = {} must be finite and >= 0", in.flight_time_s));
  }
  EpisodeMetrics m;
  m.path_length_m = PathLength(in.trajectory_W);
  m.shortest_path_m = in.shortest_path_m;
  m.ft_s = in.flight_time_s;
  m.dtg_m = DistanceToObject(in.trajectory_W.back(), target);

  double closest = DistanceToObject(in.trajectory_W.front(), target);
  for (std::size_t i = 1; i < in.trajectory_W.size(); ++i) {
    const Vec3d& a = in.trajectory_W[i - 1];
    const Vec3d& b = in.trajectory_W[i];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / o.osr_sample_step_m)));
    for (int k = 1; k <= steps; ++k) {
      closest = std::min(closest, DistanceToObject(a + (b - a) * (static_cast<double>(k) / steps), target));
    }
  }
  m.min_distance_m = closest;
  m.oracle_success = closest <= o.success_radius_m;

  switch (in.termination) {
    case Termination::kCollision: m.failure = FailureReason::kCollision; break;
    case Termination::kQueryBudget: m.failure = FailureReason::kMaxSteps; break;
    case Termination::kTimeLimit: m.failure = FailureReason::kTimeout; break;
    case Termination::kStopped:
      m.failure = m.dtg_m <= o.success_radius_m ? FailureReason::kSuccess : FailureReason::kWrongObject;
      break;
  }
  m.success = m.failure == FailureReason::kSuccess;
  // SPL = S · l / max(p, l); a start already inside the goal region (l = p = 0) scores 1.
  const double denominator = std::max(m.path_length_m, m.shortest_path_m);
  m.spl = !m.success ? 0.0 : (denominator > 0.0 ? m.shortest_path_m / denominator : 1.0);
  return m;
}

}  // namespace airhunt::sim
