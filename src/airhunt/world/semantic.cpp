#include "airhunt/world/semantic.hpp"

#include "airhunt/world/catalog.hpp"

namespace airhunt::world {
namespace {

using S = SurfaceClass;
// Colours are chosen so the top-down map and the camera images are easy to read by a person.
constexpr std::array<SurfaceClassInfo, kSurfaceClassCount> kSurfaceTable = {{
    {S::kUnknown, "unknown", {255, 0, 255}, false, ""},
    {S::kRoad, "road", {70, 70, 75}, true, ""},
    {S::kSidewalk, "sidewalk", {170, 165, 155}, true, ""},
    {S::kGrass, "grass", {95, 160, 70}, true, ""},
    {S::kGarden, "garden", {120, 185, 85}, true, ""},
    {S::kBeach, "beach", {225, 205, 150}, true, ""},
    {S::kWater, "water", {55, 110, 175}, true, ""},
    {S::kForestFloor, "forest_floor", {85, 110, 55}, true, ""},
    {S::kPlaza, "plaza", {200, 185, 160}, true, ""},
    {S::kParking, "parking", {110, 110, 115}, true, ""},
    {S::kDirtPath, "dirt_path", {150, 120, 85}, true, ""},
    {S::kBuilding, "building", {185, 170, 150}, false, ""},
    {S::kRoof, "roof", {150, 75, 60}, true, ""},
    {S::kTree, "tree", {40, 110, 40}, false, ""},
    {S::kLampPost, "lamp_post", {40, 40, 45}, false, ""},
    {S::kFence, "fence", {140, 105, 70}, false, "bridge"},
    {S::kBridgeDeck, "bridge_deck", {160, 140, 120}, true, ""},
    {S::kStairs, "stairs", {175, 170, 165}, false, "bench"},
    {S::kDarkPatch, "dark_patch", {45, 60, 70}, true, "pool"},
}};

}  // namespace

const SurfaceClassInfo& InfoOf(SurfaceClass cls) {
  const auto i = static_cast<std::size_t>(cls);
  return kSurfaceTable[i < kSurfaceTable.size() ? i : 0];
}

std::string_view NameOf(SurfaceClass cls) { return InfoOf(cls).name; }

std::optional<SurfaceClass> SurfaceClassFromName(std::string_view name) {
  for (const auto& info : kSurfaceTable) {
    if (info.name == name) return info.cls;
  }
  return std::nullopt;
}

std::string LabelName(Label label) {
  if (IsObjectLabel(label)) {
    const int c = CategoryOfLabel(label);
    if (c < CategoryCount()) return std::string(CategoryInfoOf(c).name);
  } else if (label < kSurfaceClassCount) {
    return std::string(NameOf(static_cast<SurfaceClass>(label)));
  }
  return "label_" + std::to_string(label);
}

}  // namespace airhunt::world
