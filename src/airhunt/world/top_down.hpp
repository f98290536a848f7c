#pragma once
/// @file
/// A top-down semantic picture of a scene (the `airhunt world render` output): every pixel shows
/// the class colour of the highest surface below it, slightly brightened with height so
/// buildings stand out, and objects are marked by a box in their colour attribute with a black
/// outline. Meant for a person checking a generated scene.

#include <cstdint>
#include <string>
#include <vector>

#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/world/ray_caster.hpp"
#include "airhunt/world/scene.hpp"

namespace airhunt::world {

/// An 8-bit RGB image, row-major, row 0 at the top.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< width * height * 3
  void Set(int x, int y, const Rgb& c) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    auto* p = &pixels[(static_cast<std::size_t>(y) * width + x) * 3];
    p[0] = c[0];
    p[1] = c[1];
    p[2] = c[2];
  }
};

struct TopDownOptions {
  double metres_per_pixel = 1.0;  ///< 1 m/px gives 400-750 px for the paper's scene sizes
  bool mark_objects = true;
  int max_side_px = 8192;
  [[nodiscard]] std::string Validate() const;
};

void VisitFields(FieldVisitor& v, TopDownOptions& o);

/// Renders the top-down map (+x to the right, +y up). Errors: invalid options, or an image
/// larger than max_side_px (kInvalidArgument).
[[nodiscard]] Result<RgbImage> RenderTopDown(const Scene& scene, const RayCaster& caster, const TopDownOptions& options);

/// Colour used for a label in semantic pictures (surface class colour; objects use a fixed
/// per-category hue).
[[nodiscard]] Rgb SemanticColour(Label label);

}  // namespace airhunt::world
