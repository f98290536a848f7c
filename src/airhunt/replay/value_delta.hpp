#pragma once
/// @file
/// Turns a live value map into compact replay snapshots: optionally merges stride^3 map voxels into
/// one replay voxel, quantises value and confidence to 8 bits and emits only the voxels whose
/// quantised channels moved by at least a dead band since they were last sent.

#include <cstdint>
#include <string>
#include <unordered_map>

#include "airhunt/map/value_map.hpp"
#include "airhunt/replay/records.hpp"

namespace airhunt::replay {

/// 8-bit quantisation of a channel in [0, 1] (clamped; round to nearest).
[[nodiscard]] std::uint8_t Quantise01(double x);
[[nodiscard]] double Dequantise01(std::uint8_t q);

/// How snapshots are made. Defaults reproduce the map exactly (8-bit channels).
struct ValueDeltaOptions {
  /// Replay voxel = stride^3 map voxels (value: confidence-weighted mean, confidence: the highest).
  /// A Task-1 answer touches ~190 k voxels of 0.4 m (the keyframe frustum out to 20 m); stride 2
  /// sends an eighth of them.
  int stride = 1;  ///< 1, 2, 4 or 8
  /// A voxel is sent again only when a quantised channel moved by at least this many steps
  /// (1 = every change). Confidence creeps up with every overlapping keyframe; a small band keeps
  /// those creeps out of the deltas.
  int deadband_q = 1;
  [[nodiscard]] std::string Validate() const;
};

class ValueDeltaTracker {
 public:
  ValueDeltaTracker() = default;
  /// Throws std::invalid_argument when options.Validate() fails.
  explicit ValueDeltaTracker(const ValueDeltaOptions& options);
  ValueDeltaTracker(const ValueDeltaTracker&) = delete;
  ValueDeltaTracker& operator=(const ValueDeltaTracker&) = delete;

  /// The voxels of `map` that changed since the previous call (all observed voxels on the first
  /// call, which is marked full). Voxels come sorted by key. O(observed voxels).
  [[nodiscard]] ValueSnapshot Take(const map::ValueMap& map, double t_s);
  [[nodiscard]] std::size_t tracked_voxels() const { return last_.size(); }

 private:
  ValueDeltaOptions options_;
  struct Sent {
    std::uint16_t packed = 0;      // value_q << 8 | confidence_q as last sent
    std::uint32_t generation = 0;  // the Take() that last saw the voxel
  };
  std::unordered_map<std::uint64_t, Sent> last_;  // packed key -> what the replay holds
  std::uint32_t generation_ = 0;
  bool first_ = true;
};

}  // namespace airhunt::replay
