#pragma once
/// @file
/// The mission's phases (paper §III-B): initialise (rotate 360° in place so every camera has
/// looked around), search (explore frontiers guided by the value map), navigate (fly to the
/// viewpoint of the verified target), done. The transition function is pure: the runner gathers
/// the inputs each planning tick and acts on the returned phase and ending.

#include <optional>
#include <string>

namespace airhunt::mission {

enum class Phase { kInitialise, kSearch, kNavigate, kDone };
[[nodiscard]] const char* PhaseName(Phase phase);

/// How the mission ended, as the mission sees it (ground truth decides success later).
enum class Ending {
  kArrived,          ///< stopped at the verified target's viewpoint (or rec-task2 said "yes")
  kCollision,
  kBudgetExhausted,  ///< no query left, none in flight, no target verified
  kNothingToExplore, ///< no frontier left (or the planner gave up) and no target verified
  kTimeLimit,
  kMapFailure,       ///< a map update failed (WorldModel): the maps can no longer be trusted
};
[[nodiscard]] const char* EndingName(Ending ending);

struct PhaseInputs {
  double t_s = 0.0;
  double time_limit_s = 0.0;
  double rotated_rad = 0.0;          ///< accumulated |yaw change| since the start
  double initial_rotation_rad = 0.0; ///< rotation required to leave kInitialise
  bool collided = false;
  bool map_failed = false;           ///< a map update failed (the world model's status)
  bool target_verified = false;
  bool stop_requested = false;       ///< rec-task2: the VLM said the target is close
  bool at_goal_and_stopped = false;  ///< navigate: within reach of the goal and slower than the stop speed
  bool budget_exhausted = false;     ///< no queries left and none pending
  bool nothing_to_explore = false;
};

struct PhaseStep {
  Phase phase = Phase::kInitialise;
  std::optional<Ending> ending;  ///< set exactly when phase == kDone
};

/// One transition. Order of checks: collision, map failure, time limit, stop request; in navigate: target no
/// longer verified (rejected on arrival → search), arrival; target verified (search →
/// navigate), initialisation done, budget, nothing to explore.
[[nodiscard]] PhaseStep StepPhase(Phase current, const PhaseInputs& in);

}  // namespace airhunt::mission
