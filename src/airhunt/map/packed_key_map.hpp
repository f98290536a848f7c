#pragma once
/// @file
/// PackedKeyMap: packed voxel or block key (PackIndex) -> 64-bit value, open addressing with
/// linear probing in one flat array: BlockHashMap's index (std::unordered_map's node per entry
/// was too slow for the ray casters' block lookups). Per-voxel bookkeeping read in spatial order
/// belongs in VoxelLabels (blocks), not here: hashed voxel keys scatter neighbours over memory.
/// Erasure shifts the following entries of the probe run back (no tombstones), so lookups stay
/// short however many entries come and go.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "airhunt/map/voxel_key.hpp"

namespace airhunt::map {

class PackedKeyMap {
 public:
  PackedKeyMap() { slots_.assign(kInitialSlots, Slot{}); }

  /// The value stored under `packed`, or nullptr.
  [[nodiscard]] const std::uint64_t* Find(std::uint64_t packed) const {
    for (std::size_t i = Home(packed);; i = Next(i)) {
      const Slot& s = slots_[i];
      if (s.key == packed) return &s.value;
      if (s.key == kEmpty) return nullptr;
    }
  }
  [[nodiscard]] bool Contains(std::uint64_t packed) const { return Find(packed) != nullptr; }
  /// The value under `packed`, `absent` when there is none.
  [[nodiscard]] std::uint64_t Get(std::uint64_t packed, std::uint64_t absent = 0) const {
    const std::uint64_t* v = Find(packed);
    return v != nullptr ? *v : absent;
  }

  /// Stores `value` under `packed` (replacing what was there). Returns true when the key is new.
  bool Set(std::uint64_t packed, std::uint64_t value) {
    std::size_t i = Home(packed);
    for (; slots_[i].key != kEmpty; i = Next(i)) {
      if (slots_[i].key == packed) {
        slots_[i].value = value;
        return false;
      }
    }
    slots_[i] = Slot{packed, value};
    ++size_;
    // Load factor <= 1/2 keeps probe runs short.
    if (2 * size_ > slots_.size()) Rehash(2 * slots_.size());
    return true;
  }

  /// Removes `packed`; returns whether it was there.
  bool Erase(std::uint64_t packed) {
    std::size_t hole = Home(packed);
    while (slots_[hole].key != packed) {
      if (slots_[hole].key == kEmpty) return false;
      hole = Next(hole);
    }
    // Backward-shift deletion: move later entries of the run into the hole when their home slot
    // does not lie cyclically in (hole, j].
    for (std::size_t j = Next(hole); slots_[j].key != kEmpty; j = Next(j)) {
      const std::size_t home = Home(slots_[j].key);
      const bool home_in_gap = hole <= j ? (hole < home && home <= j) : (hole < home || home <= j);
      if (!home_in_gap) {
        slots_[hole] = slots_[j];
        hole = j;
      }
    }
    slots_[hole] = Slot{};
    --size_;
    return true;
  }

  void Clear() {
    slots_.assign(kInitialSlots, Slot{});
    size_ = 0;
  }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  /// Bytes of the slot table.
  [[nodiscard]] std::size_t MemoryBytes() const { return slots_.capacity() * sizeof(Slot); }

 private:
  struct Slot {
    std::uint64_t key = kEmpty;
    std::uint64_t value = 0;
  };
  // Packed keys use 63 bits, so all-ones never collides with a real key.
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static constexpr std::size_t kInitialSlots = 64;

  [[nodiscard]] std::size_t Home(std::uint64_t packed) const { return MixKey(packed) & (slots_.size() - 1); }
  [[nodiscard]] std::size_t Next(std::size_t i) const { return (i + 1) & (slots_.size() - 1); }

  void Rehash(std::size_t new_size) {
    std::vector<Slot> old(new_size, Slot{});
    old.swap(slots_);
    for (const Slot& s : old) {
      if (s.key == kEmpty) continue;
      std::size_t i = Home(s.key);
      while (slots_[i].key != kEmpty) i = Next(i);
      slots_[i] = s;
    }
  }

  std::vector<Slot> slots_;
  std::size_t size_ = 0;
};

}  // namespace airhunt::map
