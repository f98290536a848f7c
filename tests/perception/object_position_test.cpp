#include "airhunt/perception/object_position.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "airhunt/core/options.hpp"
#include "test_frames.hpp"

namespace airhunt::perception {
namespace {

using ::testing::HasSubstr;

TEST(ObjectPositionTest, CentredBlockGivesTheCentrePixelsPoint) {
  const CameraFrame frame = testing::FlatFrame(5, 5, 12.0f);
  const Detection d = testing::MakeDetection(frame, "tent", testing::Block(frame, 1, 1, 4, 4), 0.9);
  const Result<ObjectPosition> dut = EstimateObjectPosition(d, frame, ObjectPositionOptions{});
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  // Looking along +x from (0, 0, 10): the centre pixel's ray is the optical axis.
  EXPECT_NEAR(dut->p_W.x(), 12.0, 1e-9);
  EXPECT_NEAR(dut->p_W.y(), 0.0, 1e-9);
  EXPECT_NEAR(dut->p_W.z(), 10.0, 1e-9);
  EXPECT_EQ(dut->points_used, 9);
  EXPECT_NEAR(dut->range_m, 12.0, 1e-9);
  // Median distance of the 3x3 points (pixel pitch 12/100 m) from the centre: edge neighbours.
  EXPECT_NEAR(dut->spread_m, 0.12, 1e-9);
}

TEST(ObjectPositionTest, BackgroundLeakingIntoTheMaskDoesNotMoveTheMedian) {
  CameraFrame frame = testing::FlatFrame(5, 5, 12.0f);
  frame.depth_m[frame.Index(0, 0)] = 60.0f;
  frame.depth_m[frame.Index(4, 4)] = 60.0f;
  std::vector<std::uint32_t> mask = testing::Block(frame, 1, 1, 4, 4);
  mask.push_back(static_cast<std::uint32_t>(frame.Index(0, 0)));
  mask.push_back(static_cast<std::uint32_t>(frame.Index(4, 4)));
  const Detection d = testing::MakeDetection(frame, "tent", mask, 0.9);
  const Result<ObjectPosition> dut = EstimateObjectPosition(d, frame, ObjectPositionOptions{});
  ASSERT_TRUE(dut.ok());
  EXPECT_NEAR(dut->p_W.x(), 12.0, 1e-9);
  EXPECT_NEAR(dut->p_W.y(), 0.0, 0.15);
  EXPECT_NEAR(dut->p_W.z(), 10.0, 0.15);
  EXPECT_EQ(dut->points_used, 11);
}

TEST(ObjectPositionTest, PixelsBeyondMaxDepthOrSkyAreIgnored) {
  CameraFrame frame = testing::FlatFrame(5, 5, 12.0f);
  frame.depth_m[frame.Index(1, 1)] = 0.0f;    // sky
  frame.depth_m[frame.Index(2, 1)] = 500.0f;  // too far
  const Detection d = testing::MakeDetection(frame, "tent", testing::Block(frame, 1, 1, 4, 4), 0.9);
  const Result<ObjectPosition> dut = EstimateObjectPosition(d, frame, ObjectPositionOptions{});
  ASSERT_TRUE(dut.ok());
  EXPECT_EQ(dut->points_used, 7);
}

TEST(ObjectPositionTest, TooFewPointsIsNotFound) {
  CameraFrame frame = testing::FlatFrame(5, 5, 0.0f);
  frame.depth_m[frame.Index(2, 2)] = 10.0f;
  const Detection d = testing::MakeDetection(frame, "tent", testing::Block(frame, 1, 1, 4, 4), 0.9);
  const Result<ObjectPosition> dut = EstimateObjectPosition(d, frame, ObjectPositionOptions{});
  ASSERT_FALSE(dut.ok());
  EXPECT_EQ(dut.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(dut.status().message(), HasSubstr("1 mask pixels with depth, need 3"));
}

TEST(ObjectPositionTest, MaskOutsideTheFrameIsInvalid) {
  const CameraFrame frame = testing::FlatFrame(5, 5, 12.0f);
  const Detection d = testing::MakeDetection(frame, "tent", {3, 25}, 0.9);
  const Result<ObjectPosition> dut = EstimateObjectPosition(d, frame, ObjectPositionOptions{});
  ASSERT_FALSE(dut.ok());
  EXPECT_EQ(dut.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(dut.status().message(), HasSubstr("mask pixel index 25 is outside the 5x5 frame"));
}

TEST(ObjectPositionTest, OptionsValidateAndLoadFromYaml) {
  ObjectPositionOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.min_points = 0;
  EXPECT_THAT(o.Validate(), HasSubstr("min_points = 0"));
  ObjectPositionOptions loaded;
  ASSERT_TRUE(LoadOptionsFromYaml("min_points: 7\nmax_depth_m: 40\n", "test.yaml", &loaded).ok());
  EXPECT_EQ(loaded.min_points, 7);
  EXPECT_EQ(loaded.max_depth_m, 40.0);
  EXPECT_FALSE(LoadOptionsFromYaml("min_pointz: 7\n", "test.yaml", &loaded).ok());
}

}  // namespace
}  // namespace airhunt::perception
