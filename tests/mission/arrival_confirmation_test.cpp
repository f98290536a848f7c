#include "airhunt/mission/arrival_confirmation.hpp"

#include <gtest/gtest.h>

namespace airhunt::mission {
namespace {

const Vec3d kObject(0.0, 0.0, 0.5);

// The drone stopped at a final goal 3 m from the object, level with it (in the cameras' view).
ArrivalInputs AtFinalGoal(double now_s) {
  ArrivalInputs in;
  in.now_s = now_s;
  in.drone_p_W = Vec3d(3.0, 0.0, 1.5);
  in.stopped = true;
  in.trajectory_finished = true;
  in.goal_W = in.drone_p_W;
  in.goal_is_final = true;
  in.object_id = 7;
  in.object_W = kObject;
  return in;
}

ArrivalOptions NoConfirmation() {
  ArrivalOptions o;
  o.confirm = false;
  return o;
}

TEST(ArrivalConfirmation, StoppedAtAFinalGoalHasArrived) {
  ArrivalConfirmation dut(NoConfirmation());
  EXPECT_TRUE(dut.Update(AtFinalGoal(1.0)).arrived);
}

TEST(ArrivalConfirmation, NotArrivedWhileMovingOrWhileTheTrajectoryRunsFarFromTheGoal) {
  ArrivalConfirmation dut(NoConfirmation());
  ArrivalInputs moving = AtFinalGoal(1.0);
  moving.stopped = false;
  EXPECT_FALSE(dut.Update(moving).arrived);
  // Stopped 6 m from the goal with the trajectory still running (a pause, not an arrival)
  // and outside the radius of the object.
  ArrivalInputs paused = AtFinalGoal(1.0);
  paused.drone_p_W = Vec3d(9.0, 0.0, 1.5);
  paused.trajectory_finished = false;
  EXPECT_FALSE(dut.Update(paused).arrived);
}

// The replan monitor keeps re-planning short holds at the goal, so a trajectory is almost always
// running there: stopped at the goal counts as done (measured: waiting for a trajectory to run
// out held the drone at the goal for the rest of the episode).
TEST(ArrivalConfirmation, StoppedAtTheGoalCountsAsDoneWhileATrajectoryRuns) {
  ArrivalConfirmation dut(NoConfirmation());
  ArrivalInputs in = AtFinalGoal(1.0);
  in.trajectory_finished = false;
  EXPECT_TRUE(dut.Update(in).arrived);
}

// Confirmation on arrival: an arrival with the object in view asks for the confirmation and
// does not end the mission until the pathway has confirmed it.
TEST(ArrivalConfirmation, AnArrivalAsksForTheConfirmationAndWaitsForIt) {
  ArrivalConfirmation dut({});
  ArrivalStep s = dut.Update(AtFinalGoal(1.0));
  EXPECT_TRUE(s.request_confirmation);
  EXPECT_FALSE(s.arrived);
  ArrivalInputs waiting = AtFinalGoal(1.1);
  waiting.confirmation = Confirmation::kWaiting;
  s = dut.Update(waiting);
  EXPECT_FALSE(s.request_confirmation);  // asked once
  EXPECT_FALSE(s.arrived);
  ArrivalInputs confirmed = AtFinalGoal(2.0);
  confirmed.confirmation = Confirmation::kConfirmed;
  EXPECT_TRUE(dut.Update(confirmed).arrived);
}

// Right above the object (inside the radius, but below the level cameras' view) the drone waits
// confirm_view_timeout_s for a goal beside it before asking anyway.
TEST(ArrivalConfirmation, AboveTheObjectItWaitsTheViewTimeoutBeforeAsking) {
  ArrivalOptions o;
  o.confirm_view_timeout_s = 6.0;
  ArrivalConfirmation dut(o);
  const auto above = [](double t) {
    ArrivalInputs in = AtFinalGoal(t);
    in.drone_p_W = Vec3d(0.5, 0.0, 4.0);
    in.goal_W = Vec3d(0.5, 0.0, 4.0);
    in.goal_is_final = false;  // a waypoint toward it, inside the radius
    return in;
  };
  EXPECT_FALSE(dut.Update(above(10.0)).request_confirmation);
  EXPECT_FALSE(dut.Update(above(15.9)).request_confirmation);
  EXPECT_TRUE(dut.Update(above(16.0)).request_confirmation);
}

// Seeking a confirmation viewpoint is bounded per verified object: after
// confirm_view_max_time_s without a request the view is given up (once), and a newly verified
// object starts its own clock.
TEST(ArrivalConfirmation, TheViewpointSearchIsGivenUpAfterItsMaxTimePerObject) {
  ArrivalOptions o;
  o.confirm_view_max_time_s = 30.0;
  ArrivalConfirmation dut(o);
  const auto flying = [](double t, std::int64_t id) {
    ArrivalInputs in = AtFinalGoal(t);
    in.stopped = false;
    in.goal_is_final = false;
    in.goal_is_view = true;
    in.object_id = id;
    return in;
  };
  EXPECT_TRUE(dut.Viewing(Confirmation::kNone));
  EXPECT_FALSE(dut.Update(flying(0.0, 7)).view_given_up);
  EXPECT_FALSE(dut.Update(flying(30.0, 7)).view_given_up);
  EXPECT_TRUE(dut.Update(flying(30.1, 7)).view_given_up);
  EXPECT_FALSE(dut.Viewing(Confirmation::kNone));
  EXPECT_TRUE(dut.NeedsConfirmation(Confirmation::kNone));
  EXPECT_FALSE(dut.Update(flying(31.0, 7)).view_given_up);  // reported once
  EXPECT_FALSE(dut.Update(flying(40.0, 8)).view_given_up);  // another object: a fresh clock
  EXPECT_TRUE(dut.Viewing(Confirmation::kNone));
}

TEST(ArrivalConfirmation, StoppedAtTheViewpointAsksForTheConfirmation) {
  ArrivalConfirmation dut({});
  ArrivalInputs in = AtFinalGoal(1.0);
  in.drone_p_W = Vec3d(7.0, 0.0, 2.5);  // outside the radius
  in.goal_W = in.drone_p_W;
  in.goal_is_final = false;
  in.goal_is_view = true;
  const ArrivalStep s = dut.Update(in);
  EXPECT_TRUE(s.request_confirmation);
  EXPECT_FALSE(s.arrived);
}

TEST(ArrivalOptions, ValidateNamesTheBadField) {
  ArrivalOptions o;
  o.confirm_view_timeout_s = -1.0;
  EXPECT_NE(o.Validate().find("confirm_view_timeout_s = -1"), std::string::npos) << o.Validate();
  EXPECT_THROW(ArrivalConfirmation{o}, std::invalid_argument);
}

}  // namespace
}  // namespace airhunt::mission
