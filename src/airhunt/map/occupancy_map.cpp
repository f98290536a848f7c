#include "airhunt/map/occupancy_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "airhunt/core/options.hpp"
#include "airhunt/map/voxel_traversal.hpp"

namespace airhunt::map {
namespace {

double LogOddsOf(double p) { return std::log(p / (1.0 - p)); }

std::int16_t ToUnits(double log_odds) {
  return static_cast<std::int16_t>(std::lround(log_odds * kLogOddsUnitsPerLogOdds));
}

}  // namespace

std::string OccupancyOptions::Validate() const {
  if (!(resolution_m >= 0.01 && resolution_m <= 10.0)) return FieldError("resolution_m", resolution_m, "must be in [0.01, 10]");
  const auto open01 = [](double p) { return p > 0.0 && p < 1.0; };
  if (!open01(prob_hit) || prob_hit <= 0.5) return FieldError("prob_hit", prob_hit, "must be in (0.5, 1)");
  if (!open01(prob_miss) || prob_miss >= 0.5) return FieldError("prob_miss", prob_miss, "must be in (0, 0.5)");
  if (!open01(clamp_min_prob)) return FieldError("clamp_min_prob", clamp_min_prob, "must be in (0, 1)");
  if (!open01(clamp_max_prob)) return FieldError("clamp_max_prob", clamp_max_prob, "must be in (0, 1)");
  if (!open01(occupied_threshold_prob)) {
    return FieldError("occupied_threshold_prob", occupied_threshold_prob, "must be in (0, 1)");
  }
  if (!(clamp_min_prob < occupied_threshold_prob && occupied_threshold_prob < clamp_max_prob)) {
    return FieldError("occupied_threshold_prob", occupied_threshold_prob,
                 "must lie strictly between clamp_min_prob and clamp_max_prob");
  }
  // Stored as int16 thousandths: keep the clamp well inside the range (|log-odds| <= 30).
  if (std::abs(LogOddsOf(clamp_min_prob)) > 30.0) return FieldError("clamp_min_prob", clamp_min_prob, "too close to 0");
  if (std::abs(LogOddsOf(clamp_max_prob)) > 30.0) return FieldError("clamp_max_prob", clamp_max_prob, "too close to 1");
  if (early_stop_marked_voxels < 0) {
    return FieldError("early_stop_marked_voxels", early_stop_marked_voxels, "must be >= 0 (0 = trace every ray fully)");
  }
  if (change_log_max_updates < 1) return FieldError("change_log_max_updates", change_log_max_updates, "must be >= 1");
  return "";
}

void VisitFields(FieldVisitor& v, OccupancyOptions& o) {
  v.Field("resolution_m", &o.resolution_m, "voxel edge [m]");
  v.Field("prob_hit", &o.prob_hit, "occupancy probability of a voxel holding a return");
  v.Field("prob_miss", &o.prob_miss, "occupancy probability of a voxel a ray passed through");
  v.Field("clamp_min_prob", &o.clamp_min_prob, "lower clamp of the occupancy probability");
  v.Field("clamp_max_prob", &o.clamp_max_prob, "upper clamp of the occupancy probability");
  v.Field("occupied_threshold_prob", &o.occupied_threshold_prob, "known voxels at or above are occupied");
  v.Field("early_stop_marked_voxels", &o.early_stop_marked_voxels,
          "a ray stops after this many consecutive voxels the scan already updated; 0 = exact");
  v.Field("change_log_max_updates", &o.change_log_max_updates, "updates the change log reaches back");
}

OccupancyMap::OccupancyMap(const OccupancyOptions& options)
    : options_(options), geometry_(options.resolution_m) {
  if (const std::string why = options.Validate(); !why.empty()) {
    throw std::invalid_argument("OccupancyOptions: " + why);
  }
  hit_units_ = ToUnits(LogOddsOf(options.prob_hit));
  miss_units_ = ToUnits(LogOddsOf(options.prob_miss));
  min_units_ = ToUnits(LogOddsOf(options.clamp_min_prob));
  max_units_ = ToUnits(LogOddsOf(options.clamp_max_prob));
  occupied_units_ = ToUnits(LogOddsOf(options.occupied_threshold_prob));
}

VoxelState OccupancyMap::State(const VoxelKey& k) const {
  const OccupancyBlock* b = blocks_.Find(BlockOf(k));
  if (b == nullptr) return VoxelState::kUnknown;
  return Classify(b->log_odds[LocalIndex(k)]);
}

double OccupancyMap::LogOdds(const VoxelKey& k) const {
  const OccupancyBlock* b = blocks_.Find(BlockOf(k));
  if (b == nullptr || b->log_odds[LocalIndex(k)] == kUnknownLogOdds) return std::nan("");
  return b->log_odds[LocalIndex(k)] / kLogOddsUnitsPerLogOdds;
}

double OccupancyMap::Probability(const VoxelKey& k) const {
  const double l = LogOdds(k);
  if (std::isnan(l)) return 0.5;
  return 1.0 / (1.0 + std::exp(-l));
}

namespace {

// OccupancyMap::IsSafe through a caller's reader, so that the samples of a segment share its
// block cache.
bool IsBallSafe(OccupancyReader& reader, const Vec3d& p_W, double radius_m, bool unknown_is_unsafe) {
  const VoxelGeometry& geometry = reader.map().geometry();
  if (!geometry.IsRepresentable(p_W)) return false;
  const double r = std::max(0.0, radius_m);
  const VoxelKey lo = geometry.KeyOf(p_W - Vec3d::Constant(r));
  const VoxelKey hi = geometry.KeyOf(p_W + Vec3d::Constant(r));
  // The ball's box inside blocks that hold no occupied voxel: safe, whatever the voxels.
  if (!unknown_is_unsafe) {
    const BlockKey b_lo = BlockOf(lo);
    const BlockKey b_hi = BlockOf(hi);
    bool clean = true;
    for (std::int32_t z = b_lo.z; clean && z <= b_hi.z; ++z) {
      for (std::int32_t y = b_lo.y; clean && y <= b_hi.y; ++y) {
        for (std::int32_t x = b_lo.x; clean && x <= b_hi.x; ++x) {
          const OccupancyBlock* block = reader.Block(BlockKey{x, y, z});
          clean = block == nullptr || block->occupied_voxels == 0;
        }
      }
    }
    if (clean) return true;
  }
  const double res = geometry.resolution_m();
  const double r2 = r * r;
  // Squared distance from p to the voxel's box, per axis: the ball touches voxel (x, y, z) iff
  // gap_x^2 + gap_y^2 + gap_z^2 <= r^2. Per-axis tables keep the inner loop to a sum and a
  // lookup; on the stack up to 32 voxels per axis (radii up to ~15 voxels), else on the heap.
  constexpr int kStackSpan = 32;
  const int span[3] = {hi.x - lo.x + 1, hi.y - lo.y + 1, hi.z - lo.z + 1};
  const std::int32_t first[3] = {lo.x, lo.y, lo.z};
  double stack[3 * kStackSpan];
  std::vector<double> heap;
  double* table = stack;
  if (span[0] > kStackSpan || span[1] > kStackSpan || span[2] > kStackSpan) {
    heap.resize(static_cast<std::size_t>(span[0] + span[1] + span[2]));
    table = heap.data();
  }
  const double* gap2[3];
  for (int i = 0; i < 3; ++i) {
    gap2[i] = table;
    for (int j = 0; j < span[i]; ++j) {
      const double corner = (first[i] + j) * res;
      const double gap = std::max({corner - p_W[i], p_W[i] - (corner + res), 0.0});
      *table++ = gap * gap;
    }
  }
  for (std::int32_t z = lo.z; z <= hi.z; ++z) {
    const double gz = gap2[2][z - lo.z];
    if (gz > r2) continue;
    for (std::int32_t y = lo.y; y <= hi.y; ++y) {
      const double gyz = gz + gap2[1][y - lo.y];
      if (gyz > r2) continue;
      for (std::int32_t x = lo.x; x <= hi.x; ++x) {
        if (gyz + gap2[0][x - lo.x] > r2) continue;
        const VoxelState s = reader.State(VoxelKey{x, y, z});
        if (s == VoxelState::kOccupied || (unknown_is_unsafe && s == VoxelState::kUnknown)) return false;
      }
    }
  }
  return true;
}

}  // namespace

bool OccupancyMap::IsSafe(const Vec3d& p_W, double radius_m, bool unknown_is_unsafe) const {
  OccupancyReader reader(*this);
  return IsBallSafe(reader, p_W, radius_m, unknown_is_unsafe);
}

bool OccupancyMap::IsSegmentSafe(const Vec3d& a_W, const Vec3d& b_W, double radius_m,
                                 bool unknown_is_unsafe) const {
  const double len = (b_W - a_W).norm();
  if (!std::isfinite(len)) return false;
  const int n = std::max(1, static_cast<int>(std::ceil(len / (0.5 * geometry_.resolution_m()))));
  OccupancyReader reader(*this);
  for (int i = 0; i <= n; ++i) {
    const Vec3d p = a_W + (b_W - a_W) * (static_cast<double>(i) / n);
    if (!IsBallSafe(reader, p, radius_m, unknown_is_unsafe)) return false;
  }
  return true;
}

RaycastHit OccupancyMap::CastRay(const Vec3d& origin_W, const Vec3d& direction_W, double max_range_m) const {
  RaycastHit out;
  const double n = direction_W.norm();
  if (!(n > 0.0) || !std::isfinite(n) || !(max_range_m > 0.0)) return out;
  const Vec3d end_W = origin_W + direction_W * (max_range_m / n);
  if (!geometry_.IsRepresentable(origin_W) || !geometry_.IsRepresentable(end_W)) return out;
  const double inv = geometry_.inv_resolution();
  const VoxelKey start = geometry_.KeyOf(origin_W);
  const Vec3d a = origin_W * inv;
  const Vec3d b = end_W * inv;
  const Vec3d d = b - a;
  const double length_v = d.norm();
  // Walk in pieces: a block that does not exist holds no occupied voxel, so the walk jumps to
  // where the ray leaves it (outdoor maps are mostly unallocated sky and unexplored space).
  double t0 = 0.0;  // fraction of a -> b where the current piece starts
  BlockKey cached_key;
  const OccupancyBlock* cached = nullptr;
  bool cached_valid = false;
  while (t0 < 1.0) {
    const Vec3d piece_start = a + d * t0;
    double resume = 0.0;
    bool jumped = false;
    TraverseSegment(piece_start, b, /*include_end=*/true, [&](const VoxelKey& k, double t_local) {
      const double t = t0 + (1.0 - t0) * t_local;
      const BlockKey bk = BlockOf(k);
      if (!cached_valid || !(bk == cached_key)) {
        cached_key = bk;
        cached = blocks_.Find(bk);
        cached_valid = true;
      }
      if (cached == nullptr) {
        // Exit fraction of the block's box along a -> b (slab test on the exiting faces).
        double t_exit = 1.0;
        for (int i = 0; i < 3; ++i) {
          if (d[i] == 0.0) continue;
          const double lo = static_cast<double>(bk[i]) * kBlockSize;
          const double face = d[i] > 0.0 ? lo + kBlockSize : lo;
          t_exit = std::min(t_exit, (face - a[i]) / d[i]);
        }
        // Step a hair past the face (1e-6 voxel) so the next piece starts in the next block.
        resume = t_exit + 1e-6 / length_v;
        jumped = resume > t;  // a jump that does not advance would loop: keep walking instead
        return !jumped;
      }
      if (!(k == start) && Classify(cached->log_odds[LocalIndex(k)]) == VoxelState::kOccupied) {
        out.hit = true;
        out.key = k;
        out.distance_m = t * max_range_m;
        return false;
      }
      return true;
    });
    if (out.hit || !jumped) break;
    t0 = resume;
  }
  return out;
}

bool OccupancyMap::ChangedBlocksSince(std::uint64_t since_update, std::vector<BlockKey>* out) const {
  const std::size_t first_new = out->size();
  // The log is sorted by update number: binary search the first entry after since_update.
  const auto it = std::upper_bound(change_log_.begin(), change_log_.end(), since_update,
                                   [](std::uint64_t u, const auto& e) { return u < e.first; });
  for (auto e = it; e != change_log_.end(); ++e) out->push_back(e->second);
  std::sort(out->begin() + static_cast<std::ptrdiff_t>(first_new), out->end());
  out->erase(std::unique(out->begin() + static_cast<std::ptrdiff_t>(first_new), out->end()), out->end());
  return since_update >= log_horizon_;
}

void OccupancyMap::SetStates(const std::vector<std::pair<VoxelKey, VoxelState>>& states) {
  const std::uint64_t update = update_counter_ + 1;
  for (const auto& [k, s] : states) {
    AIRHUNT_CHECK(IsPackable(k));
    const BlockKey bk = BlockOf(k);
    OccupancyBlock* block = blocks_.FindOrCreate(bk);
    std::int16_t& lo = block->log_odds[LocalIndex(k)];
    const VoxelState before = Classify(lo);
    lo = s == VoxelState::kUnknown ? kUnknownLogOdds : (s == VoxelState::kFree ? min_units_ : max_units_);
    if (before != s) NoteStateChange(block, bk, update, before, s);
  }
  FinishUpdate(update);
}

std::size_t OccupancyMap::MemoryBytes() const {
  return sizeof(*this) + blocks_.MemoryBytes() + change_log_.capacity() * sizeof(change_log_[0]);
}

OccupancyBlock* OccupancyMap::TouchBlock(const BlockKey& b, std::uint64_t update) {
  OccupancyBlock* block = blocks_.FindOrCreate(b);
  if (block->scan_stamp != update) {
    block->scan_marks.fill(0);
    block->scan_stamp = update;
  }
  return block;
}

void OccupancyMap::MarkChanged(OccupancyBlock* block, const BlockKey& b, std::uint64_t update) {
  if (block->changed_update == update) return;
  block->changed_update = update;
  change_log_.emplace_back(update, b);
}

void OccupancyMap::FinishUpdate(std::uint64_t update) {
  update_counter_ = update;
  // Forget updates older than the window; erase in bulk (amortised O(1) per entry).
  if (update_counter_ > static_cast<std::uint64_t>(options_.change_log_max_updates)) {
    const std::uint64_t horizon = update_counter_ - static_cast<std::uint64_t>(options_.change_log_max_updates);
    const auto it = std::upper_bound(change_log_.begin(), change_log_.end(), horizon,
                                     [](std::uint64_t u, const auto& e) { return u < e.first; });
    const auto stale = static_cast<std::size_t>(it - change_log_.begin());
    if (stale > 0 && 2 * stale >= change_log_.size()) {
      change_log_.erase(change_log_.begin(), it);
      log_horizon_ = horizon;
    }
  }
}

ScanIntegrationResult IntegrateScan(const Scan& scan, OccupancyMap* map, const Clock* clock) {
  const double t0 = clock != nullptr ? clock->NowSeconds() : 0.0;
  ScanIntegrationResult result;
  const Vec3d origin_W = scan.origin_W.cast<double>();
  const VoxelGeometry& geo = map->geometry_;
  if (!geo.IsRepresentable(origin_W)) {
    result.status = InvalidArgument("scan origin is not finite or outside the grid");
    return result;
  }
  if (!(scan.max_range_m > 0.0f) || !std::isfinite(scan.max_range_m)) {
    std::ostringstream s;
    s << "scan max_range_m = " << scan.max_range_m << ": must be finite and > 0";
    result.status = InvalidArgument(s.str());
    return result;
  }
  const std::uint64_t update = map->update_counter_ + 1;
  result.update = update;
  const double inv = geo.inv_resolution();
  const Vec3d origin_v = origin_W * inv;
  const double max_range = scan.max_range_m;
  const std::size_t log_before = map->change_log_.size();

  // Cached block: the walk stays in one block for several steps, so most steps skip the hash.
  BlockKey cached_key;
  OccupancyBlock* cached = nullptr;
  const auto block_for = [&](const BlockKey& bk) {
    if (cached == nullptr || !(bk == cached_key)) {
      cached = map->TouchBlock(bk, update);
      cached_key = bk;
    }
    return cached;
  };

  const std::int16_t hit = map->hit_units_;
  const std::int16_t miss = map->miss_units_;
  const std::int16_t lo_min = map->min_units_;
  const std::int16_t lo_max = map->max_units_;

  // Classifies each point once: 0 skip, 1 return (hit), 2 truncated free ray.
  std::vector<std::uint8_t> kind(scan.points_W.size(), 0);

  // Pass 1: hits. Applying every hit before any miss makes "hit wins over miss" independent of
  // the order of points in the scan.
  for (std::size_t i = 0; i < scan.points_W.size(); ++i) {
    const Vec3d p_W = scan.points_W[i].cast<double>();
    const Vec3d d = p_W - origin_W;
    const double range = d.norm();
    if (!std::isfinite(range) || range < 1e-6) {
      ++result.points_skipped;
      continue;
    }
    if (range <= max_range) {
      if (!geo.IsRepresentable(p_W)) {
        ++result.points_skipped;
        continue;
      }
      kind[i] = 1;
      ++result.points_hit;
      const VoxelKey k = geo.KeyOf(p_W);
      const BlockKey bk = BlockOf(k);
      OccupancyBlock* block = block_for(bk);
      const int li = LocalIndex(k);
      const std::uint64_t bit = std::uint64_t{1} << (li & 63);
      if (block->scan_marks[li >> 6] & bit) continue;
      block->scan_marks[li >> 6] |= bit;
      std::int16_t& lo = block->log_odds[li];
      const std::int16_t before = lo;
      lo = lo == kUnknownLogOdds ? hit : static_cast<std::int16_t>(std::min<int>(lo + hit, lo_max));
      ++result.voxels_hit;
      if (const VoxelState b0 = map->Classify(before), b1 = map->Classify(lo); b0 != b1) {
        map->NoteStateChange(block, bk, update, b0, b1);
      }
    } else {
      const Vec3d end_W = origin_W + d * (max_range / range);
      if (!geo.IsRepresentable(end_W)) {
        ++result.points_skipped;
        continue;
      }
      kind[i] = 2;
      ++result.points_truncated;
    }
  }

  // Pass 2: misses along every ray, skipping voxels already updated in this scan. Rays are walked
  // from their end back to the sensor (Amanatides–Woo, specialised in place: coordinates in
  // registers, the block pointer re-fetched only when a step leaves the block). Walking backwards
  // lets a ray stop once it runs into voxels this scan already updated: rays converge on the
  // origin, so the rest of its way is (almost entirely) the way of the ray that got there first.
  std::int64_t missed = 0;
  const int stop_after = map->options_.early_stop_marked_voxels;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // One axis of the walk.
  struct Axis {
    std::int32_t c;
    std::int32_t step;
    std::int32_t left;
    std::int32_t wrap;  // local coordinate at which a step entered a new block
    double t_max;
    double t_delta;
  };
  const auto make_axis = [&](double a, double b) {
    Axis ax;
    ax.c = static_cast<std::int32_t>(std::floor(a));
    const auto e = static_cast<std::int32_t>(std::floor(b));
    const double d = b - a;
    if (e > ax.c) {
      ax = {ax.c, 1, e - ax.c, 0, 0.0, 1.0 / d};
      ax.t_max = (ax.c + 1.0 - a) * ax.t_delta;
    } else if (e < ax.c) {
      ax = {ax.c, -1, ax.c - e, kBlockMask, 0.0, -1.0 / d};
      ax.t_max = (a - ax.c) * ax.t_delta;
    } else {
      ax = {ax.c, 0, 0, -1, kInf, kInf};
    }
    return ax;
  };
  // Walks from voxel(a) to voxel(b) inclusive; `skip_first` leaves voxel(a) alone (a hit).
  const auto trace = [&](const Vec3d& a, const Vec3d& b, bool skip_first) {
    Axis x = make_axis(a.x(), b.x());
    Axis y = make_axis(a.y(), b.y());
    Axis z = make_axis(a.z(), b.z());
    std::int64_t remaining = std::int64_t{x.left} + y.left + z.left;
    BlockKey bk = BlockOf(VoxelKey{x.c, y.c, z.c});
    OccupancyBlock* block = block_for(bk);
    int run = 0;
    bool skip = skip_first;
    const auto advance = [&](Axis& ax) {
      ax.c += ax.step;
      ax.t_max = --ax.left == 0 ? kInf : ax.t_max + ax.t_delta;
      if ((ax.c & kBlockMask) == ax.wrap) {
        bk = BlockOf(VoxelKey{x.c, y.c, z.c});
        block = block_for(bk);
      }
    };
    while (true) {
      if (!skip) {
        const int li = (x.c & kBlockMask) | ((y.c & kBlockMask) << kBlockSizeLog2) |
                       ((z.c & kBlockMask) << (2 * kBlockSizeLog2));
        const int w = li >> 6;
        const std::uint64_t bit = std::uint64_t{1} << (li & 63);
        if (block->scan_marks[w] & bit) {
          if (++run == stop_after) return;
        } else {
          run = 0;
          block->scan_marks[w] |= bit;
          std::int16_t& lo = block->log_odds[li];
          const std::int16_t before = lo;
          lo = before == kUnknownLogOdds ? miss : static_cast<std::int16_t>(std::max<int>(before + miss, lo_min));
          ++missed;
          if (const VoxelState b0 = map->Classify(before), b1 = map->Classify(lo); b0 != b1) {
            map->NoteStateChange(block, bk, update, b0, b1);
          }
        }
      }
      skip = false;
      if (remaining-- == 0) return;
      if (x.t_max < y.t_max) {
        if (x.t_max < z.t_max) {
          advance(x);
        } else {
          advance(z);
        }
      } else if (y.t_max < z.t_max) {
        advance(y);
      } else {
        advance(z);
      }
    }
  };
  for (std::size_t i = 0; i < scan.points_W.size(); ++i) {
    if (kind[i] == 0) continue;
    const Vec3d p_W = scan.points_W[i].cast<double>();
    if (kind[i] == 1) {
      trace(p_W * inv, origin_v, /*skip_first=*/true);
    } else {
      const Vec3d d = p_W - origin_W;
      const Vec3d end_W = origin_W + d * (max_range / d.norm());
      trace(end_W * inv, origin_v, /*skip_first=*/false);
    }
  }
  result.voxels_missed = missed;
  result.blocks_changed = static_cast<int>(map->change_log_.size() - log_before);
  map->FinishUpdate(update);
  if (clock != nullptr) result.duration_s = clock->NowSeconds() - t0;
  return result;
}

}  // namespace airhunt::map
