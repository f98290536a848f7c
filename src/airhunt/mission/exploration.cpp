#include "airhunt/mission/exploration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <map>
#include <sstream>

namespace airhunt::mission {

const char* StrategyName(TourStrategyName s) {
  switch (s) {
    case TourStrategyName::kSgcp: return "sgcp";
    case TourStrategyName::kValueGreedy: return "value-greedy";
    case TourStrategyName::kScalarization: return "scalarization";
    case TourStrategyName::kTwoStage: return "two-stage";
    case TourStrategyName::kGeometric: return "geometric";
  }
  return "unknown";
}

std::string ExplorationSettings::Validate() const {
  std::ostringstream s;
  if (!(bin_size_m > 0.0)) s << "bin_size_m = " << bin_size_m << ": must be > 0";
  else if (min_bin_frontiers < 1) s << "min_bin_frontiers = " << min_bin_frontiers << ": must be >= 1";
  else if (!(min_goal_altitude_m > 0.0 && max_goal_altitude_m >= min_goal_altitude_m))
    s << "min/max_goal_altitude_m = " << min_goal_altitude_m << ", " << max_goal_altitude_m
      << ": need 0 < min <= max";
  else if (!(value_floor >= 0.0)) s << "value_floor = " << value_floor << ": must be >= 0";
  else if (!(value_exponent >= 0.0)) s << "value_exponent = " << value_exponent << ": must be >= 0";
  else if (!(time_offset_s > 0.0)) s << "time_offset_s = " << time_offset_s << ": must be > 0";
  else if (!(v_max_mps > 0.0)) s << "v_max_mps = " << v_max_mps << ": must be > 0";
  else if (!(reached_distance_m > 0.0)) s << "reached_distance_m = " << reached_distance_m << ": must be > 0";
  return s.str();
}

void VisitFields(FieldVisitor& v, ExplorationSettings& o) {
  v.Enum("strategy", &o.strategy,
         {{"sgcp", TourStrategyName::kSgcp},
          {"value-greedy", TourStrategyName::kValueGreedy},
          {"scalarization", TourStrategyName::kScalarization},
          {"two-stage", TourStrategyName::kTwoStage},
          {"geometric", TourStrategyName::kGeometric}},
         "tour strategy (the episode's method overrides it)");
  v.Field("bin_size_m", &o.bin_size_m, "horizontal frontier bin edge [m]");
  v.Field("min_bin_frontiers", &o.min_bin_frontiers, "bins with fewer frontier voxels are ignored");
  v.Field("min_goal_altitude_m", &o.min_goal_altitude_m, "goal altitude band, low end [m]");
  v.Field("max_goal_altitude_m", &o.max_goal_altitude_m, "goal altitude band, high end [m]");
  v.Field("value_floor", &o.value_floor, "added to a bin's mean value in the score");
  v.Field("value_exponent", &o.value_exponent, "exponent of the value term in the score");
  v.Field("time_offset_s", &o.time_offset_s, "added to the travel time in the score [s]");
  v.Field("v_max_mps", &o.v_max_mps, "speed for travel-time estimates [m/s]");
  v.Field("two_stage_value_threshold", &o.two_stage_value_threshold, "two-stage: value threshold");
  v.Field("reached_distance_m", &o.reached_distance_m, "a goal this close is reached [m]");
}

FrontierGoalSelector::FrontierGoalSelector(const ExplorationSettings& settings) : settings_(settings) {
  if (const std::string why = settings.Validate(); !why.empty()) {
    throw std::invalid_argument("ExplorationSettings: " + why);
  }
}

ExplorationGoal FrontierGoalSelector::Select(const map::FrontierTracker& frontiers, const map::ValueMap& values,
                                             const PoseYaw& current_W) const {
  struct Bin {
    Vec3d sum = Vec3d::Zero();
    double value_sum = 0.0;
    int n = 0;
  };
  std::map<std::pair<int, int>, Bin> bins;
  const map::VoxelGeometry& g = values.geometry();
  for (const map::VoxelKey& k : frontiers.Frontiers()) {
    const Vec3d p = g.Center(k);
    const std::pair<int, int> b{static_cast<int>(std::floor(p.x() / settings_.bin_size_m)),
                                static_cast<int>(std::floor(p.y() / settings_.bin_size_m))};
    Bin& bin = bins[b];
    bin.sum += p;
    bin.value_sum += values.At(k).value;
    ++bin.n;
  }
  ExplorationGoal best;
  double best_score = -1.0;
  bool best_above = false;
  for (const auto& [key, bin] : bins) {
    if (bin.n < settings_.min_bin_frontiers || retired_.count(key) > 0) continue;
    ++best.candidate_bins;
    const Vec3d c = bin.sum / bin.n;
    const double mean_value = bin.value_sum / bin.n;
    const double dist = (c.head<2>() - current_W.p_W.head<2>()).norm();
    const double travel_s = dist / settings_.v_max_mps + settings_.time_offset_s;
    const double size_term = std::sqrt(static_cast<double>(bin.n));
    const double value_term = std::pow(settings_.value_floor + mean_value, settings_.value_exponent);
    double score = 0.0;
    bool above = true;
    switch (settings_.strategy) {
      case TourStrategyName::kSgcp: score = size_term * value_term / travel_s; break;
      case TourStrategyName::kScalarization: score = (settings_.value_floor + mean_value) / travel_s; break;
      case TourStrategyName::kValueGreedy: score = mean_value + 1e-6 * size_term / travel_s; break;
      case TourStrategyName::kGeometric: score = 1.0 / travel_s; break;
      case TourStrategyName::kTwoStage:
        above = mean_value >= settings_.two_stage_value_threshold;
        score = 1.0 / travel_s;
        break;
    }
    // two-stage: any bin above the threshold beats every bin below it.
    if ((above && !best_above) || (above == best_above && score > best_score)) {
      best_score = score;
      best_above = above;
      best.ok = true;
      best.bin = key;
      best.mean_value = mean_value;
      best.frontiers = bin.n;
      const double z = std::clamp(c.z(), settings_.min_goal_altitude_m, settings_.max_goal_altitude_m);
      best.pose_W.p_W = Vec3d(c.x(), c.y(), z);
      const Vec2d d = c.head<2>() - current_W.p_W.head<2>();
      best.pose_W.yaw_rad = d.norm() > 1e-6 ? std::atan2(d.y(), d.x()) : current_W.yaw_rad;
    }
  }
  return best;
}

}  // namespace airhunt::mission
