#pragma once
// Hand-made map states for the exploration planner tests: a known-free slab (the flight volume,
// so its own walls are no frontiers) with unknown "pockets" whose free shells are the frontiers,
// and value observations that paint one pocket's surroundings with a chosen value.

#include <memory>
#include <utility>
#include <vector>

#include "airhunt/map/camera.hpp"
#include "airhunt/map/frontier.hpp"
#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/map/value_map.hpp"

namespace airhunt::planning::testing {

struct Scene {
  std::unique_ptr<map::OccupancyMap> occupancy;
  std::unique_ptr<map::FrontierTracker> frontiers;
  std::unique_ptr<map::ValueMap> values;
  Aabb slab_W;

  [[nodiscard]] map::VoxelKey Key(const Vec3d& p_W) const { return occupancy->geometry().KeyOf(p_W); }

  // Sets every voxel whose centre lies in [lo, hi] to `state`, as one map update.
  void SetBox(const Vec3d& lo, const Vec3d& hi, map::VoxelState state) {
    const map::VoxelKey a = Key(lo);
    const map::VoxelKey b = Key(hi);
    std::vector<std::pair<map::VoxelKey, map::VoxelState>> s;
    for (int z = a.z; z <= b.z; ++z)
      for (int y = a.y; y <= b.y; ++y)
        for (int x = a.x; x <= b.x; ++x) s.push_back({map::VoxelKey{x, y, z}, state});
    occupancy->SetStates(s);
  }
  // An unknown cube of edge `size_m` centred at c.
  void AddPocket(const Vec3d& c, double size_m) {
    const Vec3d h = Vec3d::Constant(0.5 * size_m - 0.01);
    SetBox(c - h, c + h, map::VoxelState::kUnknown);
  }
  // A value observation from `distance_m` in front of c (looking along yaw at c), reaching d_max.
  void Paint(const Vec3d& c, double yaw_rad, double distance_m, double d_max_m, double value) {
    map::ValueObservation obs;
    const Vec3d from = c - distance_m * Vec3d(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
    obs.X_WC = map::CameraPoseLookingAlong(from, yaw_rad);
    obs.value = value;
    obs.d_max_m = d_max_m;
    (void)values->Update(obs, *occupancy);
  }
  void UpdateFrontiers() { (void)frontiers->Update(*occupancy); }
};

// A free slab [lo, hi] at `resolution_m`; frontier flight volume = the slab.
inline Scene MakeSlab(const Vec3d& lo, const Vec3d& hi, double resolution_m = 0.5) {
  Scene s;
  map::OccupancyOptions oo;
  oo.resolution_m = resolution_m;
  s.occupancy = std::make_unique<map::OccupancyMap>(oo);
  map::FrontierOptions fo;
  fo.flight_volume_min_m = {lo.x(), lo.y(), lo.z()};
  fo.flight_volume_max_m = {hi.x(), hi.y(), hi.z()};
  s.frontiers = std::make_unique<map::FrontierTracker>(fo);
  s.values = std::make_unique<map::ValueMap>(map::ValueMapOptions{}, resolution_m);
  s.slab_W = Aabb(lo, hi);
  s.SetBox(lo + Vec3d::Constant(0.01), hi - Vec3d::Constant(0.01), map::VoxelState::kFree);
  return s;
}

}  // namespace airhunt::planning::testing
