#pragma once
/// @file
/// The planning pathway's choice of where to go next while searching.
///
/// INTERIM: the SGCP exploration planner (planning::ExplorationPlanner, feature/sgcp) is not in
/// this branch yet. Until it lands, goals come from this small frontier-bin selector: frontier
/// voxels are binned on a horizontal grid, each bin scored by its size, its mean semantic value
/// and the travel time to it, and the best bin's centroid becomes the next viewpoint (yaw facing
/// the bin). The tour strategies differ only in that score here (see FrontierGoalSelector).

#include <cstdint>
#include <set>
#include <string>
#include <utility>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/map/frontier.hpp"
#include "airhunt/map/value_map.hpp"

namespace airhunt::mission {

/// The tour strategies by name (paper §VI ablations).
enum class TourStrategyName { kSgcp, kValueGreedy, kScalarization, kTwoStage, kGeometric };
[[nodiscard]] const char* StrategyName(TourStrategyName s);

struct ExplorationSettings {
  /// Strategy; the episode's method overrides it (airhunt → sgcp, value-greedy → value-greedy...).
  TourStrategyName strategy = TourStrategyName::kSgcp;
  /// Horizontal bin edge [m]. 8 m: about the LiDAR range, so a bin is explored from one visit.
  double bin_size_m = 8.0;
  /// Bins with fewer frontier voxels are ignored (speckle from single missed rays).
  int min_bin_frontiers = 8;
  /// Goal altitude band [m] above z = 0. The paper gives none; 3-8 m keeps the 10 m LiDAR on
  /// the ground and the cameras above cars and fences.
  double min_goal_altitude_m = 3.0;
  double max_goal_altitude_m = 8.0;
  /// Score = size^0.5 * (value_floor + value)^value_exponent / (travel time + time_offset_s).
  double value_floor = 0.05;
  double value_exponent = 2.0;
  double time_offset_s = 5.0;
  double v_max_mps = 2.0;  ///< travel-time estimate
  /// two-stage: bins below this value are visited only when none is above.
  double two_stage_value_threshold = 0.4;
  /// A goal closer than this is considered reached (its bin is then retired).
  double reached_distance_m = 2.0;
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, ExplorationSettings& o);

/// A chosen goal.
struct ExplorationGoal {
  bool ok = false;  ///< false: no frontier bin left
  PoseYaw pose_W;
  std::pair<int, int> bin{0, 0};
  double mean_value = 0.0;
  int frontiers = 0;
  int candidate_bins = 0;
};

/// Chooses the next frontier goal. Keeps the set of retired bins (reached or unreachable).
class FrontierGoalSelector {
 public:
  explicit FrontierGoalSelector(const ExplorationSettings& settings);
  /// Best bin by the strategy's score from `current_W`.
  [[nodiscard]] ExplorationGoal Select(const map::FrontierTracker& frontiers, const map::ValueMap& values,
                                       const PoseYaw& current_W) const;
  /// The bin will not be chosen again (reached without clearing it, or planning to it failed).
  void Retire(const std::pair<int, int>& bin) { retired_.insert(bin); }
  [[nodiscard]] std::size_t retired() const { return retired_.size(); }

 private:
  ExplorationSettings settings_;
  std::set<std::pair<int, int>> retired_;
};

}  // namespace airhunt::mission
