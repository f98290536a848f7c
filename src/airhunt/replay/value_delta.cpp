#include "airhunt/replay/value_delta.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace airhunt::replay {

std::uint8_t Quantise01(double x) {
  if (!(x > 0.0)) return 0;  // also NaN
  if (x >= 1.0) return 255;
  return static_cast<std::uint8_t>(std::lround(x * 255.0));
}

double Dequantise01(std::uint8_t q) { return q / 255.0; }

ValueSnapshot ValueDeltaTracker::Take(const map::ValueMap& map, double t_s) {
  ValueSnapshot snap;
  snap.t_s = t_s;
  snap.resolution_m = map.geometry().resolution_m();
  snap.full = first_;
  std::unordered_set<std::uint64_t> seen;
  seen.reserve(last_.size());
  map.ForEachObserved([&](const map::VoxelKey& k, const map::ValueVoxel& v) {
    // A voxel observed with a tiny confidence still counts as observed: keep confidence_q >= 1.
    const std::uint8_t vq = Quantise01(v.value);
    const std::uint8_t cq = std::max<std::uint8_t>(1, Quantise01(v.confidence));
    const std::uint16_t packed = static_cast<std::uint16_t>((vq << 8) | cq);
    const std::uint64_t key = map::PackIndex(k);
    seen.insert(key);
    auto [it, inserted] = last_.try_emplace(key, packed);
    if (inserted || it->second != packed) {
      it->second = packed;
      snap.voxels.push_back({k.x, k.y, k.z, vq, cq});
    }
  });
  // Voxels that disappeared (a map that was cleared) are sent with confidence 0.
  for (auto it = last_.begin(); it != last_.end();) {
    if (seen.count(it->first) == 0) {
      const map::VoxelKey k = map::UnpackIndex(it->first);
      snap.voxels.push_back({k.x, k.y, k.z, 0, 0});
      it = last_.erase(it);
    } else {
      ++it;
    }
  }
  std::sort(snap.voxels.begin(), snap.voxels.end(), [](const ValueVoxelSample& a, const ValueVoxelSample& b) {
    return map::Index3{a.x, a.y, a.z} < map::Index3{b.x, b.y, b.z};
  });
  first_ = false;
  return snap;
}

}  // namespace airhunt::replay
