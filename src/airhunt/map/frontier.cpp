#include "airhunt/map/frontier.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace airhunt::map {

std::string FrontierOptions::Validate() const {
  const auto vec = [](const std::vector<double>& v) {
    std::ostringstream s;
    s << "[";
    for (std::size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
    s << "]";
    return s.str();
  };
  if (flight_volume_min_m.size() != 3) return "flight_volume_min_m = " + vec(flight_volume_min_m) + ": needs 3 values";
  if (flight_volume_max_m.size() != 3) return "flight_volume_max_m = " + vec(flight_volume_max_m) + ": needs 3 values";
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(flight_volume_min_m[i]) || !std::isfinite(flight_volume_max_m[i]) ||
        !(flight_volume_min_m[i] < flight_volume_max_m[i])) {
      return "flight_volume_min_m = " + vec(flight_volume_min_m) + ", flight_volume_max_m = " +
             vec(flight_volume_max_m) + ": need finite min < max on every axis";
    }
  }
  if (history_max_updates < 1) return "history_max_updates = " + std::to_string(history_max_updates) + ": must be >= 1";
  return "";
}

Aabb FrontierOptions::FlightVolume() const {
  return Aabb(Vec3d(flight_volume_min_m[0], flight_volume_min_m[1], flight_volume_min_m[2]),
              Vec3d(flight_volume_max_m[0], flight_volume_max_m[1], flight_volume_max_m[2]));
}

void VisitFields(FieldVisitor& v, FrontierOptions& o) {
  v.Field("flight_volume_min_m", &o.flight_volume_min_m, "flight volume lower corner (x, y, z) [m]");
  v.Field("flight_volume_max_m", &o.flight_volume_max_m, "flight volume upper corner (x, y, z) [m]");
  v.Field("history_max_updates", &o.history_max_updates, "map updates ChangesSince() reaches back");
}

FrontierTracker::FrontierTracker(const FrontierOptions& options) : options_(options) {
  if (const std::string why = options.Validate(); !why.empty()) {
    throw std::invalid_argument("FrontierOptions: " + why);
  }
  volume_ = options.FlightVolume();
}

std::vector<VoxelKey> FrontierTracker::Frontiers() const {
  std::vector<VoxelKey> out;
  out.reserve(num_frontiers_);
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    const FrontierBlock& fb = blocks_.BlockAt(i);
    for (int w = 0; w < kBlockVoxels / 64; ++w) {
      std::uint64_t bits = fb.bits[w];
      while (bits != 0) {
        const int bit = std::countr_zero(bits);
        bits &= bits - 1;
        out.push_back(VoxelOf(blocks_.KeyAt(i), w * 64 + bit));
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

FrontierDelta FrontierTracker::ChangesSince(std::uint64_t since_map_update) const {
  FrontierDelta delta;
  delta.complete = since_map_update >= history_horizon_;
  const auto it = std::upper_bound(events_.begin(), events_.end(), since_map_update,
                                   [](std::uint64_t u, const Event& e) { return u < e.update; });
  // Events of one voxel alternate (add, remove, add, ...): an odd count is a net change, in the
  // direction of the first event.
  struct Net {
    bool first_added;
    int count;
  };
  std::unordered_map<VoxelKey, Net, Index3Hash> net;
  for (auto e = it; e != events_.end(); ++e) {
    auto [pos, inserted] = net.try_emplace(e->key, Net{e->added, 0});
    ++pos->second.count;
  }
  for (const auto& [key, n] : net) {
    if (n.count % 2 == 0) continue;
    (n.first_added ? delta.added : delta.removed).push_back(key);
  }
  std::sort(delta.added.begin(), delta.added.end());
  std::sort(delta.removed.begin(), delta.removed.end());
  return delta;
}

void FrontierTracker::ExamineBlock(const OccupancyMap& map, const BlockKey& b, std::uint64_t update,
                                   FrontierUpdateResult* r) {
  ++r->blocks_examined;
  const OccupancyBlock* center = map.FindBlock(b);
  FrontierBlock fresh;
  if (center != nullptr) {
    // Neighbour blocks across each face: -x, +x, -y, +y, -z, +z (nullptr = all unknown).
    const OccupancyBlock* nb[6] = {
        map.FindBlock(b + BlockKey{-1, 0, 0}), map.FindBlock(b + BlockKey{1, 0, 0}),
        map.FindBlock(b + BlockKey{0, -1, 0}), map.FindBlock(b + BlockKey{0, 1, 0}),
        map.FindBlock(b + BlockKey{0, 0, -1}), map.FindBlock(b + BlockKey{0, 0, 1})};
    const std::int16_t occ = map.occupied_units();
    const auto unknown_at = [&](const OccupancyBlock* blk, int li) {
      return blk == nullptr || blk->log_odds[li] == kUnknownLogOdds;
    };
    const VoxelKey base{b.x * kBlockSize, b.y * kBlockSize, b.z * kBlockSize};
    const auto inside = [&](std::int32_t x, std::int32_t y, std::int32_t z) {
      return x >= volume_lo_.x && x <= volume_hi_.x && y >= volume_lo_.y && y <= volume_hi_.y &&
             z >= volume_lo_.z && z <= volume_hi_.z;
    };
    constexpr int kS = kBlockSize;
    constexpr int kL = kBlockSizeLog2;
    for (int lz = 0; lz < kS; ++lz) {
      for (int ly = 0; ly < kS; ++ly) {
        for (int lx = 0; lx < kS; ++lx) {
          const int li = lx | (ly << kL) | (lz << (2 * kL));
          const std::int16_t lo = center->log_odds[li];
          if (lo == kUnknownLogOdds || lo >= occ) continue;  // frontiers are known free
          const std::int32_t x = base.x + lx;
          const std::int32_t y = base.y + ly;
          const std::int32_t z = base.z + lz;
          if (!inside(x, y, z)) continue;
          const bool frontier =
              (inside(x - 1, y, z) && (lx > 0 ? unknown_at(center, li - 1) : unknown_at(nb[0], li + kS - 1))) ||
              (inside(x + 1, y, z) && (lx < kS - 1 ? unknown_at(center, li + 1) : unknown_at(nb[1], li - (kS - 1)))) ||
              (inside(x, y - 1, z) &&
               (ly > 0 ? unknown_at(center, li - kS) : unknown_at(nb[2], li + (kS - 1) * kS))) ||
              (inside(x, y + 1, z) &&
               (ly < kS - 1 ? unknown_at(center, li + kS) : unknown_at(nb[3], li - (kS - 1) * kS))) ||
              (inside(x, y, z - 1) &&
               (lz > 0 ? unknown_at(center, li - kS * kS) : unknown_at(nb[4], li + (kS - 1) * kS * kS))) ||
              (inside(x, y, z + 1) &&
               (lz < kS - 1 ? unknown_at(center, li + kS * kS) : unknown_at(nb[5], li - (kS - 1) * kS * kS)));
          if (frontier) fresh.bits[li >> 6] |= std::uint64_t{1} << (li & 63);
        }
      }
    }
  }
  FrontierBlock* stored = blocks_.Find(b);
  if (stored == nullptr) {
    bool any = false;
    for (std::uint64_t w : fresh.bits) any = any || w != 0;
    if (!any) return;
    stored = blocks_.FindOrCreate(b);
  }
  for (int w = 0; w < kBlockVoxels / 64; ++w) {
    std::uint64_t diff = stored->bits[w] ^ fresh.bits[w];
    while (diff != 0) {
      const int bit = std::countr_zero(diff);
      diff &= diff - 1;
      const bool added = (fresh.bits[w] >> bit) & 1U;
      events_.push_back(Event{update, VoxelOf(b, w * 64 + bit), added});
      if (added) {
        ++r->added;
        ++num_frontiers_;
      } else {
        ++r->removed;
        --num_frontiers_;
      }
    }
    stored->bits[w] = fresh.bits[w];
  }
}

FrontierUpdateResult FrontierTracker::Update(const OccupancyMap& map, const Clock* clock) {
  const double t0 = clock != nullptr ? clock->NowSeconds() : 0.0;
  FrontierUpdateResult r;
  if (initialised_ && map.resolution_m() != resolution_m_) {
    std::ostringstream s;
    s << "map resolution_m = " << map.resolution_m() << " differs from the tracked map's " << resolution_m_;
    r.status = InvalidArgument(s.str());
    return r;
  }
  if (!initialised_) {
    resolution_m_ = map.resolution_m();
    const double inv = 1.0 / resolution_m_;
    // Voxel i's centre (i + 0.5) r lies in [lo, hi] iff ceil(lo/r - 0.5) <= i <= floor(hi/r - 0.5).
    const auto lo = [&](double m) {
      return static_cast<std::int32_t>(std::clamp(std::ceil(m * inv - 0.5), -1.0 * kMaxCoordinate, kMaxCoordinate - 1.0));
    };
    const auto hi = [&](double m) {
      return static_cast<std::int32_t>(std::clamp(std::floor(m * inv - 0.5), -1.0 * kMaxCoordinate, kMaxCoordinate - 1.0));
    };
    volume_lo_ = {lo(volume_.min.x()), lo(volume_.min.y()), lo(volume_.min.z())};
    volume_hi_ = {hi(volume_.max.x()), hi(volume_.max.y()), hi(volume_.max.z())};
  }
  const std::uint64_t update = map.update_counter();
  std::vector<BlockKey> changed;
  const bool complete = initialised_ && map.ChangedBlocksSince(map_update_, &changed);
  std::vector<BlockKey> dirty;
  if (complete) {
    dirty.reserve(changed.size() * 7);
    for (const BlockKey& b : changed) {
      dirty.push_back(b);
      for (const BlockKey& d : {BlockKey{-1, 0, 0}, BlockKey{1, 0, 0}, BlockKey{0, -1, 0}, BlockKey{0, 1, 0},
                                BlockKey{0, 0, -1}, BlockKey{0, 0, 1}}) {
        dirty.push_back(b + d);
      }
    }
    std::sort(dirty.begin(), dirty.end());
    dirty.erase(std::unique(dirty.begin(), dirty.end()), dirty.end());
  } else {
    r.full_recompute = true;
    for (std::size_t i = 0; i < map.NumBlocks(); ++i) dirty.push_back(map.BlockKeyAt(i));
    // Blocks holding frontiers that the map no longer has cannot exist (map blocks are never
    // erased), but stored frontier blocks outside `dirty` must still be re-examined.
    for (std::size_t i = 0; i < blocks_.size(); ++i) dirty.push_back(blocks_.KeyAt(i));
    std::sort(dirty.begin(), dirty.end());
    dirty.erase(std::unique(dirty.begin(), dirty.end()), dirty.end());
  }
  for (const BlockKey& b : dirty) {
    if (IsPackable(b)) ExamineBlock(map, b, update, &r);
  }
  initialised_ = true;
  map_update_ = update;
  r.map_update = update;
  // Forget events older than the history window (bulk erase, amortised O(1) per event).
  if (update > static_cast<std::uint64_t>(options_.history_max_updates)) {
    const std::uint64_t horizon = update - static_cast<std::uint64_t>(options_.history_max_updates);
    const auto it = std::upper_bound(events_.begin(), events_.end(), horizon,
                                     [](std::uint64_t u, const Event& e) { return u < e.update; });
    const auto stale = static_cast<std::size_t>(it - events_.begin());
    if (stale > 0 && 2 * stale >= events_.size()) {
      events_.erase(events_.begin(), it);
      history_horizon_ = horizon;
    }
  }
  if (clock != nullptr) r.duration_s = clock->NowSeconds() - t0;
  return r;
}

}  // namespace airhunt::map
