#include "airhunt/world/catalog.hpp"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

namespace airhunt::world {
namespace {

TEST(CatalogTest, HasAtLeastTwentyFiveUniqueCategories) {
  EXPECT_GE(CategoryCount(), 25);
  std::set<std::string> names;
  for (int c = 0; c < CategoryCount(); ++c) {
    const std::string name(CategoryInfoOf(c).name);
    EXPECT_TRUE(names.insert(name).second) << name;
    EXPECT_EQ(CategoryFromName(name), c);
  }
  EXPECT_FALSE(CategoryFromName("unicorn").has_value());
}

TEST(CatalogTest, EveryCategoryHasSurfacesColoursAndAPositiveSize) {
  for (int c = 0; c < CategoryCount(); ++c) {
    const CategoryInfo& info = CategoryInfoOf(c);
    EXPECT_FALSE(AllowedSurfacesText(c).empty()) << info.name;
    EXPECT_FALSE(info.colours[0].empty()) << info.name;
    for (auto colour : info.colours) {
      if (!colour.empty()) {
        EXPECT_TRUE(ColourFromName(colour).has_value()) << info.name << ": " << colour;
      }
    }
    for (auto other : info.confusable_with) {
      if (!other.empty()) {
        EXPECT_TRUE(CategoryFromName(other).has_value()) << info.name << ": " << other;
      }
    }
    for (float s : info.size_m) EXPECT_GT(s, 0.0f) << info.name;
    for (SurfaceClass s : info.allowed) {
      if (s != SurfaceClass::kUnknown) {
        EXPECT_TRUE(InfoOf(s).is_ground) << info.name << " on " << NameOf(s);
      }
    }
  }
}

TEST(CatalogTest, PlacementTableMatchesTheWorld) {
  auto cat = [](const char* n) { return *CategoryFromName(n); };
  EXPECT_TRUE(IsAllowedSurface(cat("boat"), SurfaceClass::kWater));
  EXPECT_FALSE(IsAllowedSurface(cat("boat"), SurfaceClass::kRoad));
  EXPECT_TRUE(IsAllowedSurface(cat("car"), SurfaceClass::kRoad));
  EXPECT_FALSE(IsAllowedSurface(cat("car"), SurfaceClass::kWater));
  EXPECT_TRUE(IsAllowedSurface(cat("tent"), SurfaceClass::kBeach));
  EXPECT_TRUE(IsAllowedSurface(cat("pool"), SurfaceClass::kGarden));
  EXPECT_FALSE(IsAllowedSurface(cat("pool"), SurfaceClass::kDarkPatch));
  EXPECT_TRUE(IsAllowedSurface(cat("solar_panel"), SurfaceClass::kRoof));
  EXPECT_FALSE(IsAllowedSurface(cat("bench"), SurfaceClass::kUnknown));
  EXPECT_EQ(AllowedSurfacesText(cat("car")), "road, parking");
}

TEST(CatalogTest, OutOfRangeCategoryThrows) {
  EXPECT_THROW((void)CategoryInfoOf(-1), std::out_of_range);
  EXPECT_THROW((void)CategoryInfoOf(CategoryCount()), std::out_of_range);
}

TEST(CatalogTest, MarkdownTableHasOneRowPerCategory) {
  const std::string table = CatalogMarkdownTable();
  int rows = 0;
  for (char ch : table) rows += ch == '\n' ? 1 : 0;
  EXPECT_EQ(rows, CategoryCount() + 2);
  EXPECT_NE(table.find("| boat | water |"), std::string::npos);
}

}  // namespace
}  // namespace airhunt::world
