#pragma once
/// @file
/// The benchmark's methods (DESIGN.md §7) and what each changes in the mission, as one table: a
/// method is its profile, and the mission asks the profile, never the method's name. A new
/// baseline is one row here (and its name in DESIGN.md), not a dozen `method ==` checks.

#include <span>
#include <string_view>
#include <vector>

#include "airhunt/core/status.hpp"
#include "airhunt/mission/pathway_outputs.hpp"
#include "airhunt/planning/tour_strategies.hpp"

namespace airhunt::mission {

/// The methods of the benchmark (DESIGN.md §7 names them).
enum class Method {
  kAirHunt,        ///< "airhunt": asynchronous dual pathway, SGCP tour
  kRecTask1,       ///< "rec-task1": most recent frames instead of coverage keyframes for Task 1
  kRecTask2,       ///< "rec-task2": raw frames asking "target visible within the success distance?"
  kValueGreedy,    ///< "value-greedy": tour = highest-value cluster first
  kScalarization,  ///< "scalarization": tour by value / cost
  kTwoStage,       ///< "two-stage": value threshold, then shortest tour
  kGeometric,      ///< "geometric": shortest tour, values ignored
  kSequential,     ///< "sequential": stop-and-infer, hover while any query is in flight
  kNaiveAsync,     ///< "naive-async": VLM answers become motions, executed late (stale frames)
};

/// Where the search goes next.
enum class SearchMode {
  kTour,        ///< the exploration planner's route (SearchBehaviour)
  kNaiveAsync,  ///< each Task-1 answer is a move along the best keyframe's view (NaiveAsyncSearch)
};

/// What a method changes. Every field is a rule of the mission that differs between methods.
struct MethodProfile {
  Method method = Method::kAirHunt;
  const char* name = "";
  /// The exploration planner's tour strategy (the config has no key for it).
  planning::TourStrategy tour_strategy = planning::TourStrategy::kSgcp;
  /// Which frames go to Task 1.
  KeyframePolicy task1_keyframes = KeyframePolicy::kCoverage;
  /// Raw frames go to Task 2 every mission.rec_task2_period_s (front camera only) instead of the
  /// cameras' frames going through the keyframe sets.
  bool task2_on_raw_frames = false;
  /// A Task-2 "found" (or a verification) ends the episode where the drone is: it never flies to
  /// the verified object.
  bool stops_on_found = false;
  /// A verified object is navigated to (state machine: search → navigate).
  bool navigates_to_verified = true;
  /// Confirmation on arrival (and the clear-view rejection) may run; false forces it off whatever
  /// mission.confirm_on_arrival says.
  bool may_confirm_on_arrival = true;
  /// Stop-and-infer: the drone hovers while any VLM query is in flight, its trajectory paused.
  bool hovers_while_vlm_pending = false;
  SearchMode search = SearchMode::kTour;
};

/// Every method's profile, in the order of the enum (one row each).
[[nodiscard]] std::span<const MethodProfile> MethodProfiles();
/// The profile of `method` (every enumerator has one).
[[nodiscard]] const MethodProfile& ProfileOf(Method method);
/// Whether the confirmation on arrival runs: configured on, and allowed by the method.
[[nodiscard]] bool ConfirmsOnArrival(const MethodProfile& profile, bool configured);

[[nodiscard]] const char* MethodName(Method method);
/// kInvalidArgument naming the bad name and listing the valid ones.
[[nodiscard]] Result<Method> ParseMethod(std::string_view name);
/// Every method, in the order above.
[[nodiscard]] const std::vector<Method>& AllMethods();

}  // namespace airhunt::mission
