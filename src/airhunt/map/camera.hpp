#pragma once
/// @file
/// Pinhole camera model shared by the value map and visibility sets.
///
/// Camera frame C follows the OpenCV optical convention: +z is the optical axis (the camera
/// looks along +z), +x points right in the image and +y down. X_WC maps C into the world W
/// (z-up): p_W = X_WC * p_C. Pixel (u, v) = (fx x/z + cx, fy y/z + cy), u in [0, width) to the
/// right, v in [0, height) downwards.

#include <cmath>
#include <sstream>
#include <string>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"

namespace airhunt::map {

struct PinholeCamera {
  // Defaults: FromFov(640, 480, 90 deg, 60 deg), the project's cameras.
  double fx = 320.0;
  double fy = 415.69219381653056;  // 240 / tan(30 deg)
  double cx = 320.0;
  double cy = 240.0;
  int width = 640;
  int height = 480;

  /// A camera of `width` x `height` pixels with the given full horizontal and vertical fields of
  /// view and the principal point at the image centre. The project's cameras: 90 deg x 60 deg.
  [[nodiscard]] static PinholeCamera FromFov(int width_px, int height_px, double hfov_rad, double vfov_rad) {
    PinholeCamera c;
    c.width = width_px;
    c.height = height_px;
    c.cx = 0.5 * width_px;
    c.cy = 0.5 * height_px;
    c.fx = c.cx / std::tan(0.5 * hfov_rad);
    c.fy = c.cy / std::tan(0.5 * vfov_rad);
    return c;
  }

  /// "" when usable, else what is wrong (quoting the value).
  [[nodiscard]] std::string Validate() const {
    std::ostringstream s;
    if (!(fx > 0.0 && std::isfinite(fx))) s << "fx = " << fx << ": must be finite and > 0";
    else if (!(fy > 0.0 && std::isfinite(fy))) s << "fy = " << fy << ": must be finite and > 0";
    else if (width < 1 || width > 100000) s << "width = " << width << ": must be in [1, 100000]";
    else if (height < 1 || height > 100000) s << "height = " << height << ": must be in [1, 100000]";
    else if (!std::isfinite(cx) || !std::isfinite(cy)) s << "cx, cy = " << cx << ", " << cy << ": must be finite";
    return s.str();
  }

  /// Direction in C (z = 1) of the ray through pixel coordinates (u, v).
  [[nodiscard]] Vec3d RayThroughPixel(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0}; }
};

inline void VisitFields(FieldVisitor& v, PinholeCamera& c) {
  v.Field("fx", &c.fx, "focal length x [px]");
  v.Field("fy", &c.fy, "focal length y [px]");
  v.Field("cx", &c.cx, "principal point x [px]");
  v.Field("cy", &c.cy, "principal point y [px]");
  v.Field("width", &c.width, "image width [px]");
  v.Field("height", &c.height, "image height [px]");
}

/// X_WC of a camera at p_W whose optical axis points along heading `yaw_rad` (about +z from +x)
/// and `pitch_down_rad` below the horizon, image x to the right, image y down.
[[nodiscard]] inline Iso3d CameraPoseLookingAlong(const Vec3d& p_W, double yaw_rad, double pitch_down_rad = 0.0) {
  const Vec3d forward(std::cos(yaw_rad) * std::cos(pitch_down_rad), std::sin(yaw_rad) * std::cos(pitch_down_rad),
                      -std::sin(pitch_down_rad));
  const Vec3d right(std::sin(yaw_rad), -std::cos(yaw_rad), 0.0);
  const Vec3d down = forward.cross(right);
  Iso3d X_WC = Iso3d::Identity();
  X_WC.linear().col(0) = right;
  X_WC.linear().col(1) = down;
  X_WC.linear().col(2) = forward;
  X_WC.translation() = p_W;
  return X_WC;
}

}  // namespace airhunt::map
