#pragma once
/// @file
/// Turns a live value map into compact replay snapshots: quantises value and confidence to 8 bits
/// and emits only the voxels whose quantised channels changed since the last snapshot.

#include <cstdint>
#include <unordered_map>

#include "airhunt/map/value_map.hpp"
#include "airhunt/replay/records.hpp"

namespace airhunt::replay {

/// 8-bit quantisation of a channel in [0, 1] (clamped; round to nearest).
[[nodiscard]] std::uint8_t Quantise01(double x);
[[nodiscard]] double Dequantise01(std::uint8_t q);

class ValueDeltaTracker {
 public:
  ValueDeltaTracker() = default;
  ValueDeltaTracker(const ValueDeltaTracker&) = delete;
  ValueDeltaTracker& operator=(const ValueDeltaTracker&) = delete;

  /// The voxels of `map` that changed since the previous call (all observed voxels on the first
  /// call, which is marked full). Voxels come sorted by key. O(observed voxels).
  [[nodiscard]] ValueSnapshot Take(const map::ValueMap& map, double t_s);
  [[nodiscard]] std::size_t tracked_voxels() const { return last_.size(); }

 private:
  std::unordered_map<std::uint64_t, std::uint16_t> last_;  // packed key -> value_q << 8 | confidence_q
  bool first_ = true;
};

}  // namespace airhunt::replay
