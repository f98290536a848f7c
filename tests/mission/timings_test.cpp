#include "airhunt/mission/timings.hpp"

#include <gtest/gtest.h>

namespace airhunt::mission {
namespace {

TEST(Median, OddEvenAndEmpty) {
  EXPECT_EQ(Median({}), 0.0);
  EXPECT_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(Median({4.0, 1.0, 3.0, 2.0}), 2.5);
}

TEST(ScopedWallTimer, AddsTheElapsedTimeOfItsClockToTheBucket) {
  SimClock clock(10.0);
  EpisodeTimings dut;
  {
    const ScopedWallTimer timer = dut.Time(clock, "planning");
    clock.Advance(0.25);
  }
  {
    const ScopedWallTimer timer = dut.Time(clock, "planning");
    clock.Advance(0.5);
  }
  EXPECT_DOUBLE_EQ(dut.component_s.at("planning"), 0.75);
  EXPECT_EQ(dut.component_s.at("physics"), 0.0);  // every component is reported, used or not
}

// frontier_viewpoint_per_scan compares with a per-map-update budget: the planner-update total
// over the scans integrated, not the median of the (tour-rate) updates.
TEST(EpisodeTimings, MediansPerUpdateAndFrontierViewpointPerScan) {
  EpisodeTimings dut;
  dut.frontier_viewpoint_ms = {10.0, 30.0};
  dut.frontier_detection_ms = {1.0, 1.0, 1.0, 1.0};
  dut.trajectory_ms = {5.0, 7.0, 100.0};
  const std::map<std::string, double> m = dut.MediansMs({2.0});
  EXPECT_EQ(m.at("frontier_viewpoint"), 20.0);
  EXPECT_EQ(m.at("frontier_viewpoint_per_scan"), 10.0);
  EXPECT_EQ(m.at("frontier_detection"), 1.0);
  EXPECT_EQ(m.at("trajectory"), 7.0);
  EXPECT_EQ(m.at("value_map"), 2.0);
  EXPECT_EQ(m.at("global_tour"), 0.0);
  EXPECT_EQ(m.at("local_refinement"), 0.0);
}

}  // namespace
}  // namespace airhunt::mission
