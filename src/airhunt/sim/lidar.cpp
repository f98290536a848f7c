#include "airhunt/sim/lidar.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace airhunt::sim {

std::string LidarOptions::Validate() const {
  if (!(range_m > 0.0 && range_m <= 1000.0)) return FieldError("range_m", range_m, "must be in (0, 1000]");
  if (!(min_range_m >= 0.0 && min_range_m < range_m)) {
    return FieldError("min_range_m", min_range_m, fmt::format("must be in [0, range_m = {})", range_m));
  }
  if (rays_per_scan < 1 || rays_per_scan > 2000000) {
    return FieldError("rays_per_scan", rays_per_scan, "must be in [1, 2000000]");
  }
  // Upper bounds because work per simulated second is rate x rays (issue 23: rate_hz 1e9 never
  // finished). Real scanners spin at 5-20 Hz; 4 M rays/s is twice a 128-beam automotive LiDAR.
  if (!(rate_hz > 0.0 && rate_hz <= kMaxRateHz)) {
    return FieldError("rate_hz", rate_hz, fmt::format("must be in (0, {}]", kMaxRateHz));
  }
  if (!(rate_hz * rays_per_scan <= kMaxRaysPerSecond)) {
    return fmt::format("rate_hz x rays_per_scan = {} x {} must be at most {} rays per second", rate_hz, rays_per_scan,
                       kMaxRaysPerSecond);
  }
  if (!(min_elevation_deg >= -90.0 && max_elevation_deg <= 90.0 && min_elevation_deg < max_elevation_deg)) {
    return fmt::format("elevation band [{}, {}] deg must be increasing within [-90, 90]", min_elevation_deg,
                       max_elevation_deg);
  }
  if (pattern == LidarPattern::kSpinning && (beams < 1 || beams > rays_per_scan)) {
    return FieldError("beams", beams, fmt::format("must be in [1, rays_per_scan = {}]", rays_per_scan));
  }
  if (!(range_noise_m >= 0.0)) return FieldError("range_noise_m", range_noise_m, "must be >= 0");
  return "";
}

void VisitFields(FieldVisitor& v, LidarOptions& o) {
  v.Enum("pattern", &o.pattern, {{"non_repetitive", LidarPattern::kNonRepetitive}, {"spinning", LidarPattern::kSpinning}},
         "scan pattern");
  v.Field("range_m", &o.range_m, "maximum range [m]");
  v.Field("min_range_m", &o.min_range_m, "minimum range [m]");
  v.Field("rays_per_scan", &o.rays_per_scan, "rays per scan");
  v.Field("rate_hz", &o.rate_hz, "scan rate [Hz]");
  v.Field("min_elevation_deg", &o.min_elevation_deg, "lowest beam elevation [deg]");
  v.Field("max_elevation_deg", &o.max_elevation_deg, "highest beam elevation [deg]");
  v.Field("beams", &o.beams, "number of beams (spinning pattern)");
  v.Field("range_noise_m", &o.range_noise_m, "Gaussian range noise sigma [m]");
}

std::vector<Vec3f> LidarDirections_B(const LidarOptions& o, std::uint64_t scan_index) {
  std::vector<Vec3f> dirs(static_cast<std::size_t>(o.rays_per_scan));
  const double el_lo = o.min_elevation_deg * kPi / 180.0, el_hi = o.max_elevation_deg * kPi / 180.0;
  if (o.pattern == LidarPattern::kNonRepetitive) {
    // R2 low-discrepancy sequence (plastic number); index continues across scans.
    constexpr double g = 1.32471795724474602596;
    constexpr double a1 = 1.0 / g, a2 = 1.0 / (g * g);
    const double s_lo = std::sin(el_lo), s_hi = std::sin(el_hi);
    const std::uint64_t first = scan_index * static_cast<std::uint64_t>(o.rays_per_scan);
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      const double k = static_cast<double>((first + i) % 1000000007ULL);
      // Fractional parts. x - floor(x) equals fmod(x, 1) exactly for 0 <= x < 2^53 (both are
      // exact), and costs a rounding instead of fmod's bit-by-bit division of a ~1e9 quotient.
      const double x1 = 0.5 + a1 * k, x2 = 0.5 + a2 * k;
      const double u = x1 - std::floor(x1), w = x2 - std::floor(x2);
      const double az = 2.0 * kPi * u;
      const double sz = s_lo + (s_hi - s_lo) * w;  // uniform in sin(elevation): uniform on the sphere band
      const double cz = std::sqrt(std::max(0.0, 1.0 - sz * sz));
      dirs[i] = Vec3f(static_cast<float>(cz * std::cos(az)), static_cast<float>(cz * std::sin(az)), static_cast<float>(sz));
    }
  } else {
    const int cols = o.rays_per_scan / o.beams;
    std::size_t i = 0;
    for (int b = 0; b < o.beams; ++b) {
      const double el = o.beams == 1 ? 0.5 * (el_lo + el_hi) : el_lo + (el_hi - el_lo) * b / (o.beams - 1);
      for (int c = 0; c < cols; ++c) {
        const double az = 2.0 * kPi * c / cols;
        dirs[i++] = Vec3f(static_cast<float>(std::cos(el) * std::cos(az)), static_cast<float>(std::cos(el) * std::sin(az)),
                          static_cast<float>(std::sin(el)));
      }
    }
    dirs.resize(i);
  }
  return dirs;
}

std::optional<float> NoisyRange(float distance_m, const LidarOptions& options, Rng* noise) {
  if (!(options.range_noise_m > 0.0)) return distance_m;
  if (noise == nullptr) throw std::invalid_argument("lidar options: range_noise_m > 0 needs an Rng");
  const float t = distance_m + static_cast<float>(noise->Normal(0.0, options.range_noise_m));
  if (t < options.min_range_m || t > options.range_m) return std::nullopt;
  return t;
}

LidarScan SimulateLidar(const world::RayCaster& caster, const PoseYaw& X_WB, const LidarOptions& options,
                        std::uint64_t scan_index, double t_s, Rng* noise) {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("lidar options: " + why);
  if (options.range_noise_m > 0.0 && noise == nullptr) {
    throw std::invalid_argument("lidar options: range_noise_m > 0 needs an Rng");
  }
  const std::vector<Vec3f> dirs_B = LidarDirections_B(options, scan_index);
  const Eigen::Matrix3f R_WB = Eigen::AngleAxisf(static_cast<float>(X_WB.yaw_rad), Vec3f::UnitZ()).toRotationMatrix();
  const Vec3f origin = X_WB.p_W.cast<float>();
  // Per-thread scratch, reused across scans (fresh 1.6 MB buffers per scan cost page faults).
  thread_local std::vector<world::Ray> rays;
  thread_local std::vector<world::RayHit> hits;
  rays.resize(dirs_B.size());
  hits.resize(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    rays[i].origin_W = origin;
    rays[i].direction_W = R_WB * dirs_B[i];
    rays[i].t_min_m = static_cast<float>(options.min_range_m);
    rays[i].t_max_m = static_cast<float>(options.range_m);
  }
  caster.CastMany(rays, hits, /*coherent=*/false);
  LidarScan scan;
  scan.t_s = t_s;
  scan.origin_W = X_WB.p_W;
  scan.rays_cast = static_cast<int>(rays.size());
  scan.points_W.reserve(rays.size());
  scan.class_ids.reserve(rays.size());
  scan.instance_ids.reserve(rays.size());
  for (std::size_t i = 0; i < hits.size(); ++i) {
    if (!hits[i].hit) continue;
    const std::optional<float> t = NoisyRange(hits[i].distance_m, options, noise);
    if (!t) continue;
    scan.points_W.push_back(origin + *t * rays[i].direction_W);
    scan.class_ids.push_back(hits[i].label);
    scan.instance_ids.push_back(hits[i].instance);
  }
  return scan;
}

}  // namespace airhunt::sim
