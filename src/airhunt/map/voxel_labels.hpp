#pragma once
/// @file
/// VoxelLabels<T>: a sparse per-voxel label (T, 0 = none) stored in 8^3 blocks, with a cursor that
/// caches the last block it touched. For bookkeeping that is read voxel by voxel in spatially
/// coherent order — the frontier clusterer's cluster ownership and its region-growing visited
/// marks, read for the 26 neighbours of every grown voxel. A hash table keyed by voxel scatters
/// those neighbours over memory (its lookups were a quarter of the clusterer's time, mostly cache
/// misses); here 26 neighbours fall in one or a few blocks, found once per block by the cursor.
/// Memory: one block of kBlockVoxels labels per 8^3 region that holds a label now: a block is
/// freed when its last label returns to 0 (issue 23: the frontier clusterer's ownership blocks
/// piled up over a long episode), and setting 0 where no block exists creates none.

#include <array>
#include <cstddef>
#include <type_traits>

#include "airhunt/map/block_hash_map.hpp"
#include "airhunt/map/voxel_key.hpp"

namespace airhunt::map {

template <class T>
class VoxelLabels {
  static_assert(std::is_trivially_copyable_v<T>, "labels are plain values");

 public:
  struct Block {
    std::array<T, kBlockVoxels> labels{};
    std::size_t nonzero = 0;  // labels != T{}: the block is freed when this returns to 0
  };

  /// Reads and writes through a one-block cache. Valid while the VoxelLabels lives and is not
  /// Clear()ed; several cursors may read one VoxelLabels, but writes need the only cursor.
  class Cursor {
   public:
    explicit Cursor(VoxelLabels* labels) : labels_(labels), blocks_(labels->blocks_) {}

    /// The label of `k` (T{} when never set). Requires IsPackable(k).
    [[nodiscard]] T Get(const VoxelKey& k) { return LabelIn(blocks_.Find(BlockOf(k)), k); }
    /// Sets the label of `k`. Requires IsPackable(k).
    void Set(const VoxelKey& k, T label) {
      const BlockKey b = BlockOf(k);
      const bool clearing = label == T{};
      Block* block = blocks_.Find(b);
      if (block == nullptr) {
        if (clearing) return;  // already 0
        block = labels_->blocks_.FindOrCreate(b);
        blocks_.Forget();  // it cached the block as missing
      }
      T& slot = block->labels[static_cast<std::size_t>(LocalIndex(k))];
      const bool was_set = slot != T{};
      slot = label;
      if (!was_set && !clearing) ++block->nonzero;
      if (was_set && clearing && --block->nonzero == 0) {
        labels_->blocks_.Erase(b);
        blocks_.Forget();  // it cached the freed block
      }
    }

   private:
    VoxelLabels* labels_;
    typename BlockHashMap<Block>::Cursor blocks_;
  };

  /// The label of `k` (T{} when never set) without a cursor: one block lookup.
  [[nodiscard]] T Get(const VoxelKey& k) const { return IsPackable(k) ? LabelIn(blocks_.Find(BlockOf(k)), k) : T{}; }

  [[nodiscard]] std::size_t NumBlocks() const { return blocks_.size(); }
  [[nodiscard]] std::size_t MemoryBytes() const { return sizeof(*this) + blocks_.MemoryBytes(); }
  /// Frees every block (cursors made before become invalid).
  void Clear() { blocks_.Clear(); }

 private:
  // The label of `k` in `block` (nullptr: never created).
  [[nodiscard]] static T LabelIn(const Block* block, const VoxelKey& k) {
    return block == nullptr ? T{} : block->labels[static_cast<std::size_t>(LocalIndex(k))];
  }

  BlockHashMap<Block> blocks_;
};

}  // namespace airhunt::map
