#include "airhunt/sim/camera.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace airhunt::sim {

std::string CameraOptions::Validate() const {
  if (width_px < 2 || width_px > 4096) return FieldError("width_px", width_px, "must be in [2, 4096]");
  if (height_px < 2 || height_px > 4096) return FieldError("height_px", height_px, "must be in [2, 4096]");
  if (!(hfov_deg > 1.0 && hfov_deg < 179.0)) return FieldError("hfov_deg", hfov_deg, "must be in (1, 179)");
  if (!(vfov_deg > 1.0 && vfov_deg < 179.0)) return FieldError("vfov_deg", vfov_deg, "must be in (1, 179)");
  // Upper bounds because work per simulated second is rate x pixels (issue 23: rate_hz 1e9 hung).
  if (!(rate_hz > 0.0 && rate_hz <= kMaxRateHz)) {
    return FieldError("rate_hz", rate_hz, fmt::format("must be in (0, {}]", kMaxRateHz));
  }
  if (!(rate_hz * width_px * height_px <= kMaxPixelsPerSecond)) {
    return fmt::format("rate_hz x width_px x height_px = {} x {} x {} must be at most {} pixels per second", rate_hz,
                       width_px, height_px, kMaxPixelsPerSecond);
  }
  if (!(max_depth_m > 0.0)) return FieldError("max_depth_m", max_depth_m, "must be > 0");
  return "";
}

void VisitFields(FieldVisitor& v, CameraOptions& o) {
  v.Field("width_px", &o.width_px, "image width [px]");
  v.Field("height_px", &o.height_px, "image height [px]");
  v.Field("hfov_deg", &o.hfov_deg, "horizontal field of view [deg]");
  v.Field("vfov_deg", &o.vfov_deg, "vertical field of view [deg]");
  v.Field("rate_hz", &o.rate_hz, "frame rate [Hz]");
  v.Field("max_depth_m", &o.max_depth_m, "farthest surface rendered [m]");
  v.Field("shadows", &o.shadows, "cast sun shadows");
}

CameraIntrinsics CameraIntrinsics::FromFov(int width, int height, double hfov_rad, double vfov_rad) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  k.fx = k.cx / std::tan(0.5 * hfov_rad);
  k.fy = k.cy / std::tan(0.5 * vfov_rad);
  return k;
}

double CameraIntrinsics::HfovRad() const { return 2.0 * std::atan(cx / fx); }
double CameraIntrinsics::VfovRad() const { return 2.0 * std::atan(cy / fy); }

std::array<CameraMount, 3> ThreeCameraRig(const CameraOptions& options) {
  return {CameraMount{"front", 0.0, Vec3d::Zero(), options}, CameraMount{"left", 0.5 * kPi, Vec3d::Zero(), options},
          CameraMount{"right", -0.5 * kPi, Vec3d::Zero(), options}};
}

Iso3d CameraPoseInWorld(const PoseYaw& X_WB, const CameraMount& mount) {
  // Optical frame of a camera looking along body +x: x_C = -y_B, y_C = -z_B, z_C = +x_B.
  Mat3d R_B_opt;
  R_B_opt.col(0) = Vec3d(0, -1, 0);
  R_B_opt.col(1) = Vec3d(0, 0, -1);
  R_B_opt.col(2) = Vec3d(1, 0, 0);
  const Mat3d R_WB = Eigen::AngleAxisd(X_WB.yaw_rad, Vec3d::UnitZ()).toRotationMatrix();
  const Mat3d R_BC = Eigen::AngleAxisd(mount.yaw_offset_rad, Vec3d::UnitZ()).toRotationMatrix() * R_B_opt;
  Iso3d X_WC = Iso3d::Identity();
  X_WC.linear() = R_WB * R_BC;
  X_WC.translation() = X_WB.p_W + R_WB * mount.p_BC;
  return X_WC;
}

Vec3d CameraImage::PixelRay_W(double u, double v) const {
  const Vec3d d_C((u + 0.5 - intrinsics.cx) / intrinsics.fx, (v + 0.5 - intrinsics.cy) / intrinsics.fy, 1.0);
  return (X_WC.linear() * d_C).normalized();
}

std::optional<Vec2d> CameraImage::Project(const Vec3d& p_W) const {
  const Vec3d p_C = X_WC.inverse() * p_W;
  if (p_C.z() <= 1e-6) return std::nullopt;
  return Vec2d(intrinsics.fx * p_C.x() / p_C.z() + intrinsics.cx - 0.5,
               intrinsics.fy * p_C.y() / p_C.z() + intrinsics.cy - 0.5);
}

std::optional<Vec3d> CameraImage::Unproject(int u, int v) const {
  const float d = depth_m[Index(u, v)];
  if (d <= 0.0f) return std::nullopt;
  const Vec3d p_C(d * (u + 0.5 - intrinsics.cx) / intrinsics.fx, d * (v + 0.5 - intrinsics.cy) / intrinsics.fy, d);
  return X_WC * p_C;
}

namespace {

const Vec3f kSunDir_W = Vec3f(0.45f, 0.3f, 0.84f).normalized();

std::array<float, 3> Sky(const Vec3f& dir) {
  const float t = std::clamp(dir.z(), 0.0f, 1.0f);
  return {205.0f - 115.0f * t, 222.0f - 72.0f * t, 240.0f - 20.0f * t};
}

}  // namespace

CameraImage RenderCamera(const world::RayCaster& caster, const PoseYaw& X_WB, const CameraMount& mount, double t_s) {
  const CameraOptions& o = mount.options;
  CameraImage img;
  img.name = mount.name;
  img.t_s = t_s;
  img.width = o.width_px;
  img.height = o.height_px;
  img.intrinsics = CameraIntrinsics::FromFov(o.width_px, o.height_px, o.hfov_deg * kPi / 180.0, o.vfov_deg * kPi / 180.0);
  img.X_WC = CameraPoseInWorld(X_WB, mount);
  const std::size_t n = static_cast<std::size_t>(img.width) * img.height;
  img.depth_m.assign(n, 0.0f);
  img.class_id.assign(n, 0);
  img.instance_id.assign(n, 0);
  img.rgb.assign(3 * n, 0);

  const Mat3d& R = img.X_WC.linear();
  const Vec3f origin = img.X_WC.translation().cast<float>();
  // Per-thread scratch buffers, reused across frames: allocating ~80 B/pixel afresh every frame
  // costs more in page faults than the ray casting itself. They hold no state between calls.
  thread_local std::vector<world::Ray> rays;
  thread_local std::vector<float> z_per_t;  // depth = t * cos(angle to the optical axis)
  thread_local std::vector<world::RayHit> hits;
  thread_local std::vector<float> light;
  thread_local std::vector<world::Ray> shadow_rays;
  thread_local std::vector<std::size_t> shadow_of;
  thread_local std::vector<std::uint8_t> blocked;
  rays.resize(n);
  z_per_t.resize(n);
  hits.resize(n);
  for (int v = 0; v < img.height; ++v) {
    for (int u = 0; u < img.width; ++u) {
      const Vec3d d_C((u + 0.5 - img.intrinsics.cx) / img.intrinsics.fx,
                      (v + 0.5 - img.intrinsics.cy) / img.intrinsics.fy, 1.0);
      const double len = d_C.norm();
      const std::size_t i = img.Index(u, v);
      rays[i].origin_W = origin;
      rays[i].direction_W = (R * (d_C / len)).cast<float>();
      rays[i].t_max_m = static_cast<float>(o.max_depth_m * len);  // max depth is a z-depth
      z_per_t[i] = static_cast<float>(1.0 / len);
    }
  }
  caster.CastMany(rays, hits, /*coherent=*/true);
  // Sun light per pixel; shadow rays for the lit ones go through packets in one batch.
  light.assign(n, 0.0f);
  shadow_rays.clear();
  shadow_of.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!hits[i].hit) continue;
    light[i] = std::max(0.0f, hits[i].normal_W.dot(kSunDir_W));
    if (o.shadows && light[i] > 0.0f) {
      world::Ray r;
      r.origin_W = hits[i].point_W + 0.02f * hits[i].normal_W;
      r.direction_W = kSunDir_W;
      r.t_max_m = 300.0f;
      shadow_rays.push_back(r);
      shadow_of.push_back(i);
    }
  }
  blocked.assign(shadow_rays.size(), 0);
  caster.OccludedMany(shadow_rays, blocked, /*coherent=*/true);
  for (std::size_t k = 0; k < blocked.size(); ++k) {
    if (blocked[k]) light[shadow_of[k]] *= 0.25f;
  }
  const auto horizon = Sky(Vec3f::UnitX());
  for (std::size_t i = 0; i < n; ++i) {
    const world::RayHit& h = hits[i];
    float rgb[3];
    if (!h.hit) {
      const auto s = Sky(rays[i].direction_W);
      std::copy(s.begin(), s.end(), rgb);
    } else {
      img.depth_m[i] = h.distance_m * z_per_t[i];
      img.class_id[i] = h.label;
      img.instance_id[i] = h.instance;
      const world::Rgb& base = caster.ColourOf(h.triangle);
      const float shade = 0.5f + 0.5f * light[i];
      // Distance haze toward the horizon colour keeps far geometry readable but recessive.
      const float haze = 1.0f - std::exp(-h.distance_m / 450.0f);
      for (std::size_t c = 0; c < 3; ++c) rgb[c] = (1.0f - haze) * base[c] * shade + haze * horizon[c];
    }
    for (std::size_t c = 0; c < 3; ++c) img.rgb[3 * i + c] = static_cast<std::uint8_t>(std::clamp(rgb[c], 0.0f, 255.0f));
  }
  return img;
}

std::array<CameraImage, 3> RenderRig(const world::RayCaster& caster, const PoseYaw& X_WB,
                                     const std::array<CameraMount, 3>& rig, double t_s) {
  return {RenderCamera(caster, X_WB, rig[0], t_s), RenderCamera(caster, X_WB, rig[1], t_s),
          RenderCamera(caster, X_WB, rig[2], t_s)};
}

}  // namespace airhunt::sim
