#pragma once
/// @file
/// Integer voxel and block coordinates, their packing into 64-bit keys, and the metric <-> grid
/// conversion shared by every layer of the map (occupancy, value, frontiers, visibility), so that a
/// key means the same voxel in all of them.
///
/// Voxel (i, j, k) covers [i r, (i+1) r) x [j r, (j+1) r) x [k r, (k+1) r) in the world frame W,
/// r = resolution. Blocks hold kBlockSize^3 voxels; block b holds voxels b*kBlockSize ..
/// b*kBlockSize + kBlockSize - 1 on each axis (floor division, also for negative coordinates).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>

#include "airhunt/core/geometry.hpp"

namespace airhunt::map {

/// An integer grid coordinate: a voxel key or a block key depending on context.
struct Index3 {
  std::int32_t x = 0;
  std::int32_t y = 0;
  std::int32_t z = 0;

  friend constexpr bool operator==(const Index3&, const Index3&) = default;
  /// Coordinate by axis (0 = x, 1 = y, 2 = z).
  constexpr std::int32_t operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }
  constexpr Index3 operator+(const Index3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  constexpr Index3 operator-(const Index3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  /// Lexicographic (z, y, x) order: the order of PackIndex, so sorted keys and sorted packs agree.
  friend constexpr bool operator<(const Index3& a, const Index3& b) {
    if (a.z != b.z) return a.z < b.z;
    if (a.y != b.y) return a.y < b.y;
    return a.x < b.x;
  }
};
using VoxelKey = Index3;
using BlockKey = Index3;

inline constexpr int kBlockSizeLog2 = 3;
/// Voxels per block edge. 8 keeps a block of int16 log-odds at 1 KiB (two pages hold many blocks)
/// and wastes little memory at the sparse fringe of a LiDAR sweep; 16^3 blocks (8 KiB) were
/// measured to allocate ~2.5x more memory for the same outdoor exploration.
inline constexpr int kBlockSize = 1 << kBlockSizeLog2;
inline constexpr int kBlockMask = kBlockSize - 1;
inline constexpr int kBlockVoxels = kBlockSize * kBlockSize * kBlockSize;

/// Packed keys hold 21 bits per axis: coordinates must lie in [-kMaxCoordinate, kMaxCoordinate).
inline constexpr std::int32_t kMaxCoordinate = 1 << 20;

[[nodiscard]] constexpr bool IsPackable(const Index3& k) {
  return k.x >= -kMaxCoordinate && k.x < kMaxCoordinate && k.y >= -kMaxCoordinate &&
         k.y < kMaxCoordinate && k.z >= -kMaxCoordinate && k.z < kMaxCoordinate;
}

/// Packs a coordinate into 63 bits, z-major then y then x, so packed order == Index3 order.
/// Requires IsPackable(k).
[[nodiscard]] constexpr std::uint64_t PackIndex(const Index3& k) {
  const auto bias = [](std::int32_t v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(v) + kMaxCoordinate);
  };
  return (bias(k.z) << 42) | (bias(k.y) << 21) | bias(k.x);
}

[[nodiscard]] constexpr Index3 UnpackIndex(std::uint64_t p) {
  constexpr std::uint64_t kMask = (std::uint64_t{1} << 21) - 1;
  const auto unbias = [](std::uint64_t v) {
    return static_cast<std::int32_t>(static_cast<std::int64_t>(v) - kMaxCoordinate);
  };
  return {unbias(p & kMask), unbias((p >> 21) & kMask), unbias((p >> 42) & kMask)};
}

/// Block holding voxel `v` (floor division; arithmetic shift is floor for negatives in C++20).
[[nodiscard]] constexpr BlockKey BlockOf(const VoxelKey& v) {
  return {v.x >> kBlockSizeLog2, v.y >> kBlockSizeLog2, v.z >> kBlockSizeLog2};
}

/// Linear index of voxel `v` inside its block, x fastest: in [0, kBlockVoxels).
[[nodiscard]] constexpr int LocalIndex(const VoxelKey& v) {
  return (v.x & kBlockMask) | ((v.y & kBlockMask) << kBlockSizeLog2) |
         ((v.z & kBlockMask) << (2 * kBlockSizeLog2));
}

/// The voxel at linear index `local` (as LocalIndex) of block `b`.
[[nodiscard]] constexpr VoxelKey VoxelOf(const BlockKey& b, int local) {
  return {(b.x << kBlockSizeLog2) | (local & kBlockMask),
          (b.y << kBlockSizeLog2) | ((local >> kBlockSizeLog2) & kBlockMask),
          (b.z << kBlockSizeLog2) | ((local >> (2 * kBlockSizeLog2)) & kBlockMask)};
}

/// A fast 64-bit mixer for packed keys (hash tables with power-of-two sizes need the high bits
/// spread into the low ones).
[[nodiscard]] constexpr std::uint64_t MixKey(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xFF51AFD7ED558CCDULL;
  x ^= x >> 33;
  return x;
}

struct Index3Hash {
  std::size_t operator()(const Index3& k) const { return MixKey(PackIndex(k)); }
};

/// Metric <-> voxel conversion at one resolution.
class VoxelGeometry {
 public:
  explicit VoxelGeometry(double resolution_m) : resolution_m_(resolution_m), inv_resolution_(1.0 / resolution_m) {}

  [[nodiscard]] double resolution_m() const { return resolution_m_; }
  [[nodiscard]] double inv_resolution() const { return inv_resolution_; }
  [[nodiscard]] double block_size_m() const { return resolution_m_ * kBlockSize; }

  /// The voxel containing p_W (points on a face belong to the voxel on the + side).
  [[nodiscard]] VoxelKey KeyOf(const Vec3d& p_W) const {
    return {static_cast<std::int32_t>(std::floor(p_W.x() * inv_resolution_)),
            static_cast<std::int32_t>(std::floor(p_W.y() * inv_resolution_)),
            static_cast<std::int32_t>(std::floor(p_W.z() * inv_resolution_))};
  }
  /// False for NaN/inf or points whose key would not pack.
  [[nodiscard]] bool IsRepresentable(const Vec3d& p_W) const {
    const double limit = (kMaxCoordinate - 1) * resolution_m_;
    return std::isfinite(p_W.x()) && std::isfinite(p_W.y()) && std::isfinite(p_W.z()) &&
           std::abs(p_W.x()) < limit && std::abs(p_W.y()) < limit && std::abs(p_W.z()) < limit;
  }
  [[nodiscard]] Vec3d Center(const VoxelKey& k) const {
    return {(k.x + 0.5) * resolution_m_, (k.y + 0.5) * resolution_m_, (k.z + 0.5) * resolution_m_};
  }
  /// Lowest corner of voxel k.
  [[nodiscard]] Vec3d Corner(const VoxelKey& k) const {
    return {k.x * resolution_m_, k.y * resolution_m_, k.z * resolution_m_};
  }

 private:
  double resolution_m_;
  double inv_resolution_;
};

}  // namespace airhunt::map
