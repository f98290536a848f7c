#pragma once
/// @file
/// One simulated LiDAR scan of the scene from a drone pose: the scan pattern's rays (the
/// `scan_index`-th of sim::LidarDirections_B), cast on the ground-truth geometry. No-return rays are
/// reported beyond the range (free space up to it), as map::Scan expects. The harness and the ROS
/// simulator bridge both fly it.

#include <cstdint>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/rng.hpp"
#include "airhunt/map/scan.hpp"
#include "airhunt/sim/lidar.hpp"
#include "airhunt/world/ray_caster.hpp"

namespace airhunt::harness {

/// One scan of the LiDAR at (p_W, yaw_rad); no-return rays are reported beyond the range (free
/// space). With lidar.range_noise_m > 0 a return's range is noisy (sim::NoisyRange, drawn from
/// `noise`, required then); a return the noise puts outside [min_range_m, range_m] is lost:
/// neither a hit nor free space.
[[nodiscard]] map::Scan SimulateLidarScan(const world::RayCaster& caster, const sim::LidarOptions& lidar,
                                          const Vec3d& p_W, double yaw_rad, std::uint64_t scan_index,
                                          Rng* noise = nullptr);

}  // namespace airhunt::harness
