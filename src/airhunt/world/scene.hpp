#pragma once
/// @file
/// A generated or loaded outdoor scene: one triangle mesh whose triangles carry a semantic label,
/// an instance id and a colour, the table of target objects with their attributes, and the flight
/// volume. Frames: world W is z-up, metres; the ground plane is z = 0 and the scene is centred on
/// the origin (x, y in [-size/2, size/2]).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/world/catalog.hpp"
#include "airhunt/world/semantic.hpp"

namespace airhunt::world {

using Rgb = std::array<std::uint8_t, 3>;
using Triangle = std::array<std::uint32_t, 3>;

/// Instance id 0 is the terrain (and anything without an identity).
inline constexpr std::uint32_t kNoInstance = 0;

/// A plain indexed triangle mesh with per-triangle label, instance id and colour.
struct Mesh {
  std::vector<Vec3f> vertices;
  std::vector<Triangle> triangles;
  std::vector<Label> labels;               ///< one per triangle
  std::vector<std::uint32_t> instances;    ///< one per triangle
  std::vector<Rgb> colours;                ///< one per triangle (base colour before shading)

  [[nodiscard]] std::size_t TriangleCount() const { return triangles.size(); }
  /// Appends a triangle over existing vertices.
  void AddTriangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, Label label, std::uint32_t instance,
                   const Rgb& rgb);
};

/// Why an object was placed where it is, relative to another object (distractors).
enum class DistractorKind : std::uint8_t {
  kNone = 0,
  kOtherColour,   ///< same category as `distractor_of`, another colour
  kOtherType,     ///< same category, another type (sedan vs MPV)
  kLookAlike,     ///< a category listed in the other's confusable_with
};

[[nodiscard]] const char* DistractorKindName(DistractorKind kind);

/// A target object (every object of the catalogue can be a mission's target).
struct SceneObject {
  std::uint32_t instance_id = kNoInstance;  ///< the id its triangles carry
  int category = 0;                         ///< index into the catalogue
  std::string colour;                       ///< colour attribute name (catalog Colours())
  std::string type;                         ///< type attribute ("sedan"), "" when not applicable
  Vec3d p_W = Vec3d::Zero();                ///< centre of the footprint at its base
  double yaw_rad = 0.0;                     ///< heading of the length axis
  Vec3d size_m = Vec3d::Zero();             ///< length, width, height
  SurfaceClass surface = SurfaceClass::kUnknown;  ///< what it stands or floats on
  std::uint32_t distractor_of = kNoInstance;      ///< the object it was placed to be confused with
  DistractorKind distractor_kind = DistractorKind::kNone;

  /// Centre of the object's volume (what "the target position" means for a mission).
  [[nodiscard]] Vec3d Center() const { return p_W + Vec3d(0, 0, 0.5 * size_m.z()); }
  /// World-frame bounding box of the yawed footprint times the height.
  [[nodiscard]] Aabb Bounds() const;
  /// "red sedan car on road" — for prompts, logs and test messages.
  [[nodiscard]] std::string Describe() const;
};

/// Where the drone may fly: horizontal bounds plus an altitude band above ground.
struct FlightVolume {
  Vec2d min_xy = Vec2d::Zero();
  Vec2d max_xy = Vec2d::Zero();
  double min_altitude_m = 0.0;
  double max_altitude_m = 0.0;
  [[nodiscard]] bool Contains(const Vec3d& p_W) const {
    return p_W.x() >= min_xy.x() && p_W.x() <= max_xy.x() && p_W.y() >= min_xy.y() && p_W.y() <= max_xy.y() &&
           p_W.z() >= min_altitude_m && p_W.z() <= max_altitude_m;
  }
  [[nodiscard]] Aabb AsAabb() const {
    return {Vec3d(min_xy.x(), min_xy.y(), min_altitude_m), Vec3d(max_xy.x(), max_xy.y(), max_altitude_m)};
  }
};

/// The whole scene. Large: move it, don't copy it by accident (copy is allowed for tests).
struct Scene {
  std::string family;          ///< generator family or "external"
  std::uint64_t seed = 0;      ///< generator seed
  double size_x_m = 0.0;       ///< extent along x
  double size_y_m = 0.0;       ///< extent along y
  FlightVolume flight_volume;
  Mesh mesh;
  std::vector<SceneObject> objects;
  /// Primary label of every instance id (index = id); index 0 is the terrain.
  std::vector<Label> instance_labels;

  [[nodiscard]] double AreaM2() const { return size_x_m * size_y_m; }
  /// Reserves a fresh instance id whose primary label is `label`.
  std::uint32_t NewInstance(Label label);
  /// The object with this instance id, or nullptr.
  [[nodiscard]] const SceneObject* FindObject(std::uint32_t instance_id) const;
  /// Number of objects per category, indexed by category.
  [[nodiscard]] std::vector<int> CountPerCategory() const;
  /// Number of instances whose primary label is `label` (e.g. trees, lamp posts).
  [[nodiscard]] int CountInstances(Label label) const;
  /// A stable 64-bit hash over family, seed, sizes, flight volume, every vertex, triangle, label,
  /// instance, colour and object. Equal scenes hash equal on every platform with IEEE floats.
  [[nodiscard]] std::uint64_t Hash() const;
  /// Internal consistency: array sizes agree, indices in range, labels known, objects' ids unique
  /// and present. The message names the first problem found.
  [[nodiscard]] Status Validate() const;
};

/// Hash as 16 lower-case hex digits.
[[nodiscard]] std::string HashToHex(std::uint64_t hash);

}  // namespace airhunt::world
