#pragma once
// Analytic test scenes (ground plane, boxes, vertical cylinders) and a LiDAR model that ray casts
// them, so map tests and benchmarks have scans with known geometry without the world/sim modules.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "airhunt/core/geometry.hpp"
#include "airhunt/map/scan.hpp"

namespace airhunt::map::testing {

struct Cylinder {
  Vec2d center;
  double radius = 1.0;
  double z_min = 0.0;
  double z_max = 1.0;
};

struct SyntheticScene {
  bool has_ground = true;
  double ground_z = 0.0;
  std::vector<Aabb> boxes;
  std::vector<Cylinder> cylinders;

  /// Distance along unit `dir` to the first surface, or +inf.
  [[nodiscard]] double Raycast(const Vec3d& o, const Vec3d& dir) const {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    double best = kInf;
    if (has_ground && dir.z() < -1e-12) {
      const double t = (ground_z - o.z()) / dir.z();
      if (t > 0) best = std::min(best, t);
    }
    for (const Aabb& b : boxes) {
      double t_lo = 0.0;
      double t_hi = kInf;
      bool miss = false;
      for (int i = 0; i < 3 && !miss; ++i) {
        if (std::abs(dir[i]) < 1e-15) {
          if (o[i] < b.min[i] || o[i] > b.max[i]) miss = true;
          continue;
        }
        double t1 = (b.min[i] - o[i]) / dir[i];
        double t2 = (b.max[i] - o[i]) / dir[i];
        if (t1 > t2) std::swap(t1, t2);
        t_lo = std::max(t_lo, t1);
        t_hi = std::min(t_hi, t2);
        if (t_lo > t_hi) miss = true;
      }
      if (!miss && t_lo > 0) best = std::min(best, t_lo);
    }
    for (const Cylinder& c : cylinders) {
      const double dx = o.x() - c.center.x();
      const double dy = o.y() - c.center.y();
      const double a = dir.x() * dir.x() + dir.y() * dir.y();
      if (a < 1e-15) continue;
      const double b = 2 * (dx * dir.x() + dy * dir.y());
      const double cc = dx * dx + dy * dy - c.radius * c.radius;
      const double disc = b * b - 4 * a * cc;
      if (disc < 0) continue;
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      if (t <= 0) continue;
      const double z = o.z() + t * dir.z();
      if (z >= c.z_min && z <= c.z_max) best = std::min(best, t);
    }
    return best;
  }
};

/// A spinning-LiDAR pattern: `rings` elevation angles evenly in [min_elev, max_elev] times
/// `azimuths` directions. Rays with no surface within max_range get a point 1.5 x max_range away
/// (a no-return ray, as the Scan contract says).
inline Scan MakeLidarScan(const SyntheticScene& scene, const Vec3d& origin, int rings, int azimuths,
                          double min_elev_rad, double max_elev_rad, double max_range_m) {
  Scan scan;
  scan.origin_W = origin.cast<float>();
  scan.max_range_m = static_cast<float>(max_range_m);
  scan.points_W.reserve(static_cast<std::size_t>(rings) * azimuths);
  for (int r = 0; r < rings; ++r) {
    const double el = rings == 1 ? min_elev_rad : min_elev_rad + (max_elev_rad - min_elev_rad) * r / (rings - 1);
    for (int a = 0; a < azimuths; ++a) {
      const double az = 2.0 * kPi * (a + 0.5 * (r % 2)) / azimuths;
      const Vec3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      double t = scene.Raycast(origin, dir);
      if (!(t <= max_range_m)) t = 1.5 * max_range_m;
      scan.points_W.push_back((origin + t * dir).cast<float>());
    }
  }
  return scan;
}

/// A 20 000-point scan (32 rings x 625 azimuths over -30..+30 deg) — the benchmark's workload.
inline Scan MakeStandardScan(const SyntheticScene& scene, const Vec3d& origin, double max_range_m = 10.0) {
  return MakeLidarScan(scene, origin, 32, 625, -30.0 * kPi / 180.0, 30.0 * kPi / 180.0, max_range_m);
}

}  // namespace airhunt::map::testing
