#include "airhunt/replay/world_record.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include "airhunt/world/semantic.hpp"

namespace airhunt::replay {
namespace {

using world::Rgb;

struct Footprint {
  Vec2d centre = Vec2d::Zero();
  double length = 0.0, width = 0.0, yaw = 0.0;
};

// Smallest-area rectangle around the points over the candidate headings (edge directions of the
// instance's triangles, folded into [0, pi/2)); the generator builds structures from yawed boxes
// and prisms, so one of their edges gives the box's heading.
Footprint FitFootprint(const std::vector<Vec2d>& pts, std::vector<double> headings) {
  headings.push_back(0.0);
  std::sort(headings.begin(), headings.end());
  Footprint best;
  double best_area = std::numeric_limits<double>::infinity();
  double last = -1.0;
  for (const double h : headings) {
    if (h - last < 1e-3) continue;
    last = h;
    const double c = std::cos(h), s = std::sin(h);
    double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
    for (const Vec2d& p : pts) {
      const double u = c * p.x() + s * p.y(), v = -s * p.x() + c * p.y();
      u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
    }
    const double area = (u1 - u0) * (v1 - v0);
    if (area < best_area - 1e-9) {
      best_area = area;
      const double uc = 0.5 * (u0 + u1), vc = 0.5 * (v0 + v1);
      best.centre = Vec2d(c * uc - s * vc, s * uc + c * vc);
      best.length = u1 - u0;
      best.width = v1 - v0;
      best.yaw = h;
    }
  }
  return best;
}

struct InstanceGeometry {
  std::vector<std::size_t> triangles;
};

}  // namespace

std::string WorldRecordOptions::Validate() const {
  if (!(ground_cell_m >= 0.1 && ground_cell_m <= 10.0)) {
    return FieldError("ground_cell_m", ground_cell_m, "must be in [0.1, 10]");
  }
  if (max_ground_cells < 1) return FieldError("max_ground_cells", max_ground_cells, "must be >= 1");
  return "";
}

void VisitFields(FieldVisitor& v, WorldRecordOptions& o) {
  v.Field("ground_cell_m", &o.ground_cell_m, "cell edge of the ground's semantic raster in the replay [m]");
  v.Field("max_ground_cells", &o.max_ground_cells, "largest ground raster allowed");
}

Result<WorldRecord> MakeWorldRecord(const world::Scene& scene, const WorldRecordOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) return InvalidArgument("world record options: " + why);
  WorldRecord w;
  w.size_x_m = scene.size_x_m;
  w.size_y_m = scene.size_y_m;
  w.cell_m = options.ground_cell_m;
  w.nx = static_cast<int>(std::ceil(scene.size_x_m / w.cell_m));
  w.ny = static_cast<int>(std::ceil(scene.size_y_m / w.cell_m));
  if (static_cast<std::int64_t>(w.nx) * w.ny > options.max_ground_cells) {
    return InvalidArgument(fmt::format("ground raster {} x {} cells exceeds max_ground_cells = {}; raise ground_cell_m",
                                       w.nx, w.ny, options.max_ground_cells));
  }
  w.min_xy = Vec2d(-0.5 * scene.size_x_m, -0.5 * scene.size_y_m);
  w.ground_labels.assign(static_cast<std::size_t>(w.nx) * w.ny, 0);
  std::vector<float> top(w.ground_labels.size(), -std::numeric_limits<float>::infinity());
  std::map<std::uint16_t, Rgb> palette;

  const world::Mesh& mesh = scene.mesh;
  std::map<std::uint32_t, InstanceGeometry> instances;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const std::uint32_t inst = mesh.instances[t];
    if (inst != world::kNoInstance) {
      instances[inst].triangles.push_back(t);
      continue;
    }
    const Vec3f& a = mesh.vertices[mesh.triangles[t][0]];
    const Vec3f& b = mesh.vertices[mesh.triangles[t][1]];
    const Vec3f& c = mesh.vertices[mesh.triangles[t][2]];
    const double area2 = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (std::abs(area2) < 1e-9) continue;  // vertical: no footprint
    const float z = (a.z() + b.z() + c.z()) / 3.0f;
    const std::uint16_t label = mesh.labels[t];
    palette.try_emplace(label, mesh.colours[t]);
    const double x0 = std::min({a.x(), b.x(), c.x()}), x1 = std::max({a.x(), b.x(), c.x()});
    const double y0 = std::min({a.y(), b.y(), c.y()}), y1 = std::max({a.y(), b.y(), c.y()});
    const int i0 = std::max(0, static_cast<int>(std::floor((x0 - w.min_xy.x()) / w.cell_m - 0.5)));
    const int i1 = std::min(w.nx - 1, static_cast<int>(std::ceil((x1 - w.min_xy.x()) / w.cell_m - 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::floor((y0 - w.min_xy.y()) / w.cell_m - 0.5)));
    const int j1 = std::min(w.ny - 1, static_cast<int>(std::ceil((y1 - w.min_xy.y()) / w.cell_m - 0.5)));
    for (int j = j0; j <= j1; ++j) {
      const double py = w.min_xy.y() + (j + 0.5) * w.cell_m;
      for (int i = i0; i <= i1; ++i) {
        const double px = w.min_xy.x() + (i + 0.5) * w.cell_m;
        // Barycentric signs (inclusive edges, either winding).
        const double d1 = (b.x() - a.x()) * (py - a.y()) - (b.y() - a.y()) * (px - a.x());
        const double d2 = (c.x() - b.x()) * (py - b.y()) - (c.y() - b.y()) * (px - b.x());
        const double d3 = (a.x() - c.x()) * (py - c.y()) - (a.y() - c.y()) * (px - c.x());
        const bool neg = d1 < 0 || d2 < 0 || d3 < 0, pos = d1 > 0 || d2 > 0 || d3 > 0;
        if (neg && pos) continue;
        const std::size_t k = static_cast<std::size_t>(j) * w.nx + i;
        if (z >= top[k]) {
          top[k] = z;
          w.ground_labels[k] = label;
        }
      }
    }
  }
  for (const auto& [label, rgb] : palette) w.palette.emplace_back(label, rgb);

  std::map<std::uint32_t, const world::SceneObject*> objects;
  for (const world::SceneObject& o : scene.objects) objects[o.instance_id] = &o;
  const auto roof = world::LabelOf(world::SurfaceClass::kRoof);
  for (const auto& [id, geo] : instances) {
    const world::Label primary =
        id < scene.instance_labels.size() ? scene.instance_labels[id] : mesh.labels[geo.triangles.front()];
    // Side colour: the most common colour among triangles of the primary label; top: the roof's.
    std::map<std::uint32_t, int> side_votes;
    std::optional<Rgb> top_colour;
    std::vector<Vec2d> pts;
    std::vector<double> headings;
    double z0 = std::numeric_limits<double>::infinity(), z1 = -z0;
    // The highest and the lowest triangle's colours: a tree's crown and trunk.
    double high_z = -z0, low_z = z0;
    Rgb high_colour{0, 0, 0}, low_colour{0, 0, 0};
    for (const std::size_t t : geo.triangles) {
      const Rgb& c = mesh.colours[t];
      const double zc = (mesh.vertices[mesh.triangles[t][0]].z() + mesh.vertices[mesh.triangles[t][1]].z() +
                         mesh.vertices[mesh.triangles[t][2]].z()) / 3.0;
      if (zc > high_z) high_z = zc, high_colour = c;
      if (zc < low_z) low_z = zc, low_colour = c;
      if (mesh.labels[t] == roof) {
        if (!top_colour) top_colour = c;
      } else if (mesh.labels[t] == primary) {
        ++side_votes[(static_cast<std::uint32_t>(c[0]) << 16) | (static_cast<std::uint32_t>(c[1]) << 8) | c[2]];
      }
      for (int e = 0; e < 3; ++e) {
        const Vec3f& p = mesh.vertices[mesh.triangles[t][static_cast<std::size_t>(e)]];
        const Vec3f& q = mesh.vertices[mesh.triangles[t][static_cast<std::size_t>((e + 1) % 3)]];
        pts.emplace_back(p.x(), p.y());
        z0 = std::min<double>(z0, p.z());
        z1 = std::max<double>(z1, p.z());
        const double dx = q.x() - p.x(), dy = q.y() - p.y();
        if (dx * dx + dy * dy > 1e-4) headings.push_back(std::fmod(std::atan2(dy, dx) + 2.0 * M_PI, 0.5 * M_PI));
      }
    }
    WorldPrimitive p;
    p.instance_id = id;
    p.label = primary;
    Rgb side = mesh.colours[geo.triangles.front()];
    int best_votes = 0;
    for (const auto& [packed, n] : side_votes) {
      if (n > best_votes) {
        best_votes = n;
        side = {static_cast<std::uint8_t>(packed >> 16), static_cast<std::uint8_t>((packed >> 8) & 255),
                static_cast<std::uint8_t>(packed & 255)};
      }
    }
    p.rgb = side;
    p.top_rgb = top_colour.value_or(high_colour);
    if (auto it = objects.find(id); it != objects.end()) {
      const world::SceneObject& o = *it->second;
      p.kind = WorldPrimitive::Kind::kObject;
      p.base_W = o.p_W;
      p.size_m = o.size_m;
      p.yaw_rad = o.yaw_rad;
    } else if (primary == world::LabelOf(world::SurfaceClass::kTree)) {
      double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
      for (const Vec2d& q : pts) x0 = std::min(x0, q.x()), x1 = std::max(x1, q.x()), y0 = std::min(y0, q.y()), y1 = std::max(y1, q.y());
      p.kind = WorldPrimitive::Kind::kTree;
      p.base_W = Vec3d(0.5 * (x0 + x1), 0.5 * (y0 + y1), z0);
      const double d = std::max(x1 - x0, y1 - y0);
      p.size_m = Vec3d(d, d, z1 - z0);
      p.rgb = low_colour;
    } else {
      const Footprint f = FitFootprint(pts, std::move(headings));
      p.kind = WorldPrimitive::Kind::kBox;
      p.base_W = Vec3d(f.centre.x(), f.centre.y(), z0);
      p.size_m = Vec3d(f.length, f.width, z1 - z0);
      p.yaw_rad = f.yaw;
    }
    w.primitives.push_back(p);
  }
  return w;
}

}  // namespace airhunt::replay
