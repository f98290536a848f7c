#pragma once
/// @file
/// Where an episode's wall time went: per-update durations of the planning pathway's stages
/// (the paper's computation-time table) and total wall time per runtime component. Timing is
/// the only use of the wall clock in an episode; nothing here feeds back into a decision.

#include <map>
#include <string>
#include <vector>

#include "airhunt/core/clock.hpp"

namespace airhunt::mission {

/// Median of `values` (mean of the middle two for an even count; 0 for none).
[[nodiscard]] double Median(std::vector<double> values);

/// Adds the time between construction and destruction, read on `clock`, to `*bucket_s`.
class ScopedWallTimer {
 public:
  ScopedWallTimer(const Clock& clock, double* bucket_s) : clock_(clock), bucket_s_(bucket_s), start_s_(clock.NowSeconds()) {}
  ~ScopedWallTimer() { *bucket_s_ += clock_.NowSeconds() - start_s_; }
  ScopedWallTimer(const ScopedWallTimer&) = delete;
  ScopedWallTimer& operator=(const ScopedWallTimer&) = delete;

 private:
  const Clock& clock_;
  double* bucket_s_;
  double start_s_;
};

/// The per-update samples of one episode [ms] and the component totals [s].
struct EpisodeTimings {
  /// Runtime components whose totals are always reported (0 when unused).
  static constexpr const char* kComponents[] = {"physics", "lidar", "integration", "cameras", "reasoning", "planning"};

  std::vector<double> frontier_viewpoint_ms;  ///< clusters + viewpoints per planner update ("Front.+VP.")
  std::vector<double> frontier_detection_ms;  ///< the frontier tracker's update per LiDAR scan
  std::vector<double> global_tour_ms;
  std::vector<double> local_refinement_ms;
  std::vector<double> trajectory_ms;
  std::map<std::string, double> component_s;  ///< kComponents, each starting at 0

  EpisodeTimings();
  /// A timer adding to component `name` (created at 0 when new).
  [[nodiscard]] ScopedWallTimer Time(const Clock& clock, const std::string& name) {
    return ScopedWallTimer(clock, &component_s[name]);
  }
  /// The result's timing_ms: medians per update of each stage, `value_map_ms` (the reasoning
  /// pathway's) included, and frontier_viewpoint_per_scan (total planner-update time over the
  /// scans integrated: the updates run at the tour rate, each absorbing several scans' changes).
  [[nodiscard]] std::map<std::string, double> MediansMs(const std::vector<double>& value_map_ms) const;
};

}  // namespace airhunt::mission
