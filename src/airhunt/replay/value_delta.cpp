#include "airhunt/replay/value_delta.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <cmath>
#include <unordered_set>

namespace airhunt::replay {

std::uint8_t Quantise01(double x) {
  if (!(x > 0.0)) return 0;  // also NaN
  if (x >= 1.0) return 255;
  return static_cast<std::uint8_t>(std::lround(x * 255.0));
}

double Dequantise01(std::uint8_t q) { return q / 255.0; }

std::string ValueDeltaOptions::Validate() const {
  if (stride < 1 || stride > 16) return fmt::format("stride = {} must be in [1, 16]", stride);
  if (deadband_q < 1 || deadband_q > 255) return fmt::format("deadband_q = {} must be in [1, 255]", deadband_q);
  return "";
}

ValueDeltaTracker::ValueDeltaTracker(const ValueDeltaOptions& options) : options_(options) {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("ValueDeltaOptions: " + why);
}

namespace {

// Floor division: voxel -1 belongs to coarse voxel -1 with stride 2, not 0.
std::int32_t FloorDiv(std::int32_t a, std::int32_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

struct Accumulator {
  double weighted_value = 0.0;
  double weight = 0.0;
  double max_confidence = 0.0;
};

}  // namespace

ValueSnapshot ValueDeltaTracker::Take(const map::ValueMap& map, double t_s) {
  ValueSnapshot snap;
  snap.t_s = t_s;
  const int stride = options_.stride;
  snap.resolution_m = map.geometry().resolution_m() * stride;
  snap.full = first_;
  std::unordered_set<std::uint64_t> seen;
  seen.reserve(last_.size());
  auto consider = [&](const map::VoxelKey& k, double value, double confidence) {
    // A voxel observed with a tiny confidence still counts as observed: keep confidence_q >= 1.
    const std::uint8_t vq = Quantise01(value);
    const std::uint8_t cq = std::max<std::uint8_t>(1, Quantise01(confidence));
    const std::uint16_t packed = static_cast<std::uint16_t>((vq << 8) | cq);
    const std::uint64_t key = map::PackIndex(k);
    seen.insert(key);
    auto [it, inserted] = last_.try_emplace(key, packed);
    const int dv = std::abs(static_cast<int>(it->second >> 8) - vq);
    const int dc = std::abs(static_cast<int>(it->second & 0xFF) - cq);
    if (inserted || (it->second != packed && (first_ || dv >= options_.deadband_q || dc >= options_.deadband_q))) {
      it->second = packed;
      snap.voxels.push_back({k.x, k.y, k.z, vq, cq});
    }
  };
  if (stride == 1) {
    map.ForEachObserved([&](const map::VoxelKey& k, const map::ValueVoxel& v) { consider(k, v.value, v.confidence); });
  } else {
    std::unordered_map<std::uint64_t, Accumulator> coarse;
    coarse.reserve(last_.size() + 1024);
    map.ForEachObserved([&](const map::VoxelKey& k, const map::ValueVoxel& v) {
      const map::VoxelKey c{FloorDiv(k.x, stride), FloorDiv(k.y, stride), FloorDiv(k.z, stride)};
      Accumulator& a = coarse[map::PackIndex(c)];
      const double w = std::max(1e-6, static_cast<double>(v.confidence));
      a.weighted_value += w * v.value;
      a.weight += w;
      a.max_confidence = std::max(a.max_confidence, static_cast<double>(v.confidence));
    });
    for (const auto& [key, a] : coarse) consider(map::UnpackIndex(key), a.weighted_value / a.weight, a.max_confidence);
  }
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
