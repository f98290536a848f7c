#pragma once
/// @file
/// What the reasoning pathway hands the planning side besides the value map (DESIGN.md §3),
/// as plain types with nothing of the simulator in them, so the mission's behaviours
/// (method_profile, search_behaviour, arrival_confirmation) can use them without the pathway's
/// sensor types: where the confirmation of the verified target stands, which frames go to
/// Task 1, and Task-1 results as valued keyframe poses.

#include "airhunt/core/geometry.hpp"

namespace airhunt::mission {

/// Where the confirmation of the verified target stands (ReasoningPathway::RequestConfirmation).
enum class Confirmation {
  kNone,       ///< not asked for (or reset by a new verified target)
  kWaiting,    ///< waiting for a close frame that shows the object
  kInFlight,   ///< the confirmation Task 2 is out
  kConfirmed,  ///< the close view agreed (or no query was left to ask: accepted as verified)
};
[[nodiscard]] const char* ConfirmationName(Confirmation c);

/// Which frames go to Task 1.
enum class KeyframePolicy {
  kCoverage,    ///< airhunt: coverage-aware keyframes (§IV-A)
  kMostRecent,  ///< rec-task1: the most recent frames, as many as the coverage capacity
};

/// A Task-1 result: the keyframe's camera pose and the value the VLM gave it (naive-async turns
/// these into motions).
struct ValuedKeyframe {
  Iso3d X_WC = Iso3d::Identity();
  double value = 0.0;
  double t_s = 0.0;
};

}  // namespace airhunt::mission
