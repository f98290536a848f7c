#include "airhunt/world/top_down.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace airhunt::world {

std::string TopDownOptions::Validate() const {
  if (!(metres_per_pixel >= 0.05 && metres_per_pixel <= 20.0)) {
    return FieldError("metres_per_pixel", metres_per_pixel, "must be in [0.05, 20]");
  }
  if (max_side_px < 16) return FieldError("max_side_px", max_side_px, "must be >= 16");
  return "";
}

void VisitFields(FieldVisitor& v, TopDownOptions& o) {
  v.Field("metres_per_pixel", &o.metres_per_pixel, "ground resolution of the picture [m/px]");
  v.Field("mark_objects", &o.mark_objects, "draw a box around every object");
  v.Field("max_side_px", &o.max_side_px, "largest allowed image side [px]");
}

Rgb SemanticColour(Label label) {
  if (!IsObjectLabel(label)) return InfoOf(static_cast<SurfaceClass>(label < kSurfaceClassCount ? label : 0)).rgb;
  // Golden-angle hues: neighbouring categories get distinct colours.
  const double hue = std::fmod(CategoryOfLabel(label) * 137.508, 360.0) / 60.0;
  const double x = 1.0 - std::abs(std::fmod(hue, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hue)) {
    case 0: r = 1; g = x; break;
    case 1: r = x; g = 1; break;
    case 2: g = 1; b = x; break;
    case 3: g = x; b = 1; break;
    case 4: r = x; b = 1; break;
    default: r = 1; b = x; break;
  }
  return {static_cast<std::uint8_t>(255 * r), static_cast<std::uint8_t>(255 * g), static_cast<std::uint8_t>(255 * b)};
}

Result<RgbImage> RenderTopDown(const Scene& scene, const RayCaster& caster, const TopDownOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) return InvalidArgument("top-down options: " + why);
  const double mpp = options.metres_per_pixel;
  RgbImage img;
  img.width = static_cast<int>(std::ceil(scene.size_x_m / mpp));
  img.height = static_cast<int>(std::ceil(scene.size_y_m / mpp));
  if (img.width > options.max_side_px || img.height > options.max_side_px || img.width <= 0 || img.height <= 0) {
    return InvalidArgument(fmt::format("top-down image {}x{} px is outside [1, {}]; raise metres_per_pixel",
                                       img.width, img.height, options.max_side_px));
  }
  img.pixels.assign(static_cast<std::size_t>(img.width) * img.height * 3, 0);
  const double x0 = -0.5 * scene.size_x_m, y1 = 0.5 * scene.size_y_m;
  const float z_top = static_cast<float>(std::max(scene.flight_volume.max_altitude_m, 100.0) + 50.0);
  std::vector<Ray> rays(static_cast<std::size_t>(img.width));
  std::vector<RayHit> hits(rays.size());
  for (int py = 0; py < img.height; ++py) {
    for (int px = 0; px < img.width; ++px) {
      Ray& r = rays[static_cast<std::size_t>(px)];
      r.origin_W = Vec3f(static_cast<float>(x0 + (px + 0.5) * mpp), static_cast<float>(y1 - (py + 0.5) * mpp), z_top);
      r.direction_W = -Vec3f::UnitZ();
      r.t_max_m = z_top + 10.0f;
    }
    caster.CastMany(rays, hits, true);
    for (int px = 0; px < img.width; ++px) {
      const RayHit& h = hits[static_cast<std::size_t>(px)];
      if (!h.hit) {
        img.Set(px, py, Rgb{0, 0, 0});
        continue;
      }
      Rgb c = IsObjectLabel(h.label) ? caster.ColourOf(h.triangle) : SemanticColour(h.label);
      const double lift = 0.85 + 0.3 * std::clamp(h.point_W.z() / 50.0, 0.0, 1.0);
      for (auto& ch : c) ch = static_cast<std::uint8_t>(std::min(255.0, ch * lift));
      img.Set(px, py, c);
    }
  }
  if (options.mark_objects) {
    for (const SceneObject& o : scene.objects) {
      const Aabb b = o.Bounds();
      const int ax = static_cast<int>(std::floor((b.min.x() - x0) / mpp)) - 1;
      const int bx = static_cast<int>(std::ceil((b.max.x() - x0) / mpp));
      const int ay = static_cast<int>(std::floor((y1 - b.max.y()) / mpp)) - 1;
      const int by = static_cast<int>(std::ceil((y1 - b.min.y()) / mpp));
      const auto idx = ColourFromName(o.colour);
      const Rgb fill = idx ? Colours()[static_cast<std::size_t>(*idx)].rgb : Rgb{255, 0, 255};
      for (int y = ay; y <= by; ++y) {
        for (int x = ax; x <= bx; ++x) {
          const bool edge = x == ax || x == bx || y == ay || y == by;
          img.Set(x, y, edge ? Rgb{0, 0, 0} : fill);
        }
      }
    }
  }
  return img;
}

}  // namespace airhunt::world
