#include "airhunt/replay/world_raster.hpp"

#include <fmt/format.h>

#include <cmath>

#include "airhunt/replay/codec.hpp"
#include "airhunt/world/catalog.hpp"
#include "airhunt/world/top_down.hpp"

namespace airhunt::replay {

std::string WorldRasterOptions::Validate() const {
  if (!(cell_m >= 0.25 && cell_m <= 50.0)) return FieldError("cell_m", cell_m, "must be in [0.25, 50]");
  if (max_cells < 1) return FieldError("max_cells", max_cells, "must be >= 1");
  return "";
}

Result<WorldRaster> RasterizeWorld(const world::Scene& scene, const world::RayCaster& caster,
                                   const WorldRasterOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) return InvalidArgument("world raster: " + why);
  WorldRaster r;
  r.cell_m = options.cell_m;
  r.nx = static_cast<int>(std::ceil(scene.size_x_m / options.cell_m));
  r.ny = static_cast<int>(std::ceil(scene.size_y_m / options.cell_m));
  if (r.nx < 1 || r.ny < 1 || static_cast<double>(r.nx) * r.ny > options.max_cells) {
    return InvalidArgument(fmt::format("world raster {}x{} cells exceeds max_cells = {}; raise cell_m", r.nx, r.ny,
                                       options.max_cells));
  }
  r.min_xy = Vec2d(-0.5 * scene.size_x_m, -0.5 * scene.size_y_m);
  r.height_m.assign(static_cast<std::size_t>(r.nx) * r.ny, 0.0f);
  r.rgb.assign(static_cast<std::size_t>(r.nx) * r.ny * 3, 0);
  const float z_top = static_cast<float>(scene.flight_volume.max_altitude_m + 500.0);
  std::vector<world::Ray> rays(static_cast<std::size_t>(r.nx));
  std::vector<world::RayHit> hits(rays.size());
  for (int iy = 0; iy < r.ny; ++iy) {
    for (int ix = 0; ix < r.nx; ++ix) {
      world::Ray& ray = rays[static_cast<std::size_t>(ix)];
      ray.origin_W = Vec3f(static_cast<float>(r.min_xy.x() + (ix + 0.5) * r.cell_m),
                           static_cast<float>(r.min_xy.y() + (iy + 0.5) * r.cell_m), z_top);
      ray.direction_W = Vec3f(0, 0, -1);
    }
    caster.CastMany(rays, hits, true);
    for (int ix = 0; ix < r.nx; ++ix) {
      const world::RayHit& h = hits[static_cast<std::size_t>(ix)];
      const std::size_t i = r.Index(ix, iy);
      if (!h.hit) continue;
      r.height_m[i] = h.point_W.z();
      const world::Rgb c = world::SemanticColour(h.label);
      for (int k = 0; k < 3; ++k) r.rgb[3 * i + static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(k)];
    }
  }
  return r;
}

nlohmann::json WorldRasterToJson(const WorldRaster& raster, const world::Scene& scene) {
  std::vector<int> dm(raster.height_m.size());
  for (std::size_t i = 0; i < dm.size(); ++i) dm[i] = static_cast<int>(std::lround(raster.height_m[i] * 10.0f));
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& o : scene.objects) {
    const Vec3d c = o.Center();
    objects.push_back({{"id", o.instance_id},
                       {"category", std::string(world::CategoryInfoOf(o.category).name)},
                       {"description", o.Describe()},
                       {"p", {c.x(), c.y(), c.z()}},
                       {"size", {o.size_m.x(), o.size_m.y(), o.size_m.z()}},
                       {"yaw", o.yaw_rad}});
  }
  return {{"family", scene.family},
          {"seed", scene.seed},
          {"cell_m", raster.cell_m},
          {"nx", raster.nx},
          {"ny", raster.ny},
          {"min_xy", {raster.min_xy.x(), raster.min_xy.y()}},
          {"height_dm", dm},
          {"rgb", internal::Base64Encode(raster.rgb)},
          {"objects", objects}};
}

}  // namespace airhunt::replay
