#include "airhunt/replay/figure.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "airhunt/core/output_file.hpp"
#include "airhunt/reasoning/image_codec.hpp"
#include "airhunt/replay/value_delta.hpp"
#include "airhunt/world/generator.hpp"
#include "airhunt/world/ray_caster.hpp"

namespace airhunt::replay {
namespace {

using world::Rgb;
using world::RgbImage;

void Blend(RgbImage* img, int x, int y, const Rgb& c, double alpha) {
  if (x < 0 || y < 0 || x >= img->width || y >= img->height) return;
  auto* p = &img->pixels[(static_cast<std::size_t>(y) * img->width + x) * 3];
  for (int k = 0; k < 3; ++k) {
    p[k] = static_cast<std::uint8_t>(std::lround((1.0 - alpha) * p[k] + alpha * c[static_cast<std::size_t>(k)]));
  }
}

// A width_px x width_px square centred on (x, y).
void Dot(RgbImage* img, double x, double y, int width_px, const Rgb& c) {
  const int x0 = static_cast<int>(std::floor(x - 0.5 * width_px + 0.5));
  const int y0 = static_cast<int>(std::floor(y - 0.5 * width_px + 0.5));
  for (int dy = 0; dy < width_px; ++dy) {
    for (int dx = 0; dx < width_px; ++dx) img->Set(x0 + dx, y0 + dy, c);
  }
}

void Line(RgbImage* img, const Vec2d& a, const Vec2d& b, int width_px, const Rgb& c) {
  const double len = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(len * 2.0)));
  for (int i = 0; i <= steps; ++i) {
    const Vec2d p = a + (b - a) * (static_cast<double>(i) / steps);
    Dot(img, p.x(), p.y(), width_px, c);
  }
}

void Disc(RgbImage* img, const Vec2d& centre, double radius, const Rgb& c, bool ring) {
  const int r = static_cast<int>(std::ceil(radius)) + 1;
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const double d = std::hypot(dx + 0.5, dy + 0.5);
      const bool inside = ring ? (d <= radius && d >= radius - 2.0) : d <= radius;
      if (inside) img->Set(static_cast<int>(std::floor(centre.x())) + dx, static_cast<int>(std::floor(centre.y())) + dy, c);
    }
  }
}

// The replay's own world (format 2) from above: ground classes, then structures from the lowest
// top to the highest so that a taller roof covers what it overhangs.
void DrawWorldRecord(const WorldRecord& w, const FigureFrame& fr, RgbImage* img) {
  for (int y = 0; y < fr.height; ++y) {
    const double wy = fr.min_xy.y() + (fr.height - y - 0.5) * fr.metres_per_pixel;
    const int j = static_cast<int>(std::floor((wy - w.min_xy.y()) / w.cell_m));
    for (int x = 0; x < fr.width; ++x) {
      const double wx = fr.min_xy.x() + (x + 0.5) * fr.metres_per_pixel;
      const int i = static_cast<int>(std::floor((wx - w.min_xy.x()) / w.cell_m));
      if (i < 0 || j < 0 || i >= w.nx || j >= w.ny) continue;
      img->Set(x, y, w.GroundColour(w.ground_labels[static_cast<std::size_t>(j) * w.nx + i]));
    }
  }
  std::vector<const WorldPrimitive*> order;
  for (const WorldPrimitive& p : w.primitives) order.push_back(&p);
  std::stable_sort(order.begin(), order.end(), [](const WorldPrimitive* a, const WorldPrimitive* b) {
    return a->base_W.z() + a->size_m.z() < b->base_W.z() + b->size_m.z();
  });
  for (const WorldPrimitive* p : order) {
    const double c = std::cos(p->yaw_rad), s = std::sin(p->yaw_rad);
    const bool tree = p->kind == WorldPrimitive::Kind::kTree;
    const double hl = 0.5 * p->size_m.x(), hw = 0.5 * p->size_m.y();
    const double reach = std::hypot(hl, hw);
    const Vec2d a = fr.PixelOf(p->base_W - Vec3d(reach, -reach, 0.0));
    const Vec2d b = fr.PixelOf(p->base_W + Vec3d(reach, -reach, 0.0));
    const int x0 = std::max(0, static_cast<int>(std::floor(a.x()))), x1 = std::min(fr.width - 1, static_cast<int>(std::ceil(b.x())));
    const int y0 = std::max(0, static_cast<int>(std::floor(a.y()))), y1 = std::min(fr.height - 1, static_cast<int>(std::ceil(b.y())));
    // Structures smaller than a pixel still show as one pixel (lamp posts at 1 m/px).
    bool drawn = false;
    for (int y = y0; y <= y1; ++y) {
      const double dy = fr.min_xy.y() + (fr.height - y - 0.5) * fr.metres_per_pixel - p->base_W.y();
      for (int x = x0; x <= x1; ++x) {
        const double dx = fr.min_xy.x() + (x + 0.5) * fr.metres_per_pixel - p->base_W.x();
        const bool inside = tree ? dx * dx + dy * dy <= hl * hl
                                 : std::abs(c * dx + s * dy) <= hl && std::abs(-s * dx + c * dy) <= hw;
        if (!inside) continue;
        img->Set(x, y, p->top_rgb);
        drawn = true;
      }
    }
    if (!drawn) {
      const Vec2d q = fr.PixelOf(p->base_W);
      img->Set(static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())), p->top_rgb);
    }
  }
}

}  // namespace

std::string FigureOptions::Validate() const {
  if (!(metres_per_pixel >= 0.05 && metres_per_pixel <= 20.0)) {
    return FieldError("metres_per_pixel", metres_per_pixel, "must be in [0.05, 20]");
  }
  if (!(value_alpha >= 0.0 && value_alpha <= 1.0)) return FieldError("value_alpha", value_alpha, "must be in [0, 1]");
  if (!(margin_m >= 0.0)) return FieldError("margin_m", margin_m, "must be >= 0");
  if (trajectory_width_px < 1 || trajectory_width_px > 32) {
    return FieldError("trajectory_width_px", trajectory_width_px, "must be in [1, 32]");
  }
  if (max_side_px < 16) return FieldError("max_side_px", max_side_px, "must be >= 16");
  return "";
}

void VisitFields(FieldVisitor& v, FigureOptions& o) {
  v.Field("metres_per_pixel", &o.metres_per_pixel, "ground resolution of the figure [m/px]");
  v.Field("draw_world", &o.draw_world, "draw the regenerated world's top-down render underneath");
  v.Field("draw_value_map", &o.draw_value_map, "draw the value map (highest observed voxel per column)");
  v.Field("value_alpha", &o.value_alpha, "opacity of the value-map layer [0, 1]");
  v.Field("at_time_s", &o.at_time_s, "episode time of the figure; < 0 = the whole episode");
  v.Field("margin_m", &o.margin_m, "margin around the trajectory when no world is drawn [m]");
  v.Field("trajectory_width_px", &o.trajectory_width_px, "line width of the trajectory [px]");
  v.Field("max_side_px", &o.max_side_px, "largest allowed image side [px]");
}

Rgb ValueColour(double value) {
  // A short viridis-like ramp: dark blue -> teal -> green -> yellow.
  static constexpr std::array<Rgb, 5> kStops{{{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};
  const double x = std::clamp(value, 0.0, 1.0) * (kStops.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(x), kStops.size() - 2);
  const double f = x - static_cast<double>(i);
  Rgb c;
  for (std::size_t k = 0; k < 3; ++k) {
    c[k] = static_cast<std::uint8_t>(std::lround((1.0 - f) * kStops[i][k] + f * kStops[i + 1][k]));
  }
  return c;
}

Result<FigureFrame> FigureFrameFor(const ReplayLog& log, const FigureOptions& options, const world::Scene* scene) {
  if (const std::string why = options.Validate(); !why.empty()) return InvalidArgument("figure options: " + why);
  FigureFrame f;
  f.metres_per_pixel = options.metres_per_pixel;
  Vec2d lo, hi;
  if (scene != nullptr) {
    lo = Vec2d(-0.5 * scene->size_x_m, -0.5 * scene->size_y_m);
    hi = -lo;
  } else if (log.world && options.draw_world) {
    lo = log.world->min_xy;
    hi = lo + Vec2d(log.world->size_x_m, log.world->size_y_m);
  } else {
    lo = Vec2d::Constant(std::numeric_limits<double>::infinity());
    hi = -lo;
    auto add = [&](const Vec3d& p) {
      lo = lo.cwiseMin(p.head<2>());
      hi = hi.cwiseMax(p.head<2>());
    };
    add(log.header.start_pose.p_W);
    for (const auto& p : log.poses) add(p.pose.p_W);
    if (!log.header.target_box.IsEmpty()) {
      add(log.header.target_box.min);
      add(log.header.target_box.max);
    }
    lo -= Vec2d::Constant(options.margin_m);
    hi += Vec2d::Constant(options.margin_m);
  }
  f.min_xy = lo;
  f.width = static_cast<int>(std::ceil((hi.x() - lo.x()) / options.metres_per_pixel));
  f.height = static_cast<int>(std::ceil((hi.y() - lo.y()) / options.metres_per_pixel));
  if (f.width < 1 || f.height < 1 || f.width > options.max_side_px || f.height > options.max_side_px) {
    return InvalidArgument(fmt::format("figure {}x{} px is outside [1, {}]; raise metres_per_pixel", f.width, f.height,
                                       options.max_side_px));
  }
  return f;
}

Result<RgbImage> RenderTopDownFigure(const ReplayLog& log, const FigureOptions& options, const world::Scene* scene) {
  auto frame_or = FigureFrameFor(log, options, scene);
  if (!frame_or.ok()) return frame_or.status();
  const FigureFrame& fr = *frame_or;
  RgbImage img;
  if (scene != nullptr && options.draw_world) {
    auto caster = world::RayCaster::Create(*scene);
    if (!caster.ok()) return caster.status();
    world::TopDownOptions td;
    td.metres_per_pixel = options.metres_per_pixel;
    td.max_side_px = options.max_side_px;
    auto base = world::RenderTopDown(*scene, **caster, td);
    if (!base.ok()) return base.status();
    img = std::move(base).value();
  }
  if (img.width != fr.width || img.height != fr.height) {
    img.width = fr.width;
    img.height = fr.height;
    img.pixels.assign(static_cast<std::size_t>(fr.width) * fr.height * 3, 40);
    if (scene == nullptr && log.world && options.draw_world) DrawWorldRecord(*log.world, fr, &img);
  }
  const double t_end = options.at_time_s < 0.0 ? std::numeric_limits<double>::infinity() : options.at_time_s;

  if (options.draw_value_map) {
    // Top view: the value of the highest observed voxel of each column, as the paper's figures
    // colour the map seen from above.
    struct Column {
      std::int32_t z;
      std::uint8_t value_q;
    };
    std::map<std::pair<std::int32_t, std::int32_t>, Column> columns;
    for (const ValueVoxelSample& v : log.ValuesAt(t_end)) {
      auto [it, inserted] = columns.try_emplace({v.x, v.y}, Column{v.z, v.value_q});
      if (!inserted && v.z > it->second.z) it->second = Column{v.z, v.value_q};
    }
    const double res = log.values.empty() ? log.header.value_resolution_m : log.values.front().resolution_m;
    for (const auto& [xy, col] : columns) {
      // The voxel's footprint in pixels, at least one pixel (voxels smaller than a pixel).
      const Vec2d a = fr.PixelOf(Vec3d(xy.first * res, (xy.second + 1) * res, 0.0));
      const Vec2d b = fr.PixelOf(Vec3d((xy.first + 1) * res, xy.second * res, 0.0));
      // Pixels whose centres lie in the footprint: neighbouring voxels share no pixel (a shared
      // pixel would be blended twice and draw a darker grid).
      const int x0 = static_cast<int>(std::ceil(a.x() - 0.5)), y0 = static_cast<int>(std::ceil(a.y() - 0.5));
      const int x1 = std::max(x0 + 1, static_cast<int>(std::ceil(b.x() - 0.5)));
      const int y1 = std::max(y0 + 1, static_cast<int>(std::ceil(b.y() - 0.5)));
      const Rgb c = ValueColour(Dequantise01(col.value_q));
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) Blend(&img, x, y, c, options.value_alpha);
      }
    }
  }

  // The last tour planned by the figure's time, thin, under the trajectory.
  const TourRecord* tour = nullptr;
  for (const auto& t : log.tours) {
    if (t.t_s <= t_end) tour = &t;
  }
  if (tour != nullptr) {
    for (std::size_t i = 1; i < tour->waypoints.size(); ++i) {
      Line(&img, fr.PixelOf(tour->waypoints[i - 1].p_W), fr.PixelOf(tour->waypoints[i].p_W), 1, kTourColour);
    }
  }
  for (std::size_t i = 1; i < log.poses.size() && log.poses[i].t_s <= t_end; ++i) {
    Line(&img, fr.PixelOf(log.poses[i - 1].pose.p_W), fr.PixelOf(log.poses[i].pose.p_W), options.trajectory_width_px,
         kTrajectoryColour);
  }
  const double marker_px = std::max(4.0, 3.0 * options.trajectory_width_px);
  Disc(&img, fr.PixelOf(log.header.start_pose.p_W), marker_px, kStartColour, false);
  if (!log.header.target_box.IsEmpty()) {
    const Vec3d centre = 0.5 * (log.header.target_box.min + log.header.target_box.max);
    Disc(&img, fr.PixelOf(centre), marker_px + 3.0, kTargetColour, true);
  }
  return img;
}

Status WriteTopDownFigure(const ReplayLog& log, const FigureOptions& options, const std::string& png_path) {
  std::optional<world::Scene> scene;
  // A format-2 replay carries its world; only older ones need the generator.
  if (options.draw_world && !log.world && !log.header.world_family.empty()) {
    world::GeneratorOptions g;
    g.family = log.header.world_family;
    g.seed = log.header.world_seed;
    g.size_m = log.header.world_size_m;
    auto s = world::GenerateScene(g);
    if (!s.ok()) return s.status().WithContext("regenerating the replay's world");
    scene = std::move(s).value();
  }
  auto img = RenderTopDownFigure(log, options, scene ? &*scene : nullptr);
  if (!img.ok()) return img.status();
  reasoning::Image out;
  out.width = img->width;
  out.height = img->height;
  out.rgb = std::move(img->pixels);
  auto png = reasoning::EncodePng(out);
  if (!png.ok()) return png.status();
  return WriteFileAtomically(png_path, std::string_view(reinterpret_cast<const char*>(png->data()), png->size()));
}

}  // namespace airhunt::replay
