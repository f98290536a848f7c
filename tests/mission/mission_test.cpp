// The mission core on its own: no simulator, a scripted VLM and detector, hand-made scans and
// vehicle states (what a ROS node feeds it).
#include "airhunt/mission/mission.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "airhunt/core/clock.hpp"

namespace airhunt::mission {
namespace {

using ::testing::HasSubstr;

// Task 0 names "tent"; everything else is answered "nothing here", one second after sending.
class QuietVlm final : public reasoning::VlmBackend {
 public:
  [[nodiscard]] std::string Name() const override { return "quiet"; }
  [[nodiscard]] bool IsBlocking() const override { return false; }
  reasoning::BackendReply Answer(const reasoning::VlmRequest& request, double send_time_s, std::stop_token) override {
    ++requests;
    reasoning::BackendReply r;
    r.usage.attempts = 1;
    r.receive_time_s = send_time_s + 1.0;
    if (std::holds_alternative<reasoning::Task0Request>(request)) r.raw_text = R"({"categories": ["tent"]})";
    else r.raw_text = R"({"found": false})";
    return r;
  }
  int requests = 0;
};

class NoDetections final : public perception::Detector {
 public:
  Result<std::vector<perception::Detection>> Detect(const perception::CameraFrame&, std::span<const std::string>) override {
    ++calls;
    return std::vector<perception::Detection>{};
  }
  int calls = 0;
};

class MissionTest : public ::testing::Test {
 protected:
  MissionSetup Setup() const {
    MissionSetup s;
    s.instruction = "the tent on the beach";
    s.start_W = {Vec3d(0, 0, 3), 0.0};
    s.flight_volume_W = Aabb{Vec3d(-50, -50, 0), Vec3d(50, 50, 20)};
    return s;
  }
  Result<std::unique_ptr<Mission>> Make(const MissionSetup& setup) {
    return Mission::Create(config_, setup, std::make_unique<QuietVlm>(), &detector_, clock_, wall_, &events_);
  }
  MissionCoreConfig config_;
  NoDetections detector_;
  SimClock clock_;
  SimClock wall_;
  EventSink events_{[this](const EpisodeEvent& e) { kinds_.push_back(e.kind); }, nullptr};
  std::vector<std::string> kinds_;
};

TEST_F(MissionTest, RejectsASetupWithoutFlightVolume) {
  MissionSetup s = Setup();
  s.flight_volume_W = Aabb{};
  Result<std::unique_ptr<Mission>> dut = Make(s);
  ASSERT_FALSE(dut.ok());
  EXPECT_THAT(dut.status().message(), HasSubstr("flight_volume_W"));
}

// Issue 22: the vehicle's radius and limits (MissionSetup) are the one source of every planner's
// and of the trajectory search's occupancy view; the config has no keys for them.
TEST_F(MissionTest, TheVehiclesRadiusAndLimitsReachEveryPlannerAndTheOccupancyView) {
  MissionSetup s = Setup();
  s.drone_radius_m = 0.45;
  s.v_max_m_s = 2.5;
  s.a_max_m_s2 = 1.25;
  s.omega_max_rad_s = 0.7;
  s.method = Method::kGeometric;
  config_.mission.max_vlm_queries = 12;
  Result<std::unique_ptr<Mission>> made = Make(s);
  ASSERT_TRUE(made.ok()) << made.status().ToString();
  const Mission& dut = **made;
  // The exploration planner: viewpoint safety and the tour's travel-time costs.
  EXPECT_EQ(dut.planner_options().viewpoints.drone_radius_m, 0.45);
  EXPECT_EQ(dut.planner_options().costs.drone_radius_m, 0.45);
  EXPECT_EQ(dut.planner_options().costs.v_max_m_s, 2.5);
  EXPECT_EQ(dut.planner_options().costs.omega_max_rad_s, 0.7);
  // The trajectory search's view of the occupancy map, inflated by the radius.
  EXPECT_EQ(dut.occupancy_view().drone_radius_m(), 0.45);
  // The trajectory planner (optimiser, yaw) and the replan policy's braking.
  EXPECT_EQ(dut.config().trajectory.optimizer.max_velocity_m_s, 2.5);
  EXPECT_EQ(dut.config().trajectory.optimizer.max_acceleration_m_s2, 1.25);
  EXPECT_EQ(dut.config().trajectory.yaw.max_yaw_rate_rad_s, 0.7);
  EXPECT_EQ(dut.config().replan.max_acceleration_m_s2, 1.25);
  // What the method and the mission section decide.
  EXPECT_EQ(dut.planner_options().strategy, planning::TourStrategy::kGeometric);
  EXPECT_EQ(dut.dispatcher().queries_remaining(), 12);
}

TEST_F(MissionTest, RejectsAVehicleWithoutLimits) {
  MissionSetup s = Setup();
  s.v_max_m_s = 0.0;
  Result<std::unique_ptr<Mission>> dut = Make(s);
  ASSERT_FALSE(dut.ok());
  EXPECT_EQ(dut.status().message(), "mission setup: v_max_m_s = 0: must be > 0");
}

TEST_F(MissionTest, TurnsInPlaceUntilTheInitialRotationThenSearches) {
  Result<std::unique_ptr<Mission>> made = Make(Setup());
  ASSERT_TRUE(made.ok()) << made.status().ToString();
  Mission& dut = **made;
  EXPECT_EQ(dut.Tick(0.0).kind, MissionCommand::Kind::kHold);
  // Initialisation: the setpoint holds the start position and leads the yaw.
  const FlightSetpoint s = dut.Setpoint(0.01, 0.01);
  EXPECT_NEAR((s.p_W - Vec3d(0, 0, 3)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.yaw_rad, 1.0, 1e-12);
  // Turn a full circle in 0.1 rad steps as odometry reports it.
  double yaw = 0.0;
  for (int i = 1; i <= 64; ++i) {
    yaw += 0.1;
    dut.OnVehicleState({0.01 * i, Vec3d(0, 0, 3), Vec3d::Zero(), Vec3d::Zero(), WrapAngle(yaw)});
  }
  dut.Tick(0.7);
  EXPECT_EQ(dut.phase(), Phase::kSearch);
  EXPECT_NE(std::find(kinds_.begin(), kinds_.end(), "state"), kinds_.end());
}

TEST_F(MissionTest, WithAnInitialClimbItClimbsStraightUpFirstThenTurns) {
  config_.mission.initial_climb_to_m = 9.0;
  Result<std::unique_ptr<Mission>> made = Make(Setup());  // starts at (0, 0, 3), yaw 0
  ASSERT_TRUE(made.ok()) << made.status().ToString();
  Mission& dut = **made;
  dut.Tick(0.0);
  // Below the altitude: straight up, yaw held.
  FlightSetpoint s = dut.Setpoint(0.01, 0.01);
  EXPECT_NEAR((s.p_W - Vec3d(0, 0, 9)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.yaw_rad, 0.0, 1e-12);
  dut.OnVehicleState({1.0, Vec3d(0, 0, 6), Vec3d(0, 0, 1), Vec3d::Zero(), 0.0});
  EXPECT_NEAR(dut.Setpoint(1.0, 0.01).yaw_rad, 0.0, 1e-12);
  // There: the turn, still at that altitude; the rotation counts only from here.
  dut.OnVehicleState({3.0, Vec3d(0, 0, 8.8), Vec3d::Zero(), Vec3d::Zero(), 0.0});
  s = dut.Setpoint(3.0, 0.01);
  EXPECT_NEAR(s.p_W.z(), 9.0, 1e-12);
  EXPECT_NEAR(s.yaw_rad, 1.0, 1e-12);
  dut.Tick(3.0);
  EXPECT_EQ(dut.phase(), Phase::kInitialise);
  // Off (the default) it turns where it starts: TurnsInPlaceUntilTheInitialRotationThenSearches.
  config_.mission.initial_climb_to_m = -1.0;
  EXPECT_THAT(config_.mission.Validate(), HasSubstr("initial_climb_to_m = -1"));
}

TEST_F(MissionTest, AReportedCollisionEndsTheMission) {
  Result<std::unique_ptr<Mission>> made = Make(Setup());
  ASSERT_TRUE(made.ok()) << made.status().ToString();
  Mission& dut = **made;
  dut.Tick(0.0);
  dut.ReportCollision();
  const MissionCommand c = dut.Tick(0.1);
  EXPECT_EQ(c.kind, MissionCommand::Kind::kDone);
  ASSERT_TRUE(c.ending.has_value());
  EXPECT_EQ(*c.ending, Ending::kCollision);
}

TEST_F(MissionTest, ScansBuildTheMapAndFramesReachTheDetectorAfterTaskZero) {
  Result<std::unique_ptr<Mission>> made = Make(Setup());
  ASSERT_TRUE(made.ok()) << made.status().ToString();
  Mission& dut = **made;
  dut.Tick(0.0);  // Task 0 goes out
  map::Scan scan;
  scan.origin_W = Vec3f(0, 0, 3);
  for (int i = 0; i < 50; ++i) scan.points_W.emplace_back(5.0f, -2.5f + 0.1f * i, 3.0f);
  dut.OnScan(0.1, scan);
  EXPECT_EQ(dut.occupancy().State(Vec3d(5.0, 0.0, 3.0)), map::VoxelState::kOccupied);
  EXPECT_EQ(dut.occupancy().State(Vec3d(2.5, 0.0, 3.0)), map::VoxelState::kFree);
  ASSERT_TRUE(dut.NextAnswerTime().has_value());
  dut.PollAnswers(*dut.NextAnswerTime());
  EXPECT_EQ(dut.categories(), std::vector<std::string>{"tent"});
  perception::CameraFrame f;
  f.camera = "front";
  f.t_s = 1.5;
  f.intrinsics = map::PinholeCamera::FromFov(8, 6, 0.5 * M_PI, M_PI / 3.0);
  f.depth_m.assign(48, 4.0f);
  f.rgb.assign(48 * 3, 100);
  f.X_WC = Iso3d::Identity();
  const std::vector<perception::CameraFrame> frames{f};
  dut.OnCameraFrames(1.5, frames);
  EXPECT_EQ(detector_.calls, 1);
}

}  // namespace
}  // namespace airhunt::mission
