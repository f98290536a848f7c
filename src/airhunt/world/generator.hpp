#pragma once
/// @file
/// Procedural outdoor scenes in four families modelled on the paper's benchmark (§VI-A):
/// `downtown` (street grid, tall blocks, plazas, parking lots, parks), `cabinlake` (forest, a lake
/// with beaches, cabins along a road), `neighborhood` (houses with fenced gardens, pools,
/// driveways) and `venice` (canals with bridges, dense blocks, campi, a lagoon beach). A scene is a
/// pure function of (family, seed, options): randomness comes only from airhunt::RngStreams.

#include <cstdint>
#include <string>
#include <vector>

#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/world/scene.hpp"

namespace airhunt::world {

/// The generator families, by name.
[[nodiscard]] const std::vector<std::string>& FamilyNames();

/// Options of GenerateScene.
struct GeneratorOptions {
  std::string family = "downtown";  ///< one of FamilyNames()
  std::uint64_t seed = 1;
  /// Side of the square scene [m]. 0 = the family default (downtown 500, cabinlake 750,
  /// neighborhood 400, venice 600 — i.e. 160 000 … 562 500 m², the paper's range).
  double size_m = 0.0;
  /// Ground raster cell [m]: semantic patches are painted on this grid, then merged into
  /// rectangles. 1 m keeps 3 m sidewalks and 0.5 m objects' footprints faithful.
  double raster_m = 1.0;
  double object_density = 1.0;  ///< multiplies the family's object counts
  double tree_density = 1.0;    ///< multiplies the family's tree counts
  bool distractors = true;      ///< place same-category/other-colour and look-alike objects near others
  double min_altitude_m = 1.0;  ///< flight volume floor (above z = 0)
  double max_altitude_m = 60.0; ///< flight volume ceiling; the paper does not give one
  double border_m = 5.0;        ///< flight volume stays this far inside the scene edge

  /// "" when valid, else a message naming the bad field and value.
  [[nodiscard]] std::string Validate() const;
};

void VisitFields(FieldVisitor& v, GeneratorOptions& o);

/// Generates a scene. Errors: invalid options (kInvalidArgument, message from Validate()).
[[nodiscard]] Result<Scene> GenerateScene(const GeneratorOptions& options);

}  // namespace airhunt::world
