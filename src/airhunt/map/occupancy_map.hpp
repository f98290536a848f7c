#pragma once
/// @file
/// Sparse log-odds occupancy map over hashed 8^3 voxel blocks (DESIGN.md §5 "Occupancy map").
///
/// Memory: a voxel is one int16 log-odds in units of 1/1000 (INT16_MIN = unknown), plus 2 bits of
/// per-scan scratch, i.e. ~2.3 B per allocated voxel with block and hash-table overhead
/// (benchmarks/map reports the measured figure). Outdoor scenes of 750 m x 750 m x 60 m therefore
/// fit: only blocks a ray has crossed exist.
///
/// Change record: every update (a scan or a batch of edits) gets a number, update_counter(). A
/// block is "changed" in update u when some voxel in it changed *state* (unknown / free /
/// occupied) — log-odds drift inside one state does not count, because the consumers (frontiers,
/// ESDF) depend only on states. ChangedBlocksSince(n) lists blocks changed in updates > n.
///
/// Not thread-safe: one writer, and no readers while it writes.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/map/block_hash_map.hpp"
#include "airhunt/map/scan.hpp"
#include "airhunt/map/voxel_key.hpp"

namespace airhunt::map {

/// Occupancy parameters. Probabilities are OctoMap's defaults (Hornung et al. 2013).
struct OccupancyOptions {
  /// Voxel edge. 0.4 m: a drone of ~0.3 m radius flying at 2 m/s with a 10 m LiDAR needs gaps
  /// between trees and posts (>= 1.5 m in the scene families) resolved to about its radius, so
  /// 0.5 m is the coarsest that still plans through them; finer grids cost cubically: at 0.3 m
  /// the 20 x 20 x 8 m local ESDF has 121 k voxels (~4-6 ms, over its 2 ms budget) against 50 k
  /// at 0.4 m, a 10 m ray walks 33 instead of 25 voxels, and a whole explored 750 m x 750 m scene
  /// needs ~2.4x the memory (benchmarks/map measures all three).
  double resolution_m = 0.4;
  double prob_hit = 0.7;    ///< P(occupied | return in voxel): +0.85 log-odds
  double prob_miss = 0.4;   ///< P(occupied | ray passed through): -0.41 log-odds
  double clamp_min_prob = 0.12;
  double clamp_max_prob = 0.97;
  /// A known voxel is occupied when P >= this, else free.
  double occupied_threshold_prob = 0.5;
  /// Scan integration walks each ray from its end back to the sensor and stops after this many
  /// consecutive voxels that the same scan already updated (rays converge on the sensor, so the
  /// rest of the way was walked by the ray that marked them). 0 walks every ray to the sensor
  /// (exact). With 4, ~2% of the voxels a 20 000-ray scan would miss lose that one miss update
  /// (8: ~0.2%), and the walk is 2-3x cheaper; a lost miss is made up by the next scan, and hits
  /// are never lost. tests/map bounds the loss.
  int early_stop_marked_voxels = 4;
  /// How many past updates ChangedBlocksSince() can answer for; older requests report incomplete
  /// (the consumer then recomputes from scratch). Consumers poll every update, so 1000 is ample.
  int change_log_max_updates = 1000;

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, OccupancyOptions& o);

enum class VoxelState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

/// Stored log-odds: fixed point, 1 unit = 1/1000 log-odds; kUnknownLogOdds = never observed.
inline constexpr std::int16_t kUnknownLogOdds = std::numeric_limits<std::int16_t>::min();
inline constexpr double kLogOddsUnitsPerLogOdds = 1000.0;

/// One block of the occupancy layer.
struct OccupancyBlock {
  std::array<std::int16_t, kBlockVoxels> log_odds;
  /// Per-scan scratch: voxels already updated (hit or missed) by the scan numbered scan_stamp, so
  /// that each voxel is updated at most once per scan. Cleared lazily when a new scan first
  /// touches the block.
  std::array<std::uint64_t, kBlockVoxels / 64> scan_marks{};
  std::uint64_t scan_stamp = 0;
  /// Last update in which a voxel of this block changed state.
  std::uint64_t changed_update = 0;
  /// Voxels of this block classified occupied. A block with none cannot make a ball unsafe
  /// (unless unknown space counts as unsafe), so IsSafe answers for it without reading voxels.
  std::uint16_t occupied_voxels = 0;

  OccupancyBlock() { log_odds.fill(kUnknownLogOdds); }
};

/// What IntegrateScan did.
struct ScanIntegrationResult {
  Status status;                 ///< invalid_argument for a non-finite origin or max range <= 0
  std::uint64_t update = 0;      ///< the update number this scan got
  int points_hit = 0;            ///< returns within range (their voxel was a hit)
  int points_truncated = 0;      ///< rays beyond max range (free space only)
  int points_skipped = 0;        ///< non-finite, at the origin, or outside the representable grid
  std::int64_t voxels_hit = 0;   ///< voxel hit updates (each voxel at most once)
  std::int64_t voxels_missed = 0;///< voxel miss updates (each voxel at most once, never a hit voxel)
  int blocks_changed = 0;        ///< blocks with a voxel state change
  double duration_s = 0.0;       ///< 0 when no clock was given
};

/// First occupied voxel along a ray.
struct RaycastHit {
  bool hit = false;
  VoxelKey key;
  double distance_m = 0.0;  ///< distance from the origin to where the ray enters the voxel
};

class OccupancyMap {
 public:
  /// Throws std::invalid_argument with Validate()'s message when `options` are invalid.
  explicit OccupancyMap(const OccupancyOptions& options);
  OccupancyMap(const OccupancyMap&) = delete;
  OccupancyMap& operator=(const OccupancyMap&) = delete;

  [[nodiscard]] const OccupancyOptions& options() const { return options_; }
  [[nodiscard]] const VoxelGeometry& geometry() const { return geometry_; }
  [[nodiscard]] double resolution_m() const { return geometry_.resolution_m(); }

  // --- queries -------------------------------------------------------------------------------
  [[nodiscard]] VoxelState State(const VoxelKey& k) const;
  [[nodiscard]] VoxelState State(const Vec3d& p_W) const { return State(geometry_.KeyOf(p_W)); }
  /// Log-odds (natural units) of a known voxel; NaN when unknown.
  [[nodiscard]] double LogOdds(const VoxelKey& k) const;
  /// Occupancy probability; 0.5 when unknown.
  [[nodiscard]] double Probability(const VoxelKey& k) const;
  [[nodiscard]] VoxelState Classify(std::int16_t log_odds_units) const {
    if (log_odds_units == kUnknownLogOdds) return VoxelState::kUnknown;
    return log_odds_units >= occupied_units_ ? VoxelState::kOccupied : VoxelState::kFree;
  }

  /// True when no occupied voxel (and, if `unknown_is_unsafe`, no unknown voxel) intersects the
  /// ball of `radius_m` around p_W — the map inflated by the drone radius, queried lazily.
  [[nodiscard]] bool IsSafe(const Vec3d& p_W, double radius_m, bool unknown_is_unsafe = false) const;
  /// IsSafe at points every half voxel along a -> b (both ends included).
  [[nodiscard]] bool IsSegmentSafe(const Vec3d& a_W, const Vec3d& b_W, double radius_m,
                                   bool unknown_is_unsafe = false) const;

  /// First occupied voxel along origin + t * direction, t in [0, max_range_m]. The voxel holding
  /// the origin is skipped (a camera or drone inside an occupied voxel still sees out).
  /// `direction_W` need not be normalised but must be non-zero.
  [[nodiscard]] RaycastHit CastRay(const Vec3d& origin_W, const Vec3d& direction_W, double max_range_m) const;

  // --- change record -------------------------------------------------------------------------
  /// Number of the latest update (0 = none yet).
  [[nodiscard]] std::uint64_t update_counter() const { return update_counter_; }
  /// Appends to `out` (deduplicated, sorted) the blocks whose voxel states changed in updates
  /// after `since_update`. Returns false when the log no longer reaches back that far (the caller
  /// must then treat every block as changed).
  [[nodiscard]] bool ChangedBlocksSince(std::uint64_t since_update, std::vector<BlockKey>* out) const;

  // --- edits ---------------------------------------------------------------------------------
  /// Sets voxel states directly, as one update (free/occupied at the clamp limits, unknown
  /// erases). For hand-made maps in tests and for loading maps.
  void SetStates(const std::vector<std::pair<VoxelKey, VoxelState>>& states);

  // --- storage -------------------------------------------------------------------------------
  [[nodiscard]] const OccupancyBlock* FindBlock(const BlockKey& b) const { return blocks_.Find(b); }
  [[nodiscard]] std::size_t NumBlocks() const { return blocks_.size(); }
  [[nodiscard]] const BlockKey& BlockKeyAt(std::size_t i) const { return blocks_.KeyAt(i); }
  [[nodiscard]] std::size_t NumAllocatedVoxels() const { return blocks_.size() * kBlockVoxels; }
  /// Bytes held by the map (blocks, hash table, change log).
  [[nodiscard]] std::size_t MemoryBytes() const;

  /// Hit/miss/clamp/threshold in stored units (for fast readers).
  [[nodiscard]] std::int16_t occupied_units() const { return occupied_units_; }

 private:
  friend ScanIntegrationResult IntegrateScan(const Scan& scan, OccupancyMap* map, const Clock* clock);
  friend class OccupancyReader;

  OccupancyBlock* TouchBlock(const BlockKey& b, std::uint64_t update);
  void MarkChanged(OccupancyBlock* block, const BlockKey& b, std::uint64_t update);
  // A voxel of `block` went from state `before` to `after` (!= before) in `update`: its
  // occupied count and the change log follow.
  void NoteStateChange(OccupancyBlock* block, const BlockKey& b, std::uint64_t update, VoxelState before,
                       VoxelState after) {
    block->occupied_voxels = static_cast<std::uint16_t>(block->occupied_voxels + (after == VoxelState::kOccupied) -
                                                        (before == VoxelState::kOccupied));
    MarkChanged(block, b, update);
  }
  void FinishUpdate(std::uint64_t update);

  OccupancyOptions options_;
  VoxelGeometry geometry_;
  std::int16_t hit_units_;
  std::int16_t miss_units_;
  std::int16_t min_units_;
  std::int16_t max_units_;
  std::int16_t occupied_units_;
  BlockHashMap<OccupancyBlock> blocks_;
  std::uint64_t update_counter_ = 0;
  std::vector<std::pair<std::uint64_t, BlockKey>> change_log_;
  std::uint64_t log_horizon_ = 0;  ///< the log holds every change of updates > log_horizon_
};

/// Integrates one scan (Scan's doc gives the ray semantics): hits first, then Amanatides–Woo
/// traversal of each ray from the origin, each voxel updated at most once per scan and a voxel
/// hit by any point never also missed. `clock` (optional) times the call.
ScanIntegrationResult IntegrateScan(const Scan& scan, OccupancyMap* map, const Clock* clock = nullptr);

/// Cached read access for loops that walk neighbouring voxels: one hash lookup per block change.
class OccupancyReader {
 public:
  explicit OccupancyReader(const OccupancyMap& map) : map_(&map), blocks_(map.blocks_) {}
  [[nodiscard]] VoxelState State(const VoxelKey& k) {
    const OccupancyBlock* block = blocks_.Find(BlockOf(k));
    if (block == nullptr) return VoxelState::kUnknown;
    return map_->Classify(block->log_odds[LocalIndex(k)]);
  }
  /// The block, or nullptr when it was never observed.
  [[nodiscard]] const OccupancyBlock* Block(const BlockKey& b) { return blocks_.Find(b); }
  [[nodiscard]] const OccupancyMap& map() const { return *map_; }

 private:
  const OccupancyMap* map_;
  BlockHashMap<OccupancyBlock>::Cursor blocks_;
};

}  // namespace airhunt::map
