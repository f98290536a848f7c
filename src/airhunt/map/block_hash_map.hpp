#pragma once
/// @file
/// BlockHashMap<T>: block key -> heap-allocated block, the sparse storage behind every map layer
/// (in the style of voxblox/nvblox block layers). Open addressing with linear probing over packed
/// keys: a lookup is one mix, one or two probes of a 16-byte slot array, no node chasing — the
/// ray casters look up a block every few voxel steps, so std::unordered_map was too slow there.
/// Blocks never move once created (pointers stay valid until Clear()); blocks are never erased.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "airhunt/core/status.hpp"
#include "airhunt/map/voxel_key.hpp"

namespace airhunt::map {

template <class T>
class BlockHashMap {
 public:
  BlockHashMap() { slots_.assign(kInitialSlots, Slot{}); }
  BlockHashMap(const BlockHashMap&) = delete;
  BlockHashMap& operator=(const BlockHashMap&) = delete;
  BlockHashMap(BlockHashMap&&) noexcept = default;
  BlockHashMap& operator=(BlockHashMap&&) noexcept = default;

  /// The block at `k`, or nullptr when it was never created.
  [[nodiscard]] T* Find(const BlockKey& k) const {
    if (!IsPackable(k)) return nullptr;
    const std::uint64_t packed = PackIndex(k);
    std::size_t i = MixKey(packed) & (slots_.size() - 1);
    while (true) {
      const Slot& s = slots_[i];
      if (s.key == packed) return blocks_[s.index].get();
      if (s.key == kEmpty) return nullptr;
      i = (i + 1) & (slots_.size() - 1);
    }
  }

  /// The block at `k`, default-constructed first if absent. Requires IsPackable(k).
  T* FindOrCreate(const BlockKey& k, bool* created = nullptr) {
    AIRHUNT_CHECK(IsPackable(k));
    const std::uint64_t packed = PackIndex(k);
    std::size_t i = MixKey(packed) & (slots_.size() - 1);
    while (true) {
      Slot& s = slots_[i];
      if (s.key == packed) {
        if (created != nullptr) *created = false;
        return blocks_[s.index].get();
      }
      if (s.key == kEmpty) break;
      i = (i + 1) & (slots_.size() - 1);
    }
    if (created != nullptr) *created = true;
    blocks_.push_back(std::make_unique<T>());
    keys_.push_back(k);
    slots_[i] = Slot{packed, static_cast<std::uint32_t>(blocks_.size() - 1)};
    // Keep the load factor <= 1/2 so probe sequences stay short.
    if (2 * blocks_.size() > slots_.size()) Rehash(2 * slots_.size());
    return blocks_.back().get();
  }

  [[nodiscard]] std::size_t size() const { return blocks_.size(); }
  [[nodiscard]] bool empty() const { return blocks_.empty(); }

  /// Key and block of the i-th created block, i in [0, size()): creation order, stable.
  [[nodiscard]] const BlockKey& KeyAt(std::size_t i) const { return keys_[i]; }
  [[nodiscard]] T& BlockAt(std::size_t i) const { return *blocks_[i]; }

  /// Bytes held: blocks, slot table and bookkeeping (heap allocator overhead not included).
  [[nodiscard]] std::size_t MemoryBytes() const {
    return blocks_.size() * sizeof(T) + slots_.capacity() * sizeof(Slot) +
           blocks_.capacity() * sizeof(std::unique_ptr<T>) + keys_.capacity() * sizeof(BlockKey);
  }

  void Clear() {
    blocks_.clear();
    keys_.clear();
    slots_.assign(kInitialSlots, Slot{});
  }

 private:
  struct Slot {
    std::uint64_t key = kEmpty;
    std::uint32_t index = 0;
  };
  // Packed keys use 63 bits, so all-ones never collides with a real key.
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static constexpr std::size_t kInitialSlots = 64;

  void Rehash(std::size_t new_size) {
    std::vector<Slot> fresh(new_size, Slot{});
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      const std::uint64_t packed = PackIndex(keys_[b]);
      std::size_t i = MixKey(packed) & (new_size - 1);
      while (fresh[i].key != kEmpty) i = (i + 1) & (new_size - 1);
      fresh[i] = Slot{packed, static_cast<std::uint32_t>(b)};
    }
    slots_.swap(fresh);
  }

  std::vector<Slot> slots_;
  std::vector<std::unique_ptr<T>> blocks_;
  std::vector<BlockKey> keys_;
};

}  // namespace airhunt::map
