#include "airhunt/world/catalog.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace airhunt::world {
namespace {

constexpr std::array<ColourInfo, 12> kColours = {{
    {"red", {200, 35, 35}},     {"blue", {40, 70, 200}},     {"white", {235, 235, 235}},
    {"black", {25, 25, 28}},    {"yellow", {235, 205, 40}},  {"green", {40, 150, 60}},
    {"orange", {240, 130, 30}}, {"silver", {165, 168, 172}}, {"brown", {120, 80, 45}},
    {"pink", {230, 120, 170}},  {"purple", {120, 60, 160}},  {"gray", {110, 110, 115}},
}};

using S = SurfaceClass;
using O = ObjectShape;
constexpr S kNo = S::kUnknown;

// The placement table (category -> allowed surfaces). Order is part of the label space
// (label = kObjectLabelBase + index): append new categories at the end only.
constexpr std::array<CategoryInfo, 33> kCategories = {{
    {"car", O::kVehicle, {4.5f, 1.8f, 1.5f}, {S::kRoad, S::kParking, kNo, kNo},
     {"red", "blue", "white", "black"}, {"sedan", "mpv", "suv", "hatchback"}, {"truck", "bus", ""},
     "cars stand on roads and in parking lots"},
    {"truck", O::kVehicle, {7.0f, 2.4f, 3.0f}, {S::kRoad, S::kParking, kNo, kNo},
     {"white", "red", "blue", "silver"}, {"pickup", "box_truck", "", ""}, {"car", "bus", ""},
     "trucks stand on roads and in parking lots"},
    {"bus", O::kBox, {11.0f, 2.5f, 3.2f}, {S::kRoad, kNo, kNo, kNo},
     {"yellow", "red", "white", "blue"}, {"", "", "", ""}, {"truck", "", ""}, "buses drive on roads"},
    {"motorcycle", O::kVehicle, {2.0f, 0.8f, 1.2f}, {S::kRoad, S::kParking, S::kSidewalk, kNo},
     {"red", "black", "blue", "silver"}, {"", "", "", ""}, {"bicycle", "scooter", ""},
     "motorcycles are parked on roads, parking lots or sidewalks"},
    {"bicycle", O::kFrame, {1.8f, 0.6f, 1.0f}, {S::kSidewalk, S::kPlaza, S::kParking, kNo},
     {"red", "blue", "black", "green"}, {"", "", "", ""}, {"motorcycle", "scooter", ""},
     "bicycles stand on sidewalks, plazas and parking lots"},
    {"scooter", O::kVehicle, {1.2f, 0.5f, 1.1f}, {S::kSidewalk, S::kPlaza, kNo, kNo},
     {"red", "white", "black", "green"}, {"", "", "", ""}, {"bicycle", "motorcycle", ""},
     "scooters stand on sidewalks and plazas"},
    {"traffic_cone", O::kCone, {0.5f, 0.5f, 0.75f}, {S::kRoad, S::kParking, kNo, kNo},
     {"orange", "yellow", "", ""}, {"", "", "", ""}, {"fire_hydrant", "", ""},
     "traffic cones stand on roads and in parking lots"},
    {"boat", O::kBoat, {6.0f, 2.2f, 1.6f}, {S::kWater, kNo, kNo, kNo},
     {"white", "blue", "red", "black"}, {"motorboat", "sailboat", "gondola", ""}, {"kayak", "jet_ski", ""},
     "boats float on water"},
    {"kayak", O::kBox, {3.5f, 0.7f, 0.4f}, {S::kWater, S::kBeach, kNo, kNo},
     {"yellow", "red", "orange", "green"}, {"", "", "", ""}, {"boat", "surfboard", ""},
     "kayaks float on water or lie on the beach"},
    {"jet_ski", O::kBoat, {3.0f, 1.2f, 1.0f}, {S::kWater, kNo, kNo, kNo},
     {"yellow", "white", "black", "blue"}, {"", "", "", ""}, {"boat", "kayak", ""}, "jet skis float on water"},
    {"tent", O::kTent, {3.0f, 2.5f, 1.6f}, {S::kBeach, S::kGrass, S::kForestFloor, kNo},
     {"orange", "green", "blue", "yellow"}, {"dome", "cabin", "", ""}, {"beach_umbrella", "", ""},
     "tents are pitched on beaches, grass and forest floor"},
    {"beach_umbrella", O::kUmbrella, {2.5f, 2.5f, 2.4f}, {S::kBeach, S::kPlaza, kNo, kNo},
     {"red", "blue", "yellow", "white"}, {"", "", "", ""}, {"tent", "", ""},
     "umbrellas stand on beaches and plazas (cafés)"},
    {"beach_chair", O::kBox, {1.6f, 0.7f, 0.8f}, {S::kBeach, S::kGarden, kNo, kNo},
     {"white", "blue", "red", "yellow"}, {"", "", "", ""}, {"bench", "", ""},
     "beach chairs stand on beaches and in gardens"},
    {"surfboard", O::kBox, {2.2f, 0.6f, 0.15f}, {S::kBeach, kNo, kNo, kNo},
     {"white", "yellow", "red", "blue"}, {"", "", "", ""}, {"kayak", "", ""}, "surfboards lie on the beach"},
    {"bench", O::kTable, {1.8f, 0.6f, 0.9f}, {S::kSidewalk, S::kPlaza, S::kGrass, kNo},
     {"brown", "green", "black", "white"}, {"", "", "", ""}, {"picnic_table", "beach_chair", ""},
     "benches stand on sidewalks, plazas and park grass"},
    {"trash_bin", O::kBox, {0.6f, 0.6f, 1.0f}, {S::kSidewalk, S::kPlaza, S::kParking, kNo},
     {"green", "gray", "blue", "black"}, {"", "", "", ""}, {"mailbox", "dumpster", "planter"},
     "trash bins stand on sidewalks, plazas and parking lots"},
    {"fire_hydrant", O::kBox, {0.4f, 0.4f, 0.8f}, {S::kSidewalk, kNo, kNo, kNo},
     {"red", "yellow", "", ""}, {"", "", "", ""}, {"traffic_cone", "mailbox", ""},
     "fire hydrants stand on sidewalks"},
    {"mailbox", O::kBox, {0.5f, 0.4f, 1.2f}, {S::kSidewalk, S::kGarden, kNo, kNo},
     {"blue", "red", "black", "white"}, {"", "", "", ""}, {"trash_bin", "fire_hydrant", ""},
     "mailboxes stand on sidewalks and at garden fronts"},
    {"phone_booth", O::kBox, {1.0f, 1.0f, 2.3f}, {S::kSidewalk, S::kPlaza, kNo, kNo},
     {"red", "silver", "", ""}, {"", "", "", ""}, {"", "", ""}, "phone booths stand on sidewalks and plazas"},
    {"pool", O::kPool, {8.0f, 4.0f, 0.3f}, {S::kGarden, kNo, kNo, kNo},
     {"blue", "", "", ""}, {"rectangular", "", "", ""}, {"trampoline", "", ""}, "pools are in gardens"},
    {"picnic_table", O::kTable, {2.0f, 1.6f, 0.8f}, {S::kGrass, S::kForestFloor, S::kBeach, kNo},
     {"brown", "green", "white", ""}, {"", "", "", ""}, {"bench", "", ""},
     "picnic tables stand on grass, forest floor and beaches"},
    {"swing_set", O::kFrame, {3.5f, 2.0f, 2.2f}, {S::kGarden, S::kGrass, kNo, kNo},
     {"red", "blue", "green", "yellow"}, {"", "", "", ""}, {"playground_slide", "", ""},
     "swing sets stand in gardens and on park grass"},
    {"playground_slide", O::kFrame, {3.5f, 1.0f, 2.0f}, {S::kGarden, S::kGrass, kNo, kNo},
     {"yellow", "red", "blue", "green"}, {"", "", "", ""}, {"swing_set", "", ""},
     "slides stand in gardens and on park grass"},
    {"trampoline", O::kTable, {3.5f, 3.5f, 0.9f}, {S::kGarden, kNo, kNo, kNo},
     {"black", "blue", "green", ""}, {"", "", "", ""}, {"pool", "", ""}, "trampolines are in gardens"},
    {"barbecue_grill", O::kBox, {0.8f, 0.6f, 1.0f}, {S::kGarden, S::kBeach, S::kGrass, kNo},
     {"black", "silver", "red", ""}, {"", "", "", ""}, {"trash_bin", "", ""},
     "grills stand in gardens, on beaches and grass"},
    {"statue", O::kStatue, {1.5f, 1.5f, 3.5f}, {S::kPlaza, S::kGrass, kNo, kNo},
     {"gray", "white", "brown", ""}, {"", "", "", ""}, {"fountain", "", ""}, "statues stand on plazas and in parks"},
    {"fountain", O::kFountain, {5.0f, 5.0f, 1.5f}, {S::kPlaza, kNo, kNo, kNo},
     {"gray", "white", "", ""}, {"", "", "", ""}, {"statue", "pool", ""}, "fountains stand on plazas"},
    {"solar_panel", O::kDish, {3.0f, 2.0f, 0.5f}, {S::kRoof, kNo, kNo, kNo},
     {"blue", "black", "", ""}, {"", "", "", ""}, {"ac_unit", "", ""}, "solar panels are on roofs"},
    {"ac_unit", O::kBox, {1.2f, 1.0f, 1.0f}, {S::kRoof, kNo, kNo, kNo},
     {"white", "gray", "silver", ""}, {"", "", "", ""}, {"solar_panel", "satellite_dish", ""},
     "air-conditioning units are on roofs"},
    {"satellite_dish", O::kDish, {1.0f, 1.0f, 1.2f}, {S::kRoof, kNo, kNo, kNo},
     {"white", "gray", "", ""}, {"", "", "", ""}, {"ac_unit", "", ""}, "satellite dishes are on roofs"},
    {"bridge", O::kBridge, {14.0f, 4.0f, 2.5f}, {S::kWater, kNo, kNo, kNo},
     {"brown", "white", "gray", ""}, {"footbridge", "", "", ""}, {"", "", ""},
     "bridges span canals (centre over water); fences are their look-alike"},
    {"dumpster", O::kBox, {2.0f, 1.5f, 1.4f}, {S::kParking, S::kSidewalk, kNo, kNo},
     {"green", "blue", "gray", ""}, {"", "", "", ""}, {"trash_bin", "", ""},
     "dumpsters stand in parking lots and on sidewalks"},
    {"planter", O::kBox, {1.2f, 1.2f, 0.8f}, {S::kPlaza, S::kSidewalk, kNo, kNo},
     {"brown", "gray", "white", ""}, {"", "", "", ""}, {"trash_bin", "", ""},
     "planters stand on plazas and sidewalks"},
}};

}  // namespace

std::span<const ColourInfo> Colours() { return kColours; }

std::optional<int> ColourFromName(std::string_view name) {
  for (std::size_t i = 0; i < kColours.size(); ++i) {
    if (kColours[i].name == name) return static_cast<int>(i);
  }
  return std::nullopt;
}

int CategoryCount() { return static_cast<int>(kCategories.size()); }

const CategoryInfo& CategoryInfoOf(int category) {
  if (category < 0 || category >= CategoryCount()) {
    throw std::out_of_range(fmt::format("category index {} is outside [0, {})", category, CategoryCount()));
  }
  return kCategories[static_cast<std::size_t>(category)];
}

std::optional<int> CategoryFromName(std::string_view name) {
  for (std::size_t i = 0; i < kCategories.size(); ++i) {
    if (kCategories[i].name == name) return static_cast<int>(i);
  }
  return std::nullopt;
}

bool IsAllowedSurface(int category, SurfaceClass surface) {
  if (surface == SurfaceClass::kUnknown) return false;
  for (SurfaceClass s : CategoryInfoOf(category).allowed) {
    if (s == surface) return true;
  }
  return false;
}

std::string AllowedSurfacesText(int category) {
  std::string out;
  for (SurfaceClass s : CategoryInfoOf(category).allowed) {
    if (s == SurfaceClass::kUnknown) continue;
    if (!out.empty()) out += ", ";
    out += NameOf(s);
  }
  return out;
}

namespace {
template <std::size_t N>
std::string JoinNonEmpty(const std::array<std::string_view, N>& items) {
  std::string out;
  for (std::string_view s : items) {
    if (s.empty()) continue;
    if (!out.empty()) out += ", ";
    out += s;
  }
  return out;
}
}  // namespace

std::string CatalogMarkdownTable() {
  std::string out =
      "| # | category | allowed surfaces | size l×w×h [m] | colours | types | look-alikes |\n"
      "|---|---|---|---|---|---|---|\n";
  for (int c = 0; c < CategoryCount(); ++c) {
    const CategoryInfo& info = CategoryInfoOf(c);
    out += fmt::format("| {} | {} | {} | {:.1f}×{:.1f}×{:.1f} | {} | {} | {} |\n", c, info.name,
                       AllowedSurfacesText(c), info.size_m[0], info.size_m[1], info.size_m[2],
                       JoinNonEmpty(info.colours), JoinNonEmpty(info.types), JoinNonEmpty(info.confusable_with));
  }
  return out;
}

}  // namespace airhunt::world
