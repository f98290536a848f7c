#include "airhunt/harness/simulated_lidar.hpp"

#include <vector>

#include <optional>
#include <stdexcept>

namespace airhunt::harness {

map::Scan SimulateLidarScan(const world::RayCaster& caster, const sim::LidarOptions& lidar, const Vec3d& p_W,
                            double yaw_rad, std::uint64_t scan_index, Rng* noise) {
  const bool noisy = lidar.range_noise_m > 0.0;
  if (noisy && noise == nullptr) throw std::invalid_argument("SimulateLidarScan: range_noise_m > 0 needs an Rng");
  const std::vector<Vec3f> dirs_B = sim::LidarDirections_B(lidar, scan_index);
  const Eigen::Matrix3f R = Eigen::AngleAxisf(static_cast<float>(yaw_rad), Vec3f::UnitZ()).toRotationMatrix();
  const Vec3f origin = p_W.cast<float>();
  std::vector<world::Ray> rays(dirs_B.size());
  for (std::size_t i = 0; i < dirs_B.size(); ++i) {
    rays[i].origin_W = origin;
    rays[i].direction_W = R * dirs_B[i];
    rays[i].t_min_m = static_cast<float>(lidar.min_range_m);
    rays[i].t_max_m = static_cast<float>(lidar.range_m);
  }
  std::vector<world::RayHit> hits(rays.size());
  caster.CastMany(rays, hits);
  map::Scan scan;
  scan.origin_W = origin;
  scan.max_range_m = static_cast<float>(lidar.range_m);
  scan.points_W.reserve(rays.size());
  const float beyond = static_cast<float>(lidar.range_m + 1.0);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (hits[i].hit && noisy) {
      if (const std::optional<float> t = sim::NoisyRange(hits[i].distance_m, lidar, noise)) {
        scan.points_W.push_back(origin + rays[i].direction_W * *t);
      }
      continue;
    }
    scan.points_W.push_back(hits[i].hit ? hits[i].point_W : Vec3f(origin + rays[i].direction_W * beyond));
  }
  return scan;
}

}  // namespace airhunt::harness
