#pragma once
/// @file
/// Ray casting and closest-point queries on a scene's triangles with Intel Embree 3. The BVH is
/// built once at construction; every query is const and thread-safe (Embree's committed scenes
/// may be traversed from many threads). Batches of rays go through 16-wide packets, which is
/// what makes camera images (coherent rays) cheap.

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/world/scene.hpp"

namespace airhunt::world {

inline constexpr std::uint32_t kNoTriangle = std::numeric_limits<std::uint32_t>::max();

/// A ray: origin, unit direction, and the search interval [t_min_m, t_max_m].
struct Ray {
  Vec3f origin_W = Vec3f::Zero();
  Vec3f direction_W = Vec3f::UnitX();  ///< must be unit length for distances to be metres
  float t_min_m = 0.0f;
  float t_max_m = std::numeric_limits<float>::infinity();
};

/// What a ray hit. When `hit` is false only `distance_m` (= +inf) is meaningful.
struct RayHit {
  bool hit = false;
  float distance_m = std::numeric_limits<float>::infinity();
  Vec3f point_W = Vec3f::Zero();
  Vec3f normal_W = Vec3f::UnitZ();  ///< unit geometric normal, facing the ray origin
  std::uint32_t triangle = kNoTriangle;
  Label label = 0;
  std::uint32_t instance = kNoInstance;
};

/// The nearest surface point to a query point (within a radius).
struct ClosestPoint {
  float distance_m = std::numeric_limits<float>::infinity();
  Vec3f point_W = Vec3f::Zero();
  std::uint32_t triangle = kNoTriangle;
  Label label = 0;
  std::uint32_t instance = kNoInstance;
};

struct RayCasterOptions {
  /// Embree device configuration. One build thread by default: the benchmark runs many
  /// episodes in parallel processes, and a BVH build over ~10^5 triangles takes milliseconds.
  std::string embree_config = "threads=1";
  /// Embree's robust mode (watertight traversal, slower). Off: the scenes have no cracks that
  /// matter at sensor resolution.
  bool robust = false;
  [[nodiscard]] std::string Validate() const { return ""; }
};

void VisitFields(FieldVisitor& v, RayCasterOptions& o);

/// Owns an Embree device and scene built from a Scene's mesh (the mesh data is copied, so the
/// caster does not depend on the Scene's lifetime). Non-copyable.
class RayCaster {
 public:
  /// Builds the BVH. Errors: Embree device creation fails (kInternal, with Embree's message), or
  /// the mesh is invalid (kInvalidArgument).
  /// `clock` (optional) times the build for BuildSeconds().
  static Result<std::unique_ptr<RayCaster>> Create(const Scene& scene, const RayCasterOptions& options = {},
                                                   const Clock* clock = nullptr);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// First hit along one ray.
  [[nodiscard]] RayHit Cast(const Ray& ray) const;
  /// First hits of many rays (hits.size() must equal rays.size()), traced in 16-wide packets.
  /// `coherent` hints that neighbouring rays are similar (camera pixels).
  void CastMany(std::span<const Ray> rays, std::span<RayHit> hits, bool coherent = false) const;
  /// True when anything lies on the ray within [t_min, t_max] (shadow rays, line of sight).
  [[nodiscard]] bool Occluded(const Ray& ray) const;
  /// Occlusion of many rays in 16-wide packets: occluded[i] = 1 when ray i is blocked.
  void OccludedMany(std::span<const Ray> rays, std::span<std::uint8_t> occluded, bool coherent = false) const;
  /// Nearest surface point within `radius_m` of `p_W` (exact point-triangle distance over the
  /// triangles whose bounds touch the sphere); nullopt when nothing is that close.
  [[nodiscard]] std::optional<ClosestPoint> Closest(const Vec3f& p_W, float radius_m) const;

  [[nodiscard]] std::size_t TriangleCount() const;
  /// Base colour of a triangle (for shading).
  [[nodiscard]] const Rgb& ColourOf(std::uint32_t triangle) const;
  [[nodiscard]] Label LabelOfTriangle(std::uint32_t triangle) const;
  /// Seconds spent building the BVH on the clock given to Create (0 without one).
  [[nodiscard]] double BuildSeconds() const;

  struct Impl;  ///< opaque (public only so the Embree callbacks can name it)

 private:
  explicit RayCaster(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Exact closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection §5.1.5).
[[nodiscard]] Vec3f ClosestPointOnTriangle(const Vec3f& p, const Vec3f& a, const Vec3f& b, const Vec3f& c);

}  // namespace airhunt::world
