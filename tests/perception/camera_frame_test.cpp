#include "airhunt/perception/camera_frame.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_frames.hpp"

namespace airhunt::perception {
namespace {

using ::testing::HasSubstr;

TEST(CameraFrameTest, UnprojectsThroughThePixelCentre) {
  // 2x2 image, f = 1, principal point (1, 1): pixel (0, 0) has its centre at (0.5, 0.5), i.e. the
  // ray (-0.5, -0.5, 1) in C. Looking along +x from (0, 0, 10): C's x is -y in W, C's y is -z.
  CameraFrame dut = testing::FlatFrame(2, 2, 4.0f, Vec3d(0, 0, 10), 0.0, 1.0);
  const std::optional<Vec3d> p = dut.Unproject(0, 0);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x(), 4.0, 1e-12);
  EXPECT_NEAR(p->y(), 2.0, 1e-12);
  EXPECT_NEAR(p->z(), 12.0, 1e-12);
}

TEST(CameraFrameTest, UnprojectGivesNothingForSkyOrOutsideTheImage) {
  CameraFrame dut = testing::FlatFrame(4, 3, 5.0f);
  dut.depth_m[dut.Index(1, 1)] = 0.0f;
  EXPECT_FALSE(dut.Unproject(1, 1).has_value());
  EXPECT_FALSE(dut.Unproject(4, 0).has_value());
  EXPECT_FALSE(dut.Unproject(0, -1).has_value());
  EXPECT_TRUE(dut.Unproject(3, 2).has_value());
}

TEST(CameraFrameTest, ValidateQuotesTheSizesThatDisagree) {
  CameraFrame dut = testing::FlatFrame(4, 3, 5.0f);
  EXPECT_EQ(dut.Validate(), "");
  dut.depth_m.pop_back();
  EXPECT_THAT(dut.Validate(), HasSubstr("depth_m has 11 values"));
  dut = testing::FlatFrame(4, 3, 5.0f);
  dut.labels = FrameLabels{std::vector<std::uint32_t>(12, 0), std::vector<std::uint32_t>(5, 0)};
  EXPECT_THAT(dut.Validate(), HasSubstr("labels.instance_ids has 5 values, expected 12"));
  dut = testing::FlatFrame(4, 3, 5.0f);
  dut.rgb.resize(7);
  EXPECT_THAT(dut.Validate(), HasSubstr("rgb has 7 bytes"));
}

TEST(CameraFrameTest, VlmImageCarriesPixelsAndLabels) {
  CameraFrame frame = testing::FlatFrame(4, 3, 5.0f);
  frame.labels = FrameLabels{std::vector<std::uint32_t>(12, 5), std::vector<std::uint32_t>(12, 9)};
  const reasoning::Image image = ToVlmImage(frame);
  EXPECT_EQ(image.Validate(), "");
  EXPECT_EQ(image.width, 4);
  EXPECT_EQ(image.height, 3);
  EXPECT_EQ(image.rgb, frame.rgb);
  ASSERT_TRUE(image.labels.has_value());
  EXPECT_EQ(image.labels->class_ids, frame.labels->class_ids);
  EXPECT_EQ(image.labels->instance_ids, frame.labels->instance_ids);
}

TEST(CameraFrameTest, VlmImageOfAFrameWithoutRgbIsGrey) {
  CameraFrame frame = testing::FlatFrame(4, 3, 5.0f);
  frame.rgb.clear();
  const reasoning::Image image = ToVlmImage(frame);
  EXPECT_EQ(image.Validate(), "");
  EXPECT_EQ(image.rgb, std::vector<std::uint8_t>(36, 128));
  EXPECT_FALSE(image.labels.has_value());
}

}  // namespace
}  // namespace airhunt::perception
