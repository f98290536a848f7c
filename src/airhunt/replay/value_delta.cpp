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
  // A power of two up to the block edge: coarse voxels then never straddle map blocks, so they
  // are merged block by block without a hash map.
  if (stride < 1 || stride > map::kBlockSize || (stride & (stride - 1)) != 0) {
    return FieldError("stride", stride, "must be 1, 2, 4 or 8");
  }
  if (deadband_q < 1 || deadband_q > 255) return FieldError("deadband_q", deadband_q, "must be in [1, 255]");
  return "";
}

ValueDeltaTracker::ValueDeltaTracker(const ValueDeltaOptions& options) : options_(options) {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("ValueDeltaOptions: " + why);
}

namespace {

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
  snap.resolution_m = map.storage_geometry().resolution_m() * stride;
  snap.full = first_;
  ++generation_;
  auto consider = [&](const map::VoxelKey& k, double value, double confidence) {
    // A voxel observed with a tiny confidence still counts as observed: keep confidence_q >= 1.
    const std::uint8_t vq = Quantise01(value);
    const std::uint8_t cq = std::max<std::uint8_t>(1, Quantise01(confidence));
    const std::uint16_t packed = static_cast<std::uint16_t>((vq << 8) | cq);
    auto [it, inserted] = last_.try_emplace(map::PackIndex(k), Sent{packed, generation_});
    Sent& sent = it->second;
    sent.generation = generation_;
    const int dv = std::abs(static_cast<int>(sent.packed >> 8) - vq);
    const int dc = std::abs(static_cast<int>(sent.packed & 0xFF) - cq);
    if (inserted || (sent.packed != packed && (dv >= options_.deadband_q || dc >= options_.deadband_q))) {
      sent.packed = packed;
      snap.voxels.push_back({k.x, k.y, k.z, vq, cq});
    }
  };
  if (stride == 1) {
    map.ForEachObserved([&](const map::VoxelKey& k, const map::ValueVoxel& v) { consider(k, v.value, v.confidence); });
  } else {
    // ForEachObserved visits a block's voxels together: merge them in a small array and flush it
    // when the block changes.
    const int per = map::kBlockSize / stride;
    std::vector<Accumulator> acc(static_cast<std::size_t>(per * per * per));
    std::vector<int> touched;
    map::Index3 block{0, 0, 0};
    bool have_block = false;
    auto flush = [&] {
      for (const int idx : touched) {
        Accumulator& a = acc[static_cast<std::size_t>(idx)];
        const map::VoxelKey c{block.x * per + idx % per, block.y * per + (idx / per) % per, block.z * per + idx / (per * per)};
        consider(c, a.weighted_value / a.weight, a.max_confidence);
        a = Accumulator{};
      }
      touched.clear();
    };
    map.ForEachObserved([&](const map::VoxelKey& k, const map::ValueVoxel& v) {
      const map::Index3 b{k.x >> map::kBlockSizeLog2, k.y >> map::kBlockSizeLog2, k.z >> map::kBlockSizeLog2};
      if (!have_block || !(b == block)) {
        flush();
        block = b;
        have_block = true;
      }
      const int lx = (k.x & map::kBlockMask) / stride, ly = (k.y & map::kBlockMask) / stride,
                lz = (k.z & map::kBlockMask) / stride;
      const int idx = (lz * per + ly) * per + lx;
      Accumulator& a = acc[static_cast<std::size_t>(idx)];
      if (a.weight == 0.0) touched.push_back(idx);
      const double w = std::max(1e-6, static_cast<double>(v.confidence));
      a.weighted_value += w * v.value;
      a.weight += w;
      a.max_confidence = std::max(a.max_confidence, static_cast<double>(v.confidence));
    });
    flush();
  }
  // Voxels that disappeared (a map that was cleared) are sent with confidence 0.
  for (auto it = last_.begin(); it != last_.end();) {
    if (it->second.generation != generation_) {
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
