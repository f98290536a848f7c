#pragma once
/// @file
/// Simulated LiDAR: rays from the drone's body origin, the first hit within range becomes a
/// point labelled with the surface's class and instance. Two patterns: a dense non-repetitive
/// pattern in the spirit of a Livox Mid-360 (360° × [-7°, 52°], a low-discrepancy R2 sequence
/// that continues from scan to scan so coverage keeps filling in), or N spinning beams.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/rng.hpp"
#include "airhunt/world/ray_caster.hpp"

namespace airhunt::sim {

enum class LidarPattern { kNonRepetitive, kSpinning };

struct LidarOptions {
  static constexpr double kMaxRateHz = 100.0;
  static constexpr double kMaxRaysPerSecond = 4e6;
  LidarPattern pattern = LidarPattern::kNonRepetitive;
  double range_m = 10.0;       ///< paper §VI-A
  double min_range_m = 0.1;    ///< returns closer than this are dropped (the drone's own frame)
  int rays_per_scan = 20000;   ///< Mid-360 gives 200 000 points/s; 10 Hz × 20 000
  double rate_hz = 10.0;        ///< scans per second, (0, kMaxRateHz]
  double min_elevation_deg = -7.0;  ///< Mid-360 vertical FoV, mounted level (the mission config tilts it down)
  double max_elevation_deg = 52.0;
  int beams = 16;              ///< spinning pattern only: rays_per_scan / beams columns
  double range_noise_m = 0.0;  ///< Gaussian range noise sigma (0 = exact)
  [[nodiscard]] std::string Validate() const;
};

void VisitFields(FieldVisitor& v, LidarOptions& o);

/// One scan. Only rays that hit within [min_range_m, range_m] produce a point.
struct LidarScan {
  double t_s = 0.0;
  Vec3d origin_W = Vec3d::Zero();
  std::vector<Vec3f> points_W;
  std::vector<world::Label> class_ids;
  std::vector<std::uint32_t> instance_ids;
  int rays_cast = 0;
};

/// Unit ray directions of scan `scan_index` in the body frame (yaw = 0).
[[nodiscard]] std::vector<Vec3f> LidarDirections_B(const LidarOptions& options, std::uint64_t scan_index);

/// The range reported for a return at `distance_m`: the distance itself when range_noise_m = 0
/// (`noise` unused, may be null), else the distance plus Gaussian noise of that sigma drawn from
/// `noise`; nullopt when the noisy range leaves [min_range_m, range_m] (the return is lost).
/// Throws std::invalid_argument when range_noise_m > 0 and `noise` is null.
[[nodiscard]] std::optional<float> NoisyRange(float distance_m, const LidarOptions& options, Rng* noise);

/// Simulates one scan at body pose X_WB. `noise` is used only when range_noise_m > 0 (may be
/// null otherwise). Throws std::invalid_argument on invalid options.
[[nodiscard]] LidarScan SimulateLidar(const world::RayCaster& caster, const PoseYaw& X_WB, const LidarOptions& options,
                                      std::uint64_t scan_index, double t_s, Rng* noise = nullptr);

}  // namespace airhunt::sim
