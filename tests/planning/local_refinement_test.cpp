#include "airhunt/planning/local_refinement.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "airhunt/core/rng.hpp"
#include "airhunt/planning/tour_costs.hpp"

namespace airhunt::planning {
namespace {

PoseYaw At(double x, double y, double yaw = 0.0) {
  PoseYaw p;
  p.p_W = Vec3d(x, y, 2.0);
  p.yaw_rad = yaw;
  return p;
}

TEST(RefinementOptions, ValidateQuotesBadValues) {
  EXPECT_EQ(RefinementOptions{}.Validate(), "");
  RefinementOptions o;
  o.num_clusters = 0;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("num_clusters = 0"));
}

TEST(RefineViewpoints, PicksTheCandidatesOnTheWay) {
  // Cluster 1's candidates at y = +-5, cluster 2's at y = +-5 further on, next prime at y = +5:
  // the cheapest route stays on the +y side.
  const std::vector<std::vector<PoseYaw>> layers = {{At(10, -5), At(10, 5)}, {At(20, -5), At(20, 5)}};
  const PoseYaw next = At(30, 5);
  const RefinementResult r = RefineViewpoints(At(0, 5), layers, &next, 2.0, 0.9);
  EXPECT_THAT(r.choice, ::testing::ElementsAre(1, 1));
  EXPECT_NEAR(r.cost_s, 30.0 / 2.0, 1e-9);
}

TEST(RefineViewpoints, YawTermCanDominate) {
  // Same distance, but one candidate needs a half turn: at 0.9 rad/s that is 3.5 s > 1 s of flight.
  const std::vector<std::vector<PoseYaw>> layers = {{At(2, 0, kPi), At(2, 0, 0.0)}};
  const RefinementResult r = RefineViewpoints(At(0, 0, 0.0), layers, nullptr, 2.0, 0.9);
  EXPECT_THAT(r.choice, ::testing::ElementsAre(1));
  EXPECT_NEAR(r.cost_s, 1.0, 1e-9);
}

TEST(RefineViewpoints, EqualsBruteForceOnRandomLayers) {
  Rng rng = RngStreams(3).Stream("refine");
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::vector<PoseYaw>> layers(3);
    for (auto& l : layers) {
      for (int j = 0; j < 4; ++j) l.push_back(At(rng.Uniform(-20, 20), rng.Uniform(-20, 20), rng.Uniform(-kPi, kPi)));
    }
    const PoseYaw start = At(0, 0);
    const PoseYaw next = At(rng.Uniform(-20, 20), rng.Uniform(-20, 20));
    double best = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        for (int c = 0; c < 4; ++c) {
          const double cost = StraightLineCost(start, layers[0][a], 2.0, 0.9) +
                              StraightLineCost(layers[0][a], layers[1][b], 2.0, 0.9) +
                              StraightLineCost(layers[1][b], layers[2][c], 2.0, 0.9) +
                              StraightLineCost(layers[2][c], next, 2.0, 0.9);
          best = std::min(best, cost);
        }
    const RefinementResult r = RefineViewpoints(start, layers, &next, 2.0, 0.9);
    ASSERT_EQ(r.choice.size(), 3u);
    EXPECT_NEAR(r.cost_s, best, 1e-9);
    const double chosen = StraightLineCost(start, layers[0][r.choice[0]], 2.0, 0.9) +
                          StraightLineCost(layers[0][r.choice[0]], layers[1][r.choice[1]], 2.0, 0.9) +
                          StraightLineCost(layers[1][r.choice[1]], layers[2][r.choice[2]], 2.0, 0.9) +
                          StraightLineCost(layers[2][r.choice[2]], next, 2.0, 0.9);
    EXPECT_NEAR(chosen, best, 1e-9);
  }
}

TEST(RefineViewpoints, EmptyInputGivesNoChoice) {
  EXPECT_TRUE(RefineViewpoints(At(0, 0), {}, nullptr, 2.0, 0.9).choice.empty());
  EXPECT_TRUE(RefineViewpoints(At(0, 0), {{At(1, 1)}, {}}, nullptr, 2.0, 0.9).choice.empty());
}

}  // namespace
}  // namespace airhunt::planning
