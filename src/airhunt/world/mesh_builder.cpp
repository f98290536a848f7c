#include "airhunt/world/mesh_builder.hpp"

#include <cmath>

namespace airhunt::world {
namespace {

std::uint32_t AddVertex(Mesh* mesh, double x, double y, double z) {
  mesh->vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  return static_cast<std::uint32_t>(mesh->vertices.size() - 1);
}

void AddQuad(Mesh* mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d, const Paint& p) {
  mesh->AddTriangle(a, b, c, p.label, p.instance, p.rgb);
  mesh->AddTriangle(a, c, d, p.label, p.instance, p.rgb);
}

// The 8 corners of a yawed box; index = ix + 2*iy + 4*iz with ix,iy,iz in {0,1} (0 = negative side).
std::array<std::uint32_t, 8> BoxCorners(Mesh* mesh, const Vec3d& base_W, double yaw_rad, const Vec3d& size_m) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  std::array<std::uint32_t, 8> idx{};
  for (int k = 0; k < 8; ++k) {
    const double lx = ((k & 1) ? 0.5 : -0.5) * size_m.x();
    const double ly = ((k & 2) ? 0.5 : -0.5) * size_m.y();
    const double lz = (k & 4) ? size_m.z() : 0.0;
    idx[static_cast<std::size_t>(k)] =
        AddVertex(mesh, base_W.x() + c * lx - s * ly, base_W.y() + s * lx + c * ly, base_W.z() + lz);
  }
  return idx;
}

void AddBoxFaces(Mesh* mesh, const std::array<std::uint32_t, 8>& v, const Paint& sides, const Paint& top,
                 bool with_bottom) {
  AddQuad(mesh, v[4], v[5], v[7], v[6], top);    // +z
  AddQuad(mesh, v[1], v[3], v[7], v[5], sides);  // +x
  AddQuad(mesh, v[2], v[0], v[4], v[6], sides);  // -x
  AddQuad(mesh, v[3], v[2], v[6], v[7], sides);  // +y
  AddQuad(mesh, v[0], v[1], v[5], v[4], sides);  // -y
  if (with_bottom) AddQuad(mesh, v[0], v[2], v[3], v[1], sides);
}

}  // namespace

void AddGroundRect(Mesh* mesh, double x0, double y0, double x1, double y1, double z, const Paint& paint) {
  const auto a = AddVertex(mesh, x0, y0, z);
  const auto b = AddVertex(mesh, x1, y0, z);
  const auto c = AddVertex(mesh, x1, y1, z);
  const auto d = AddVertex(mesh, x0, y1, z);
  AddQuad(mesh, a, b, c, d, paint);
}

void AddBox(Mesh* mesh, const Vec3d& base_W, double yaw_rad, const Vec3d& size_m, const Paint& paint,
            bool with_bottom) {
  AddBoxFaces(mesh, BoxCorners(mesh, base_W, yaw_rad, size_m), paint, paint, with_bottom);
}

void AddBoxWithTop(Mesh* mesh, const Vec3d& base_W, double yaw_rad, const Vec3d& size_m, const Paint& sides,
                   const Paint& top) {
  AddBoxFaces(mesh, BoxCorners(mesh, base_W, yaw_rad, size_m), sides, top, false);
}

void AddPrism(Mesh* mesh, const Vec3d& base_W, double radius_m, double height_m, int sides, const Paint& paint) {
  const auto first = static_cast<std::uint32_t>(mesh->vertices.size());
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * kPi * k / sides;
    AddVertex(mesh, base_W.x() + radius_m * std::cos(a), base_W.y() + radius_m * std::sin(a), base_W.z());
    AddVertex(mesh, base_W.x() + radius_m * std::cos(a), base_W.y() + radius_m * std::sin(a),
              base_W.z() + height_m);
  }
  const auto n = static_cast<std::uint32_t>(sides);
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t b0 = first + 2 * k, t0 = b0 + 1;
    const std::uint32_t b1 = first + 2 * ((k + 1) % n), t1 = b1 + 1;
    AddQuad(mesh, b0, b1, t1, t0, paint);
  }
  for (std::uint32_t k = 1; k + 1 < n; ++k) {
    mesh->AddTriangle(first + 1, first + 2 * k + 1, first + 2 * (k + 1) + 1, paint.label, paint.instance, paint.rgb);
  }
}

void AddPyramid(Mesh* mesh, const Vec3d& base_W, double radius_m, double height_m, int sides, const Paint& paint,
                bool with_base) {
  const auto first = static_cast<std::uint32_t>(mesh->vertices.size());
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * kPi * (k + 0.5) / sides;
    AddVertex(mesh, base_W.x() + radius_m * std::cos(a), base_W.y() + radius_m * std::sin(a), base_W.z());
  }
  const auto apex = AddVertex(mesh, base_W.x(), base_W.y(), base_W.z() + height_m);
  const auto n = static_cast<std::uint32_t>(sides);
  for (std::uint32_t k = 0; k < n; ++k) {
    mesh->AddTriangle(first + k, first + (k + 1) % n, apex, paint.label, paint.instance, paint.rgb);
  }
  for (std::uint32_t k = 1; with_base && k + 1 < n; ++k) {
    mesh->AddTriangle(first, first + k + 1, first + k, paint.label, paint.instance, paint.rgb);
  }
}

void AddTentPrism(Mesh* mesh, const Vec3d& base_W, double yaw_rad, const Vec3d& size_m, const Paint& paint) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  auto at = [&](double lx, double ly, double lz) {
    return AddVertex(mesh, base_W.x() + c * lx - s * ly, base_W.y() + s * lx + c * ly, base_W.z() + lz);
  };
  const double hl = 0.5 * size_m.x(), hw = 0.5 * size_m.y(), h = size_m.z();
  const auto a0 = at(-hl, -hw, 0), a1 = at(-hl, hw, 0), ar = at(-hl, 0, h);
  const auto b0 = at(hl, -hw, 0), b1 = at(hl, hw, 0), br = at(hl, 0, h);
  AddQuad(mesh, a0, b0, br, ar, paint);  // side y-
  AddQuad(mesh, b1, a1, ar, br, paint);  // side y+
  mesh->AddTriangle(a1, a0, ar, paint.label, paint.instance, paint.rgb);
  mesh->AddTriangle(b0, b1, br, paint.label, paint.instance, paint.rgb);
}

}  // namespace airhunt::world
