#pragma once
/// @file
/// Appending simple primitives (quads, boxes, prisms, pyramids) to a Mesh. All primitives are
/// closed except where noted, with outward-facing counter-clockwise triangles.

#include "airhunt/world/scene.hpp"

namespace airhunt::world {

/// What every triangle of a primitive carries.
struct Paint {
  Label label = 0;
  std::uint32_t instance = kNoInstance;
  Rgb rgb = {128, 128, 128};
};

/// Axis-aligned rectangle at height z, facing +z (two triangles).
void AddGroundRect(Mesh* mesh, double x0, double y0, double x1, double y1, double z, const Paint& paint);

/// Box with base centre `base_W`, extents (length along the yaw axis, width, height).
/// `with_bottom` = false omits the bottom face (things standing on the ground).
void AddBox(Mesh* mesh, const Vec3d& base_W, double yaw_rad, const Vec3d& size_m, const Paint& paint,
            bool with_bottom = false);

/// Box whose top face gets `top` paint (buildings: walls + roof).
void AddBoxWithTop(Mesh* mesh, const Vec3d& base_W, double yaw_rad, const Vec3d& size_m, const Paint& sides,
                   const Paint& top);

/// Vertical prism with a regular n-gon section of circumradius `radius_m` (poles, trunks).
void AddPrism(Mesh* mesh, const Vec3d& base_W, double radius_m, double height_m, int sides, const Paint& paint);

/// Pyramid with a regular n-gon base of circumradius `radius_m` at base_W.z, apex above
/// (tree crowns, umbrella canopies, cones). `with_base` adds the base face.
void AddPyramid(Mesh* mesh, const Vec3d& base_W, double radius_m, double height_m, int sides, const Paint& paint,
                bool with_base = true);

/// Triangular prism lying along the yaw axis: a ridge tent of length x width x height.
void AddTentPrism(Mesh* mesh, const Vec3d& base_W, double yaw_rad, const Vec3d& size_m, const Paint& paint);

}  // namespace airhunt::world
