#include "airhunt/mission/exploration.hpp"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "airhunt/map/camera.hpp"
#include "airhunt/map/frontier.hpp"
#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/map/value_map.hpp"

namespace airhunt::mission {
namespace {

// Two free boxes of voxels in unknown space (each box's skin is frontier): one near the origin
// with no value, one far with a high value.
class ExplorationTest : public ::testing::Test {
 protected:
  ExplorationTest() : occupancy_(map::OccupancyOptions{}), frontiers_(map::FrontierOptions{}),
                      values_(map::ValueMapOptions{}, occupancy_.resolution_m()) {
    std::vector<std::pair<map::VoxelKey, map::VoxelState>> states;
    auto add_box = [&](const Vec3d& c) {
      const map::VoxelKey k0 = occupancy_.geometry().KeyOf(c);
      for (int dx = -3; dx <= 3; ++dx)
        for (int dy = -3; dy <= 3; ++dy)
          for (int dz = -3; dz <= 3; ++dz) states.push_back({{k0.x + dx, k0.y + dy, k0.z + dz}, map::VoxelState::kFree});
    };
    add_box(near_);
    add_box(far_);
    occupancy_.SetStates(states);
    EXPECT_TRUE(frontiers_.Update(occupancy_).status.ok());
    map::ValueObservation obs;
    obs.X_WC = map::CameraPoseLookingAlong(Vec3d(far_.x() - 12.0, far_.y(), far_.z()), 0.0);
    obs.camera = map::PinholeCamera::FromFov(64, 43, kPi / 2, kPi / 3);
    obs.value = 0.9;
    obs.d_max_m = 30.0;
    EXPECT_TRUE(values_.Update(obs, occupancy_).status.ok());
  }
  ExplorationGoal Select(TourStrategyName s) {
    ExplorationSettings settings;
    settings.strategy = s;
    FrontierGoalSelector dut(settings);
    return dut.Select(frontiers_, values_, PoseYaw{Vec3d(0, 0, 4), 0.0});
  }
  const Vec3d near_{10.0, 0.0, 4.0};
  const Vec3d far_{44.0, 20.0, 4.0};
  map::OccupancyMap occupancy_;
  map::FrontierTracker frontiers_;
  map::ValueMap values_;
};

TEST_F(ExplorationTest, GeometricGoesToTheNearestBin) {
  const ExplorationGoal g = Select(TourStrategyName::kGeometric);
  ASSERT_TRUE(g.ok);
  EXPECT_LT((g.pose_W.p_W.head<2>() - near_.head<2>()).norm(), 4.0);
  EXPECT_EQ(g.candidate_bins, 2);
}

TEST_F(ExplorationTest, ValueGuidedStrategiesGoToTheValuableBin) {
  for (TourStrategyName s : {TourStrategyName::kSgcp, TourStrategyName::kValueGreedy, TourStrategyName::kTwoStage}) {
    const ExplorationGoal g = Select(s);
    ASSERT_TRUE(g.ok) << StrategyName(s);
    EXPECT_LT((g.pose_W.p_W.head<2>() - far_.head<2>()).norm(), 4.0) << StrategyName(s);
    EXPECT_GT(g.mean_value, 0.5) << StrategyName(s);
  }
}

TEST_F(ExplorationTest, GoalFacesItsBinAndStaysInTheAltitudeBand) {
  const ExplorationGoal g = Select(TourStrategyName::kGeometric);
  ASSERT_TRUE(g.ok);
  EXPECT_NEAR(g.pose_W.yaw_rad, 0.0, 0.2);  // near_ lies along +x from the origin
  EXPECT_GE(g.pose_W.p_W.z(), 3.0);
  EXPECT_LE(g.pose_W.p_W.z(), 8.0);
}

TEST_F(ExplorationTest, RetiredBinsAreNotChosenAgain) {
  ExplorationSettings settings;
  settings.strategy = TourStrategyName::kGeometric;
  FrontierGoalSelector dut(settings);
  const PoseYaw here{Vec3d(0, 0, 4), 0.0};
  const ExplorationGoal first = dut.Select(frontiers_, values_, here);
  ASSERT_TRUE(first.ok);
  dut.Retire(first.bin);
  const ExplorationGoal second = dut.Select(frontiers_, values_, here);
  ASSERT_TRUE(second.ok);
  EXPECT_NE(second.bin, first.bin);
  dut.Retire(second.bin);
  EXPECT_FALSE(dut.Select(frontiers_, values_, here).ok);
}

TEST(ExplorationSettings, ValidateNamesTheBadField) {
  ExplorationSettings s;
  s.bin_size_m = -1.0;
  EXPECT_NE(s.Validate().find("bin_size_m = -1"), std::string::npos);
  EXPECT_THROW(FrontierGoalSelector{s}, std::invalid_argument);
}

}  // namespace
}  // namespace airhunt::mission
