#include "airhunt/perception/detection.hpp"

#include <gtest/gtest.h>

namespace airhunt::perception {
namespace {

TEST(BoxOfMaskTest, TightBoxWithExclusiveUpperCorner) {
  // Width 10: index 23 is (3, 2), index 47 is (7, 4), index 35 is (5, 3).
  const std::vector<std::uint32_t> mask{23, 35, 47};
  const PixelBox box = BoxOfMask(mask, 10);
  EXPECT_EQ(box.x_min, 3.0);
  EXPECT_EQ(box.y_min, 2.0);
  EXPECT_EQ(box.x_max, 8.0);
  EXPECT_EQ(box.y_max, 5.0);
}

TEST(BoxOfMaskTest, SinglePixelIsAOnePixelBox) {
  const std::vector<std::uint32_t> mask{0};
  const PixelBox box = BoxOfMask(mask, 4);
  EXPECT_EQ(box.x_min, 0.0);
  EXPECT_EQ(box.x_max, 1.0);
  EXPECT_EQ(box.y_min, 0.0);
  EXPECT_EQ(box.y_max, 1.0);
}

TEST(BoxOfMaskTest, EmptyMaskGivesEmptyBox) {
  const PixelBox box = BoxOfMask({}, 4);
  EXPECT_EQ(box.x_max - box.x_min, 0.0);
  EXPECT_EQ(box.y_max - box.y_min, 0.0);
}

}  // namespace
}  // namespace airhunt::perception
