#include "airhunt/mission/state_machine.hpp"

#include <gtest/gtest.h>

namespace airhunt::mission {
namespace {

PhaseInputs Base() {
  PhaseInputs in;
  in.t_s = 10.0;
  in.time_limit_s = 600.0;
  in.initial_rotation_rad = 6.28;
  in.rotated_rad = 7.0;
  return in;
}

TEST(StepPhase, InitialiseUntilRotatedFullCircle) {
  PhaseInputs in = Base();
  in.rotated_rad = 3.0;
  EXPECT_EQ(StepPhase(Phase::kInitialise, in).phase, Phase::kInitialise);
  in.rotated_rad = 6.3;
  EXPECT_EQ(StepPhase(Phase::kInitialise, in).phase, Phase::kSearch);
}

TEST(StepPhase, VerifiedTargetSwitchesToNavigate) {
  PhaseInputs in = Base();
  in.target_verified = true;
  EXPECT_EQ(StepPhase(Phase::kSearch, in).phase, Phase::kNavigate);
}

TEST(StepPhase, ArrivalEndsNavigation) {
  PhaseInputs in = Base();
  in.target_verified = true;
  EXPECT_EQ(StepPhase(Phase::kNavigate, in).phase, Phase::kNavigate);
  in.at_goal_and_stopped = true;
  const PhaseStep s = StepPhase(Phase::kNavigate, in);
  EXPECT_EQ(s.phase, Phase::kDone);
  ASSERT_TRUE(s.ending);
  EXPECT_EQ(*s.ending, Ending::kArrived);
}

TEST(StepPhase, RejectedTargetResumesTheSearch) {
  PhaseInputs in = Base();
  in.target_verified = false;  // the confirmation on arrival said "no"
  in.at_goal_and_stopped = true;
  const PhaseStep s = StepPhase(Phase::kNavigate, in);
  EXPECT_EQ(s.phase, Phase::kSearch);
  EXPECT_FALSE(s.ending);
}

TEST(StepPhase, CollisionWinsOverEverything) {
  PhaseInputs in = Base();
  in.collided = true;
  in.at_goal_and_stopped = true;
  in.t_s = 1e9;
  EXPECT_EQ(*StepPhase(Phase::kNavigate, in).ending, Ending::kCollision);
}

// A failed map update (WorldModel) is an ending, not a status dropped on the floor.
TEST(StepPhase, AMapFailureEndsAnyPhaseAfterACollision) {
  PhaseInputs in = Base();
  in.map_failed = true;
  for (const Phase p : {Phase::kInitialise, Phase::kSearch, Phase::kNavigate}) {
    const PhaseStep s = StepPhase(p, in);
    EXPECT_EQ(s.phase, Phase::kDone);
    ASSERT_TRUE(s.ending.has_value());
    EXPECT_EQ(*s.ending, Ending::kMapFailure);
  }
  in.collided = true;
  EXPECT_EQ(*StepPhase(Phase::kSearch, in).ending, Ending::kCollision);
  EXPECT_STREQ(EndingName(Ending::kMapFailure), "map_failure");
}

TEST(StepPhase, TimeLimitEndsAnyPhase) {
  PhaseInputs in = Base();
  in.t_s = 600.0;
  EXPECT_EQ(*StepPhase(Phase::kInitialise, in).ending, Ending::kTimeLimit);
  EXPECT_EQ(*StepPhase(Phase::kSearch, in).ending, Ending::kTimeLimit);
}

TEST(StepPhase, BudgetExhaustedEndsSearchButNotNavigation) {
  PhaseInputs in = Base();
  in.budget_exhausted = true;
  EXPECT_EQ(*StepPhase(Phase::kSearch, in).ending, Ending::kBudgetExhausted);
  in.target_verified = true;
  EXPECT_EQ(StepPhase(Phase::kNavigate, in).phase, Phase::kNavigate);
}

TEST(StepPhase, NothingToExploreEndsSearch) {
  PhaseInputs in = Base();
  in.nothing_to_explore = true;
  EXPECT_EQ(*StepPhase(Phase::kSearch, in).ending, Ending::kNothingToExplore);
}

TEST(StepPhase, StopRequestEndsAsArrival) {
  PhaseInputs in = Base();
  in.stop_requested = true;
  EXPECT_EQ(*StepPhase(Phase::kSearch, in).ending, Ending::kArrived);
}

TEST(StepPhase, DoneStaysDone) {
  EXPECT_EQ(StepPhase(Phase::kDone, Base()).phase, Phase::kDone);
}

}  // namespace
}  // namespace airhunt::mission
