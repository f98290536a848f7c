#pragma once
/// @file
/// Frontier voxels (paper §V-A, Yamauchi 1997): a frontier voxel is a known-free voxel with at
/// least one unknown 6-neighbour, where both the voxel's and that neighbour's centres lie inside
/// the flight volume (so the volume's own walls, floor and ceiling never look like frontiers).
///
/// FrontierTracker keeps the set incrementally: each Update() re-examines only the blocks the
/// occupancy map reports as changed since the last Update() plus their six face neighbours (a
/// state change on a block face changes the frontier status of the voxel across it), and records
/// every addition and removal so the planner can regrow only the clusters it touches.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/map/block_hash_map.hpp"
#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/map/voxel_key.hpp"

namespace airhunt::map {

struct FrontierOptions {
  /// Flight volume corners [m] (x, y, z). Default: a 750 m x 750 m x 60 m scene centred on the
  /// origin in x/y, from the ground (z = 0) up.
  std::vector<double> flight_volume_min_m = {-375.0, -375.0, 0.0};
  std::vector<double> flight_volume_max_m = {375.0, 375.0, 60.0};
  /// How many map updates ChangesSince() can reach back; older requests come back incomplete.
  int history_max_updates = 200;

  [[nodiscard]] std::string Validate() const;
  /// The flight volume as a box (requires Validate() == "").
  [[nodiscard]] Aabb FlightVolume() const;
};
void VisitFields(FieldVisitor& v, FrontierOptions& o);

struct FrontierUpdateResult {
  Status status;                 ///< invalid_argument when the map's resolution changed
  std::uint64_t map_update = 0;  ///< the map update the frontier set now reflects
  bool full_recompute = false;   ///< every block was examined (first call or change log too short)
  int blocks_examined = 0;
  int added = 0;
  int removed = 0;
  double duration_s = 0.0;  ///< 0 when no clock was given
};

/// Net change of the frontier set between two map updates.
struct FrontierDelta {
  std::vector<VoxelKey> added;    ///< frontiers now that were not then (sorted)
  std::vector<VoxelKey> removed;  ///< frontiers then that are not now (sorted)
  /// False when the history no longer reaches back that far: re-read Frontiers() instead.
  bool complete = true;
};

class FrontierTracker {
  struct FrontierBlock {
    std::array<std::uint64_t, kBlockVoxels / 64> bits{};
  };
  // Whether voxel `k` of `block` (nullptr: never created) is a frontier.
  [[nodiscard]] static bool IsSet(const FrontierBlock* block, const VoxelKey& k) {
    if (block == nullptr) return false;
    const int li = LocalIndex(k);
    return (block->bits[static_cast<std::size_t>(li >> 6)] >> (li & 63)) & 1U;
  }

 public:
  /// Throws std::invalid_argument with Validate()'s message when `options` are invalid.
  explicit FrontierTracker(const FrontierOptions& options);
  FrontierTracker(const FrontierTracker&) = delete;
  FrontierTracker& operator=(const FrontierTracker&) = delete;

  /// Brings the set up to date with `map` (always the same map object: the tracker follows its
  /// change log).
  FrontierUpdateResult Update(const OccupancyMap& map, const Clock* clock = nullptr);

  [[nodiscard]] bool IsFrontier(const VoxelKey& k) const { return IsSet(blocks_.Find(BlockOf(k)), k); }

  /// IsFrontier through a one-block cache, for spatially coherent reads (region growing). Valid
  /// until the tracker's next Update().
  class Reader {
   public:
    explicit Reader(const FrontierTracker& tracker) : blocks_(tracker.blocks_) {}
    [[nodiscard]] bool IsFrontier(const VoxelKey& k) { return IsSet(blocks_.Find(BlockOf(k)), k); }

   private:
    BlockHashMap<FrontierBlock>::Cursor blocks_;
  };

  [[nodiscard]] std::size_t NumFrontiers() const { return num_frontiers_; }
  /// All frontier voxels, sorted.
  [[nodiscard]] std::vector<VoxelKey> Frontiers() const;
  /// Net additions/removals after map update `since_map_update` up to the latest Update().
  [[nodiscard]] FrontierDelta ChangesSince(std::uint64_t since_map_update) const;
  /// The map update of the latest Update() (0 before the first).
  [[nodiscard]] std::uint64_t map_update() const { return map_update_; }
  [[nodiscard]] const FrontierOptions& options() const { return options_; }

 private:
  struct Event {
    std::uint64_t update;
    VoxelKey key;
    bool added;
  };

  void ExamineBlock(const OccupancyMap& map, const BlockKey& b, std::uint64_t update, FrontierUpdateResult* r);

  FrontierOptions options_;
  Aabb volume_;
  double resolution_m_ = 0.0;  // of the map followed (0 = none yet)
  VoxelKey volume_lo_;  // voxel keys whose centres lie in the flight volume
  VoxelKey volume_hi_;
  BlockHashMap<FrontierBlock> blocks_;
  std::size_t num_frontiers_ = 0;
  std::uint64_t map_update_ = 0;
  bool initialised_ = false;
  std::vector<Event> events_;
  std::uint64_t history_horizon_ = 0;  // events_ holds every change of updates > this
};

}  // namespace airhunt::map
