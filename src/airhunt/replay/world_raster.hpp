#pragma once
/// @file
/// A coarse height and colour raster of a world, for the 3D viewer: cheaper to send to a browser
/// than the mesh (a 750 m scene at 2 m cells is 140 k cells) and enough to show streets,
/// buildings, water and trees in their semantic colours.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "airhunt/core/status.hpp"
#include "airhunt/world/ray_caster.hpp"
#include "airhunt/world/scene.hpp"

namespace airhunt::replay {

struct WorldRasterOptions {
  double cell_m = 2.0;   ///< raster cell edge
  int max_cells = 1 << 20;
  [[nodiscard]] std::string Validate() const;
};

struct WorldRaster {
  double cell_m = 0.0;
  int nx = 0;  ///< cells along +x
  int ny = 0;  ///< cells along +y
  Vec2d min_xy = Vec2d::Zero();  ///< corner of cell (0, 0)
  std::vector<float> height_m;          ///< ny rows of nx, row 0 at min y; highest surface
  std::vector<std::uint8_t> rgb;        ///< 3 per cell: semantic colour of that surface
  [[nodiscard]] std::size_t Index(int ix, int iy) const { return static_cast<std::size_t>(iy) * nx + ix; }
};

/// Casts one vertical ray per cell centre. Errors: invalid options, too many cells (kInvalidArgument).
[[nodiscard]] Result<WorldRaster> RasterizeWorld(const world::Scene& scene, const world::RayCaster& caster,
                                                 const WorldRasterOptions& options);

/// {"cell_m", "nx", "ny", "min_xy", "height_dm" (integers, decimetres), "rgb" (base64), "objects"
/// (targets' category, centre and size)}.
[[nodiscard]] nlohmann::json WorldRasterToJson(const WorldRaster& raster, const world::Scene& scene);

}  // namespace airhunt::replay
