#include "airhunt/sim/episode.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace airhunt::sim {

double DistanceToObject(const Vec3d& p_W, const world::SceneObject& object) {
  const Aabb b = object.Bounds();
  const Vec3d q = p_W.cwiseMax(b.min).cwiseMin(b.max);
  return (p_W - q).norm();
}

std::string SpawnOptions::Validate() const {
  // Upper bounds keep every spawn candidate a finite point the ray caster accepts (1e20 m reached
  // an Embree assertion, issue 23): no scene is 10 km across or 1 km high.
  constexpr double kMaxDistanceM = 10000.0;
  constexpr double kMaxHeightM = 1000.0;
  if (!(altitude_m > 0.0 && altitude_m <= kMaxHeightM)) {
    return FieldError("altitude_m", altitude_m, fmt::format("must be > 0 and at most {}", kMaxHeightM));
  }
  if (!(min_distance_to_target_m >= 0.0 && max_distance_to_target_m > min_distance_to_target_m)) {
    return fmt::format("distance band [{}, {}] m must be non-negative and increasing", min_distance_to_target_m,
                       max_distance_to_target_m);
  }
  if (!(max_distance_to_target_m <= kMaxDistanceM)) {
    return FieldError("max_distance_to_target_m", max_distance_to_target_m, fmt::format("must be at most {}", kMaxDistanceM));
  }
  if (!(clearance_m >= 0.0 && clearance_m <= kMaxHeightM)) {
    return FieldError("clearance_m", clearance_m, fmt::format("must be >= 0 and at most {}", kMaxHeightM));
  }
  if (max_attempts < 1) return FieldError("max_attempts", max_attempts, "must be >= 1");
  return "";
}

void VisitFields(FieldVisitor& v, SpawnOptions& o) {
  v.Field("altitude_m", &o.altitude_m, "spawn height above ground [m]");
  v.Field("min_distance_to_target_m", &o.min_distance_to_target_m, "closest horizontal distance to the target [m]");
  v.Field("max_distance_to_target_m", &o.max_distance_to_target_m, "farthest horizontal distance to the target [m]");
  v.Field("clearance_m", &o.clearance_m, "free radius around the spawn [m]");
  v.Field("max_attempts", &o.max_attempts, "sampling attempts before giving up");
}

Result<PoseYaw> FindSpawnPose(const world::Scene& scene, const world::RayCaster& caster,
                              const world::SceneObject& target, const SpawnOptions& o, Rng& rng,
                              const SpawnFilter& accept) {
  if (const std::string why = o.Validate(); !why.empty()) return InvalidArgument("spawn options: " + why);
  const auto& fv = scene.flight_volume;
  const float z_top = static_cast<float>(fv.max_altitude_m + 100.0);
  for (int attempt = 0; attempt < o.max_attempts; ++attempt) {
    const double r = std::sqrt(rng.Uniform(o.min_distance_to_target_m * o.min_distance_to_target_m,
                                           o.max_distance_to_target_m * o.max_distance_to_target_m));
    const double a = rng.Uniform(-kPi, kPi);
    const double yaw = rng.Uniform(-kPi, kPi);
    const Vec2d xy(target.p_W.x() + r * std::cos(a), target.p_W.y() + r * std::sin(a));
    world::Ray down;
    down.origin_W = Vec3f(static_cast<float>(xy.x()), static_cast<float>(xy.y()), z_top);
    down.direction_W = -Vec3f::UnitZ();
    const world::RayHit ground = caster.Cast(down);
    if (!ground.hit || world::IsObjectLabel(ground.label)) continue;
    const auto cls = static_cast<world::SurfaceClass>(ground.label);
    if (!world::InfoOf(cls).is_ground || cls == world::SurfaceClass::kRoof || cls == world::SurfaceClass::kWater) continue;
    const Vec3d p(xy.x(), xy.y(), ground.point_W.z() + o.altitude_m);
    if (!fv.Contains(p)) continue;
    if (caster.Closest(p.cast<float>(), static_cast<float>(o.clearance_m))) continue;
    if (accept && !accept(PoseYaw{p, yaw})) continue;
    return PoseYaw{p, yaw};
  }
  return Infeasible(fmt::format("no free spawn pose {}-{} m from target {} ({}) after {} attempts",
                                o.min_distance_to_target_m, o.max_distance_to_target_m, target.instance_id,
                                target.Describe(), o.max_attempts));
}

double MaxDetectionProbabilityDuringRotation(const world::RayCaster& caster, const PoseYaw& start,
                                             const std::array<CameraMount, 3>& rig, const SimulatedDetector& detector,
                                             const world::SceneObject& target, const RotationViewOptions& options) {
  const int steps = options.yaw_step_rad > 0.0 ? static_cast<int>(std::ceil(options.rotation_rad / options.yaw_step_rad)) : 0;
  const Aabb box = target.Bounds();
  double worst = 0.0;
  for (int k = 0; k <= steps; ++k) {
    const PoseYaw pose{start.p_W, start.yaw_rad + std::min(options.rotation_rad, k * options.yaw_step_rad)};
    for (const CameraMount& mount : rig) {
      // Cull: a frame none of whose pixels can see the box (all 8 corners outside one side of
      // the frustum) cannot show the target.
      const Iso3d X_CW = CameraPoseInWorld(pose, mount).inverse();
      const CameraIntrinsics in = CameraIntrinsics::FromFov(mount.options.width_px, mount.options.height_px,
                                                            mount.options.hfov_deg * kPi / 180.0,
                                                            mount.options.vfov_deg * kPi / 180.0);
      const double tx = in.cx / in.fx, ty = in.cy / in.fy;  // tan of the half FoVs
      bool left = true, right = true, up = true, down = true, behind = true;
      for (int c = 0; c < 8; ++c) {
        const Vec3d corner((c & 1) ? box.max.x() : box.min.x(), (c & 2) ? box.max.y() : box.min.y(),
                           (c & 4) ? box.max.z() : box.min.z());
        const Vec3d p = X_CW * corner;
        behind = behind && p.z() <= 0.0;
        left = left && p.x() < -tx * p.z();
        right = right && p.x() > tx * p.z();
        up = up && p.y() < -ty * p.z();
        down = down && p.y() > ty * p.z();
      }
      if (behind || left || right || up || down) continue;
      const CameraImage image = RenderCamera(caster, pose, mount, 0.0);
      worst = std::max(worst, detector.InstanceProbability(ToCameraFrame(image), target.instance_id));
      if (worst >= options.stop_at_probability) return worst;
    }
  }
  return worst;
}

}  // namespace airhunt::sim
