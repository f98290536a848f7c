#pragma once
/// @file
/// Paper-style top-down figure of an episode: the world from above (the replay's `world` record,
/// or for a format-1 replay the world regenerated from the header's family and seed), the value
/// map seen from above, the last tour, the flown trajectory, the start and the target.

#include <string>

#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/replay/records.hpp"
#include "airhunt/world/scene.hpp"
#include "airhunt/world/top_down.hpp"

namespace airhunt::replay {

struct FigureOptions {
  double metres_per_pixel = 1.0;
  /// Draw the world render underneath (regenerates the world: a few seconds for a large scene).
  bool draw_world = true;
  bool draw_value_map = true;
  /// Opacity of the value-map layer over the world, [0, 1].
  double value_alpha = 0.6;
  /// Time of the figure: records after it are left out; < 0 means the whole episode.
  double at_time_s = -1.0;
  /// Figure area when the world is not drawn: the trajectory's and target's bounds plus this margin.
  double margin_m = 20.0;
  int trajectory_width_px = 2;
  int max_side_px = 4096;
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, FigureOptions& o);

/// Colours used in figures (tests and the viewer's legend use the same ones).
inline constexpr world::Rgb kTrajectoryColour{255, 0, 255};  ///< magenta
inline constexpr world::Rgb kStartColour{0, 200, 255};       ///< cyan disc
inline constexpr world::Rgb kTargetColour{255, 40, 40};      ///< red ring
inline constexpr world::Rgb kTourColour{255, 255, 255};      ///< white (last planned tour)
/// Value-map colour ramp (value 0 -> dark blue, 1 -> yellow).
[[nodiscard]] world::Rgb ValueColour(double value);

/// Renders the figure. `scene` is the regenerated world; nullptr: the log's world record when it
/// has one (and options.draw_world), else no world underneath and the area from the records. Errors: invalid options, an image above max_side_px (kInvalidArgument).
[[nodiscard]] Result<world::RgbImage> RenderTopDownFigure(const ReplayLog& log, const FigureOptions& options,
                                                          const world::Scene* scene);

/// Pixel of a world point in a figure made by RenderTopDownFigure (for tests and overlays).
struct FigureFrame {
  Vec2d min_xy = Vec2d::Zero();
  double metres_per_pixel = 1.0;
  int width = 0;
  int height = 0;
  [[nodiscard]] Vec2d PixelOf(const Vec3d& p_W) const {
    return {(p_W.x() - min_xy.x()) / metres_per_pixel, height - (p_W.y() - min_xy.y()) / metres_per_pixel};
  }
};
/// The frame RenderTopDownFigure uses for this log/scene/options.
[[nodiscard]] Result<FigureFrame> FigureFrameFor(const ReplayLog& log, const FigureOptions& options,
                                                 const world::Scene* scene);

/// Regenerates the world when options.draw_world and the log has no world record but its header
/// names a family, renders and
/// writes a PNG. Errors: as above, generator errors, kIoError when the PNG cannot be written.
Status WriteTopDownFigure(const ReplayLog& log, const FigureOptions& options, const std::string& png_path);

}  // namespace airhunt::replay
