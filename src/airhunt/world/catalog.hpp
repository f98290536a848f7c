#pragma once
/// @file
/// The target-object catalogue: every category a mission can be asked to find, the surfaces
/// (contexts) it may be placed on, its nominal size, colours, types and look-alikes. This table
/// is the single source of truth: the generators place objects only on a category's allowed
/// surfaces, a test checks it over many seeds, and `airhunt world categories` prints it
/// (src/airhunt/world/README.md holds the same table for readers).

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "airhunt/world/semantic.hpp"

namespace airhunt::world {

/// How an object of a category is built from primitives (the mesh is simple but recognisable).
enum class ObjectShape : std::uint8_t {
  kBox,       ///< one box
  kVehicle,   ///< body box + smaller cabin box on top
  kBoat,      ///< hull + small cabin
  kTent,      ///< triangular prism
  kUmbrella,  ///< thin pole + square pyramid canopy
  kTable,     ///< top slab on four legs (bench, picnic table)
  kFrame,     ///< two A-frames and a top bar (swing set, slide)
  kPool,      ///< low rim with a water surface
  kStatue,    ///< pedestal + narrower figure
  kFountain,  ///< wide low basin + central column
  kBridge,    ///< deck with railings, spans water
  kDish,      ///< short post + plate (solar panel, satellite dish)
  kCone,      ///< square pyramid standing on the ground (traffic cone)
};

/// A named colour attribute.
struct ColourInfo {
  std::string_view name;
  std::array<std::uint8_t, 3> rgb;
};

/// The colour palette objects draw their colour attribute from.
[[nodiscard]] std::span<const ColourInfo> Colours();
/// Index of a colour name in Colours(); nullopt when unknown.
[[nodiscard]] std::optional<int> ColourFromName(std::string_view name);

/// Facts about one target category.
struct CategoryInfo {
  std::string_view name;                           ///< stable snake_case name ("beach_umbrella")
  ObjectShape shape;
  std::array<float, 3> size_m;                     ///< nominal length (x), width (y), height (z)
  std::array<SurfaceClass, 4> allowed;             ///< surfaces it may stand on; kUnknown pads
  std::array<std::string_view, 4> colours;         ///< allowed colour attributes ("" pads)
  std::array<std::string_view, 4> types;           ///< type attributes where they matter ("" pads)
  std::array<std::string_view, 3> confusable_with; ///< look-alike categories ("" pads)
  std::string_view context;                        ///< the placement rule in words, for docs/prompts
};

/// Number of categories (≥ 25).
[[nodiscard]] int CategoryCount();
/// Category by index in [0, CategoryCount()); throws std::out_of_range otherwise.
[[nodiscard]] const CategoryInfo& CategoryInfoOf(int category);
/// Index of a category name; nullopt when unknown.
[[nodiscard]] std::optional<int> CategoryFromName(std::string_view name);
/// True when objects of `category` may be placed on `surface`.
[[nodiscard]] bool IsAllowedSurface(int category, SurfaceClass surface);
/// "road, parking" — the allowed surfaces as text.
[[nodiscard]] std::string AllowedSurfacesText(int category);
/// The whole table as Markdown (name | allowed surfaces | size | colours | types | look-alikes).
[[nodiscard]] std::string CatalogMarkdownTable();

}  // namespace airhunt::world
