#pragma once
/// @file
/// Semantic labels carried by every triangle of a scene. One label space covers both background
/// surfaces (road, water, building, ...) and target-object categories: labels below
/// kObjectLabelBase are SurfaceClass values, labels from kObjectLabelBase on are
/// `kObjectLabelBase + category index` (see catalog.hpp). A simulated detector can therefore read
/// the category straight from a camera's class image, and the instance id tells objects apart.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace airhunt::world {

/// A triangle's label: a SurfaceClass (< kObjectLabelBase) or an object category (>= it).
using Label = std::uint16_t;

/// First label used by object categories.
inline constexpr Label kObjectLabelBase = 64;

/// Background surfaces and structures.
enum class SurfaceClass : std::uint8_t {
  kUnknown = 0,
  kRoad,
  kSidewalk,
  kGrass,        ///< public grass: parks, verges, meadows
  kGarden,       ///< private garden lawn around a house
  kBeach,
  kWater,
  kForestFloor,
  kPlaza,
  kParking,
  kDirtPath,
  kBuilding,     ///< walls
  kRoof,
  kTree,         ///< trunk and crown
  kLampPost,
  kFence,
  kBridgeDeck,   ///< walkable part of a bridge (the bridge itself is an object, see catalog)
  kStairs,
  kDarkPatch,    ///< shadowed or stained ground, a known pool look-alike
  kCount
};

inline constexpr int kSurfaceClassCount = static_cast<int>(SurfaceClass::kCount);

/// Static facts about a surface class.
struct SurfaceClassInfo {
  SurfaceClass cls;
  std::string_view name;                 ///< stable snake_case name used in files
  std::array<std::uint8_t, 3> rgb;       ///< base colour for rendering
  bool is_ground;                        ///< a horizontal surface objects can stand on
  std::string_view confusable_with;      ///< a target category a detector may mistake it for, or ""
};

/// The table of every surface class, indexed by the enum value.
[[nodiscard]] const SurfaceClassInfo& InfoOf(SurfaceClass cls);
/// Name of a surface class ("road").
[[nodiscard]] std::string_view NameOf(SurfaceClass cls);
/// Parses a surface-class name; nullopt when unknown.
[[nodiscard]] std::optional<SurfaceClass> SurfaceClassFromName(std::string_view name);

[[nodiscard]] constexpr Label LabelOf(SurfaceClass cls) { return static_cast<Label>(cls); }
[[nodiscard]] constexpr bool IsObjectLabel(Label label) { return label >= kObjectLabelBase; }
[[nodiscard]] constexpr int CategoryOfLabel(Label label) { return static_cast<int>(label) - kObjectLabelBase; }
[[nodiscard]] constexpr Label LabelOfCategory(int category) {
  return static_cast<Label>(kObjectLabelBase + category);
}

/// Human-readable name of any label (surface class or object category); "label_<n>" when unknown.
[[nodiscard]] std::string LabelName(Label label);

}  // namespace airhunt::world
