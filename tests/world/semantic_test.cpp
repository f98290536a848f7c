#include "airhunt/world/semantic.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "airhunt/world/catalog.hpp"

namespace airhunt::world {
namespace {

TEST(SemanticTest, EveryClassHasAUniqueNameThatParsesBack) {
  std::set<std::string> names;
  for (int c = 0; c < kSurfaceClassCount; ++c) {
    const auto cls = static_cast<SurfaceClass>(c);
    EXPECT_EQ(InfoOf(cls).cls, cls) << "table row " << c << " is out of order";
    const std::string name(NameOf(cls));
    EXPECT_TRUE(names.insert(name).second) << name;
    ASSERT_TRUE(SurfaceClassFromName(name).has_value()) << name;
    EXPECT_EQ(*SurfaceClassFromName(name), cls);
  }
  EXPECT_FALSE(SurfaceClassFromName("lava").has_value());
}

TEST(SemanticTest, ObjectLabelsAreAboveSurfaceLabels) {
  EXPECT_LT(kSurfaceClassCount, static_cast<int>(kObjectLabelBase));
  EXPECT_FALSE(IsObjectLabel(LabelOf(SurfaceClass::kRoad)));
  EXPECT_TRUE(IsObjectLabel(LabelOfCategory(0)));
  EXPECT_EQ(CategoryOfLabel(LabelOfCategory(7)), 7);
  EXPECT_EQ(LabelName(LabelOf(SurfaceClass::kWater)), "water");
  EXPECT_EQ(LabelName(LabelOfCategory(*CategoryFromName("boat"))), "boat");
  EXPECT_EQ(LabelName(60), "label_60");
}

TEST(SemanticTest, BackgroundConfusersNameExistingCategories) {
  // The paper's detector failures: fence -> bridge, shadow -> pool, stairs -> bench.
  EXPECT_EQ(InfoOf(SurfaceClass::kFence).confusable_with, "bridge");
  EXPECT_EQ(InfoOf(SurfaceClass::kDarkPatch).confusable_with, "pool");
  EXPECT_EQ(InfoOf(SurfaceClass::kStairs).confusable_with, "bench");
  for (int c = 0; c < kSurfaceClassCount; ++c) {
    const auto& info = InfoOf(static_cast<SurfaceClass>(c));
    if (!info.confusable_with.empty()) {
      EXPECT_TRUE(CategoryFromName(info.confusable_with).has_value()) << info.confusable_with;
    }
  }
}

}  // namespace
}  // namespace airhunt::world
