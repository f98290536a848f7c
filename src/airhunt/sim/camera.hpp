#pragma once
/// @file
/// Simulated RGB-D cameras. Each frame carries, per pixel, the depth along the optical axis, the
/// semantic label and instance id of the surface seen, and a shaded RGB image (per-triangle base
/// colour, Lambert sun light with cast shadows, sky gradient, distance haze) that a person or a
/// vision-language model can read. Intrinsics and the camera pose are part of the frame.
///
/// Frames: body B is the drone (x forward, y left, z up, yawed in W); camera C follows the
/// OpenCV convention (x right, y down, z forward).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/world/ray_caster.hpp"

namespace airhunt::sim {

struct CameraOptions {
  static constexpr double kMaxRateHz = 60.0;
  /// Per camera: 1920 x 1080 at 24 Hz.
  static constexpr double kMaxPixelsPerSecond = 5e7;
  int width_px = 160;
  /// 92 px with 90°×60° gives square pixels (fx ≈ fy ≈ 80 px); any size keeps the FoV exact
  /// because fx and fy are derived from the two FoVs separately.
  int height_px = 92;
  double hfov_deg = 90.0;  ///< paper §VI-A
  double vfov_deg = 60.0;  ///< paper §VI-A
  double rate_hz = 5.0;    ///< frame rate; the paper does not give one
  double max_depth_m = 300.0;  ///< farther surfaces read as sky / no depth
  bool shadows = true;     ///< cast sun shadows (one extra ray per lit pixel)
  [[nodiscard]] std::string Validate() const;
};

void VisitFields(FieldVisitor& v, CameraOptions& o);

/// Pinhole intrinsics; pixel (u, v) has its centre at (u + 0.5, v + 0.5).
struct CameraIntrinsics {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  [[nodiscard]] static CameraIntrinsics FromFov(int width, int height, double hfov_rad, double vfov_rad);
  /// Horizontal and vertical FoV recovered from fx, fy [rad].
  [[nodiscard]] double HfovRad() const;
  [[nodiscard]] double VfovRad() const;
};

/// Where a camera sits on the drone.
struct CameraMount {
  std::string name;             ///< "front", "left", "right"
  double yaw_offset_rad = 0.0;  ///< optical axis heading relative to the body x axis
  Vec3d p_BC = Vec3d::Zero();   ///< camera centre in the body frame
  CameraOptions options;
};

/// The paper's rig: front, left (+90°) and right (−90°) cameras at the body origin.
[[nodiscard]] std::array<CameraMount, 3> ThreeCameraRig(const CameraOptions& options);

/// Camera pose in the world for a drone pose and a mount.
[[nodiscard]] Iso3d CameraPoseInWorld(const PoseYaw& X_WB, const CameraMount& mount);

/// One frame. Arrays are row-major (v * width + u), row 0 at the top.
struct CameraImage {
  std::string name;
  double t_s = 0.0;
  int width = 0;
  int height = 0;
  CameraIntrinsics intrinsics;
  Iso3d X_WC = Iso3d::Identity();
  std::vector<float> depth_m;              ///< z-depth [m]; 0 = nothing within max_depth_m (sky)
  std::vector<world::Label> class_id;      ///< label of the surface seen; 0 for sky
  std::vector<std::uint32_t> instance_id;  ///< instance id; 0 for terrain and sky
  std::vector<std::uint8_t> rgb;           ///< width * height * 3, shaded colour

  [[nodiscard]] std::size_t Index(int u, int v) const { return static_cast<std::size_t>(v) * width + u; }
  /// Unit ray direction through pixel centre (u, v), in the world frame.
  [[nodiscard]] Vec3d PixelRay_W(double u, double v) const;
  /// Pixel coordinates of a world point in front of the camera; nullopt behind it.
  [[nodiscard]] std::optional<Vec2d> Project(const Vec3d& p_W) const;
  /// World point seen at pixel (u, v) (using its depth); nullopt for sky.
  [[nodiscard]] std::optional<Vec3d> Unproject(int u, int v) const;
};

/// Renders one camera. Thread-safe (only reads the caster).
[[nodiscard]] CameraImage RenderCamera(const world::RayCaster& caster, const PoseYaw& X_WB, const CameraMount& mount,
                                       double t_s);

/// Renders all three cameras of a rig.
[[nodiscard]] std::array<CameraImage, 3> RenderRig(const world::RayCaster& caster, const PoseYaw& X_WB,
                                                   const std::array<CameraMount, 3>& rig, double t_s);

}  // namespace airhunt::sim
