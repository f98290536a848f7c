#pragma once
/// @file
/// BlockHashMap<T>: block key -> heap-allocated block, the sparse storage behind every map layer
/// (in the style of voxblox/nvblox block layers). The index is a PackedKeyMap (open addressing
/// with linear probing over packed keys): a lookup is one mix, one or two probes of a 16-byte
/// slot array, no node chasing — the ray casters look up a block every few voxel steps, so
/// std::unordered_map was too slow there.
/// Blocks never move once created (pointers stay valid until Clear() or their own Erase()). Only
/// VoxelLabels erases blocks (its labels' blocks are freed when they empty again); the map
/// layers never do, so their KeyAt() order stays the creation order.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "airhunt/core/status.hpp"
#include "airhunt/map/packed_key_map.hpp"
#include "airhunt/map/voxel_key.hpp"

namespace airhunt::map {

template <class T>
class BlockHashMap {
 public:
  BlockHashMap() = default;
  BlockHashMap(const BlockHashMap&) = delete;
  BlockHashMap& operator=(const BlockHashMap&) = delete;
  BlockHashMap(BlockHashMap&&) noexcept = default;
  BlockHashMap& operator=(BlockHashMap&&) noexcept = default;

  /// The block at `k`, or nullptr when it was never created.
  [[nodiscard]] T* Find(const BlockKey& k) const {
    if (!IsPackable(k)) return nullptr;
    const std::uint64_t* index = index_.Find(PackIndex(k));
    return index != nullptr ? blocks_[*index].get() : nullptr;
  }

  /// The block at `k`, default-constructed first if absent. Requires IsPackable(k).
  T* FindOrCreate(const BlockKey& k, bool* created = nullptr) {
    AIRHUNT_CHECK(IsPackable(k));
    const std::uint64_t packed = PackIndex(k);
    const std::uint64_t* index = index_.Find(packed);
    if (created != nullptr) *created = index == nullptr;
    if (index != nullptr) return blocks_[*index].get();
    blocks_.push_back(std::make_unique<T>());
    keys_.push_back(k);
    index_.Set(packed, blocks_.size() - 1);
    return blocks_.back().get();
  }

  /// Find() through a one-block cache, for spatially coherent reads (ray walks, region growing,
  /// the voxels of a cluster): consecutive keys in one block cost one comparison. The cached
  /// answer goes stale when the block is created after it was found missing: Forget() then.
  class Cursor {
   public:
    explicit Cursor(const BlockHashMap& map) : map_(&map) {}
    [[nodiscard]] T* Find(const BlockKey& k) {
      if (!(valid_ && k == key_)) {
        key_ = k;
        block_ = map_->Find(k);
        valid_ = true;
      }
      return block_;
    }
    void Forget() { valid_ = false; }

   private:
    const BlockHashMap* map_;
    BlockKey key_;
    T* block_ = nullptr;
    bool valid_ = false;
  };

  [[nodiscard]] std::size_t size() const { return blocks_.size(); }
  [[nodiscard]] bool empty() const { return blocks_.empty(); }

  /// Key and block of the i-th created block, i in [0, size()): creation order, stable.
  [[nodiscard]] const BlockKey& KeyAt(std::size_t i) const { return keys_[i]; }
  [[nodiscard]] T& BlockAt(std::size_t i) const { return *blocks_[i]; }

  /// Bytes held: blocks, slot table and bookkeeping (heap allocator overhead not included).
  [[nodiscard]] std::size_t MemoryBytes() const {
    return blocks_.size() * sizeof(T) + index_.MemoryBytes() + blocks_.capacity() * sizeof(std::unique_ptr<T>) +
           keys_.capacity() * sizeof(BlockKey);
  }

  /// Frees the block at `k`; returns whether it existed. The last block takes its index
  /// (KeyAt/BlockAt indices change; other blocks' pointers stay valid); cursors that cached `k`
  /// must Forget().
  bool Erase(const BlockKey& k) {
    if (!IsPackable(k)) return false;
    const std::uint64_t packed = PackIndex(k);
    const std::uint64_t* found = index_.Find(packed);
    if (found == nullptr) return false;
    const std::size_t i = static_cast<std::size_t>(*found);
    const std::size_t last = blocks_.size() - 1;
    if (i != last) {
      blocks_[i] = std::move(blocks_[last]);
      keys_[i] = keys_[last];
      index_.Set(PackIndex(keys_[i]), i);
    }
    blocks_.pop_back();
    keys_.pop_back();
    index_.Erase(packed);
    return true;
  }

  void Clear() {
    blocks_.clear();
    keys_.clear();
    index_.Clear();
  }

 private:
  PackedKeyMap index_;  // packed block key -> index into blocks_ / keys_
  std::vector<std::unique_ptr<T>> blocks_;
  std::vector<BlockKey> keys_;
};

}  // namespace airhunt::map
