#pragma once
// Internal to the generator: the Layout that families paint on, and the family entry points.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "airhunt/core/rng.hpp"
#include "airhunt/world/generator.hpp"
#include "airhunt/world/mesh_builder.hpp"

namespace airhunt::world::internal {

/// A building footprint (axis-aligned) with the roof objects placed on it so far.
struct BuildingRecord {
  double x0, y0, x1, y1, height_m;
  std::uint32_t instance;
  std::vector<Aabb> roof_items;
};

/// How many objects of a category a family places in its default area.
struct Quota {
  const char* category;
  int count;
};

/// The scene under construction: a ground raster of surface classes plus an occupancy raster
/// (cells blocked by structures and objects), and helpers that append meshes to the scene.
class Layout {
 public:
  Layout(const GeneratorOptions& options, double size_m, Scene* scene);

  // --- ground raster -------------------------------------------------------------------------
  [[nodiscard]] double Half() const { return half_; }
  [[nodiscard]] SurfaceClass At(double x, double y) const;
  void PaintRect(double x0, double y0, double x1, double y1, SurfaceClass cls);
  void PaintEllipse(double cx, double cy, double rx, double ry, SurfaceClass cls);
  /// Paints cells whose class is `only` (e.g. beach only over grass), within an ellipse.
  void PaintEllipseOver(double cx, double cy, double rx, double ry, SurfaceClass cls, SurfaceClass only);
  void PaintDisk(double cx, double cy, double r, SurfaceClass cls) { PaintEllipse(cx, cy, r, r, cls); }
  /// Marks cells as blocked for object placement (structures).
  void BlockRect(double x0, double y0, double x1, double y1);
  void BlockDisk(double cx, double cy, double r);
  [[nodiscard]] bool IsBlocked(double x, double y) const;
  /// True when every sample of the yawed rectangle (grown by margin) lies on `allowed` class and
  /// on unblocked cells.
  [[nodiscard]] bool FootprintFree(const Vec2d& c, double yaw, double len, double wid, double margin,
                                   int category) const;
  /// Fraction of the rectangle whose cells have class `cls` (for layout decisions).
  [[nodiscard]] bool RectIsAll(double x0, double y0, double x1, double y1, SurfaceClass cls) const;

  // --- structures (appended to the mesh immediately; they block the raster) ------------------
  BuildingRecord& AddBuilding(double x0, double y0, double x1, double y1, double height_m, const Rgb& wall,
                              const Rgb& roof);
  void AddTree(double x, double y, double height_m, bool conifer);
  void AddLampPost(double x, double y, double yaw_rad);
  /// A fence panel from a to b (thin, 1.2 m) with posts at both ends.
  void AddFence(const Vec2d& a, const Vec2d& b);
  /// Three steps leading up along `yaw_rad`, `width_m` wide.
  void AddStairs(double x, double y, double yaw_rad, double width_m);
  /// A footbridge across water from a to b (centre over water), as a catalogue object.
  void AddBridge(const Vec2d& a, const Vec2d& b, double width_m);

  // --- objects -------------------------------------------------------------------------------
  /// Places one object of `category` on an allowed surface (or a roof), optionally within
  /// `near_radius_m` of `near`. Returns its index in scene->objects, nullopt when no spot fits.
  std::optional<std::size_t> PlaceObject(int category, Rng& rng, const Vec2d* near = nullptr,
                                         double near_radius_m = 0.0, const SceneObject* distract = nullptr,
                                         DistractorKind kind = DistractorKind::kNone);
  /// Places the family's quota (scaled by area and options) plus distractors.
  void PlaceQuotas(const std::vector<Quota>& quotas, double default_area_m2);

  /// Merges the ground raster into rectangles and appends them to the mesh (call once, last).
  void EmitTerrain();

  [[nodiscard]] Rng& rng(const char* stream);
  [[nodiscard]] const GeneratorOptions& options() const { return options_; }
  [[nodiscard]] Scene& scene() { return *scene_; }
  [[nodiscard]] std::vector<BuildingRecord>& buildings() { return buildings_; }
  /// Rebuilds the per-class cell lists used to sample object positions (after painting).
  void IndexCells();

 private:
  [[nodiscard]] int Cell(double x, double y) const;  // -1 outside
  void AddObjectMesh(const SceneObject& o);
  [[nodiscard]] double RoadYaw(double x, double y) const;
  std::optional<std::size_t> PlaceOnRoof(int category, Rng& rng, const SceneObject* distract, DistractorKind kind);
  void FinishObject(SceneObject o, Rng& rng, const SceneObject* distract, DistractorKind kind);

  GeneratorOptions options_;
  Scene* scene_;
  double half_;
  double res_;
  int n_;
  std::vector<SurfaceClass> ground_;
  std::vector<std::uint8_t> blocked_;
  std::vector<std::vector<int>> cells_by_class_;
  std::vector<BuildingRecord> buildings_;
  RngStreams streams_;
  std::map<std::string, Rng, std::less<>> rngs_;
};

void BuildDowntown(Layout& layout);
void BuildCabinlake(Layout& layout);
void BuildNeighborhood(Layout& layout);
void BuildVenice(Layout& layout);

}  // namespace airhunt::world::internal
