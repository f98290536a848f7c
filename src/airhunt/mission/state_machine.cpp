#include "airhunt/mission/state_machine.hpp"

namespace airhunt::mission {

const char* PhaseName(Phase phase) {
  switch (phase) {
    case Phase::kInitialise: return "initialise";
    case Phase::kSearch: return "search";
    case Phase::kNavigate: return "navigate";
    case Phase::kDone: return "done";
  }
  return "unknown";
}

const char* EndingName(Ending ending) {
  switch (ending) {
    case Ending::kArrived: return "arrived";
    case Ending::kCollision: return "collision";
    case Ending::kBudgetExhausted: return "budget_exhausted";
    case Ending::kNothingToExplore: return "nothing_to_explore";
    case Ending::kTimeLimit: return "time_limit";
    case Ending::kMapFailure: return "map_failure";
  }
  return "unknown";
}

PhaseStep StepPhase(Phase current, const PhaseInputs& in) {
  auto done = [](Ending e) { return PhaseStep{Phase::kDone, e}; };
  if (current == Phase::kDone) return {Phase::kDone, std::nullopt};
  if (in.collided) return done(Ending::kCollision);
  if (in.map_failed) return done(Ending::kMapFailure);
  if (in.t_s >= in.time_limit_s) return done(Ending::kTimeLimit);
  if (in.stop_requested) return done(Ending::kArrived);
  if (current == Phase::kNavigate) {
    if (!in.target_verified) return {Phase::kSearch, std::nullopt};  // the close view rejected it
    if (in.at_goal_and_stopped) return done(Ending::kArrived);
    return {Phase::kNavigate, std::nullopt};
  }
  if (in.target_verified) return {Phase::kNavigate, std::nullopt};
  if (current == Phase::kInitialise) {
    if (in.rotated_rad < in.initial_rotation_rad) return {Phase::kInitialise, std::nullopt};
    current = Phase::kSearch;
  }
  if (in.budget_exhausted) return done(Ending::kBudgetExhausted);
  if (in.nothing_to_explore) return done(Ending::kNothingToExplore);
  return {current, std::nullopt};
}

}  // namespace airhunt::mission
