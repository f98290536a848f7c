#include "airhunt/map/esdf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "airhunt/core/options.hpp"

namespace airhunt::map {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Felzenszwalb–Huttenlocher 1D squared-distance transform of f[0..n) (stride 1) into d.
// Entries equal to +inf hold no parabola and are skipped, so an all-inf line stays inf.
void Transform1d(const float* f, int n, float* d, int* v, float* z) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    const float fq = f[q] + static_cast<float>(q) * static_cast<float>(q);
    while (k >= 0) {
      const int p = v[k];
      const float s = (fq - (f[p] + static_cast<float>(p) * static_cast<float>(p))) / (2.0f * static_cast<float>(q - p));
      if (s > z[k]) {
        ++k;
        v[k] = q;
        z[k] = s;
        break;
      }
      --k;
    }
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
    }
    z[k + 1] = kInf;
  }
  if (k < 0) {
    std::fill(d, d + n, kInf);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < static_cast<float>(q)) ++j;
    const float dq = static_cast<float>(q - v[j]);
    d[q] = dq * dq + f[v[j]];
  }
}

}  // namespace

std::string EsdfOptions::Validate() const {
  for (const auto& [name, v] : {std::pair{"box_size_x_m", box_size_x_m}, std::pair{"box_size_y_m", box_size_y_m},
                                std::pair{"box_size_z_m", box_size_z_m}}) {
    if (!(v > 0.0 && v <= 500.0)) return FieldError(name, v, "must be in (0, 500]");
  }
  if (!(recenter_threshold_m >= 0.0 && std::isfinite(recenter_threshold_m))) {
    return FieldError("recenter_threshold_m", recenter_threshold_m, "must be finite and >= 0");
  }
  if (!(max_distance_m > 0.0 && std::isfinite(max_distance_m))) {
    return FieldError("max_distance_m", max_distance_m, "must be finite and > 0");
  }
  return "";
}

void VisitFields(FieldVisitor& v, EsdfOptions& o) {
  v.Field("box_size_x_m", &o.box_size_x_m, "ESDF box edge along x [m]");
  v.Field("box_size_y_m", &o.box_size_y_m, "ESDF box edge along y [m]");
  v.Field("box_size_z_m", &o.box_size_z_m, "ESDF box edge along z [m]");
  v.Field("recenter_threshold_m", &o.recenter_threshold_m, "drone offset from the box centre that moves the box [m]");
  v.Field("unknown_is_occupied", &o.unknown_is_occupied, "unknown voxels are obstacles (else free)");
  v.Field("max_distance_m", &o.max_distance_m, "distances are clamped to +- this [m]");
}

LocalEsdf::LocalEsdf(const EsdfOptions& options) : options_(options) {
  if (const std::string why = options.Validate(); !why.empty()) {
    throw std::invalid_argument("EsdfOptions: " + why);
  }
}

Aabb LocalEsdf::Box() const {
  const Vec3d lo(origin_.x * resolution_m_, origin_.y * resolution_m_, origin_.z * resolution_m_);
  return Aabb(lo, lo + Vec3d(dims_.x, dims_.y, dims_.z) * resolution_m_);
}

EsdfUpdateResult LocalEsdf::Update(const OccupancyMap& map, const Vec3d& p_drone_W, const Clock* clock) {
  const double t0 = clock != nullptr ? clock->NowSeconds() : 0.0;
  EsdfUpdateResult r;
  if (!map.geometry().IsRepresentable(p_drone_W)) {
    r.status = InvalidArgument("ESDF centre is not finite or outside the grid");
    return r;
  }
  const double res = map.resolution_m();
  const bool first = !valid_ || res != resolution_m_;
  bool move = first;
  if (!first) {
    const Vec3d offset = (p_drone_W - Box().Center()).cwiseAbs();
    move = (offset.array() > options_.recenter_threshold_m).any();
  }
  if (move) {
    resolution_m_ = res;
    dims_ = {std::max(2, static_cast<int>(std::ceil(options_.box_size_x_m / res))),
             std::max(2, static_cast<int>(std::ceil(options_.box_size_y_m / res))),
             std::max(2, static_cast<int>(std::ceil(options_.box_size_z_m / res)))};
    const VoxelKey c = map.geometry().KeyOf(p_drone_W);
    origin_ = {c.x - dims_.x / 2, c.y - dims_.y / 2, c.z - dims_.z / 2};
    r.box_moved = true;
  }
  bool recompute = move;
  if (!recompute) {
    std::vector<BlockKey> changed;
    if (!map.ChangedBlocksSince(map_update_, &changed)) {
      recompute = true;
    } else {
      const BlockKey lo = BlockOf(origin_);
      const BlockKey hi = BlockOf(origin_ + dims_ - Index3{1, 1, 1});
      for (const BlockKey& b : changed) {
        if (b.x >= lo.x && b.x <= hi.x && b.y >= lo.y && b.y <= hi.y && b.z >= lo.z && b.z <= hi.z) {
          ++r.changed_blocks_in_box;
        }
      }
      recompute = r.changed_blocks_in_box > 0;
    }
  }
  map_update_ = map.update_counter();
  if (recompute) {
    Recompute(map);
    r.recomputed = true;
  }
  valid_ = true;
  if (clock != nullptr) r.duration_s = clock->NowSeconds() - t0;
  return r;
}

void LocalEsdf::Recompute(const OccupancyMap& map) {
  const std::size_t n = static_cast<std::size_t>(dims_.x) * dims_.y * dims_.z;
  occupied_.assign(n, options_.unknown_is_occupied ? 1 : 0);
  // Copy states block by block: one hash lookup per block, not per voxel.
  const std::int16_t occ = map.occupied_units();
  const BlockKey blo = BlockOf(origin_);
  const BlockKey bhi = BlockOf(origin_ + dims_ - Index3{1, 1, 1});
  for (std::int32_t bz = blo.z; bz <= bhi.z; ++bz) {
    for (std::int32_t by = blo.y; by <= bhi.y; ++by) {
      for (std::int32_t bx = blo.x; bx <= bhi.x; ++bx) {
        const OccupancyBlock* block = map.FindBlock(BlockKey{bx, by, bz});
        if (block == nullptr) continue;  // all unknown: already filled
        const int x0 = std::max(0, bx * kBlockSize - origin_.x);
        const int x1 = std::min(dims_.x, (bx + 1) * kBlockSize - origin_.x);
        const int y0 = std::max(0, by * kBlockSize - origin_.y);
        const int y1 = std::min(dims_.y, (by + 1) * kBlockSize - origin_.y);
        const int z0 = std::max(0, bz * kBlockSize - origin_.z);
        const int z1 = std::min(dims_.z, (bz + 1) * kBlockSize - origin_.z);
        for (int z = z0; z < z1; ++z) {
          for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
              const std::int16_t lo = block->log_odds[LocalIndex(VoxelKey{origin_.x + x, origin_.y + y, origin_.z + z})];
              const bool is_occ = lo == kUnknownLogOdds ? options_.unknown_is_occupied : lo >= occ;
              occupied_[Linear(x, y, z)] = is_occ ? 1 : 0;
            }
          }
        }
      }
    }
  }

  pos_.resize(n);
  neg_.resize(n);
  distance_.resize(n);
  const int longest = std::max({dims_.x, dims_.y, dims_.z});
  line_out_.resize(static_cast<std::size_t>(longest));
  hull_v_.resize(static_cast<std::size_t>(longest));
  hull_z_.resize(static_cast<std::size_t>(longest) + 1);

  bool any_occupied = false;
  bool any_free = false;
  for (std::size_t i = 0; i < n; ++i) {
    const bool o = occupied_[i] != 0;
    any_occupied = any_occupied || o;
    any_free = any_free || !o;
    pos_[i] = o ? 0.0f : kInf;
    neg_[i] = o ? kInf : 0.0f;
  }

  // Separable transform. Along x the input is binary (0 or inf), so a forward and a backward
  // sweep give the exact 1D distance; y and z use the lower-envelope transform on lines gathered
  // kBatch at a time: adjacent x share cache lines, so one strided sweep feeds kBatch lines.
  constexpr int kBatch = 16;
  const auto sweep_x = [&](std::vector<float>& g) {
    for (int z = 0; z < dims_.z; ++z) {
      for (int y = 0; y < dims_.y; ++y) {
        float* row = &g[Linear(0, y, z)];
        float run = kInf;
        for (int x = 0; x < dims_.x; ++x) {
          run = row[x] == 0.0f ? 0.0f : run + 1.0f;
          row[x] = run;
        }
        run = kInf;
        for (int x = dims_.x - 1; x >= 0; --x) {
          run = row[x] == 0.0f ? 0.0f : std::min(run + 1.0f, row[x]);
          row[x] = run * run;
        }
      }
    }
  };
  batch_.resize(static_cast<std::size_t>(kBatch) * longest);
  // Transforms every line along an axis of length `len` and element stride `stride`; lines start
  // at x + outer * outer_stride for x in [0, dims_.x), outer in [0, n_outer).
  const auto pass = [&](std::vector<float>& g, int len, std::size_t stride, int n_outer, std::size_t outer_stride) {
    for (int outer = 0; outer < n_outer; ++outer) {
      for (int x0 = 0; x0 < dims_.x; x0 += kBatch) {
        const int nb = std::min(kBatch, dims_.x - x0);
        float* base = &g[static_cast<std::size_t>(x0) + outer * outer_stride];
        for (int j = 0; j < len; ++j) {
          const float* src = base + j * stride;
          for (int b = 0; b < nb; ++b) batch_[static_cast<std::size_t>(b) * len + j] = src[b];
        }
        for (int b = 0; b < nb; ++b) {
          float* line = &batch_[static_cast<std::size_t>(b) * len];
          Transform1d(line, len, line_out_.data(), hull_v_.data(), hull_z_.data());
          std::copy(line_out_.begin(), line_out_.begin() + len, line);
        }
        for (int j = 0; j < len; ++j) {
          float* dst = base + j * stride;
          for (int b = 0; b < nb; ++b) dst[b] = batch_[static_cast<std::size_t>(b) * len + j];
        }
      }
    }
  };
  const std::size_t sy = static_cast<std::size_t>(dims_.x);
  const std::size_t sz = static_cast<std::size_t>(dims_.x) * dims_.y;
  const auto transform = [&](std::vector<float>& g) {
    sweep_x(g);
    pass(g, dims_.y, sy, dims_.z, sz);  // y lines, one set per z slice
    pass(g, dims_.z, sz, dims_.y, sy);  // z lines, one set per y row
  };
  if (any_occupied) transform(pos_);
  // Inside distances only exist when some voxel is occupied and some is free. LiDAR maps with
  // unknown-as-free have thin occupied shells: most occupied voxels touch a free one (distance
  // exactly 1 voxel), and the few deeper ones are solved exactly by searching cubic shells around
  // them. Only when many voxels are deep (e.g. unknown-as-occupied) does the full transform pay.
  if (any_occupied && any_free) {
    deep_.clear();
    for (int z = 0; z < dims_.z; ++z) {
      for (int y = 0; y < dims_.y; ++y) {
        for (int x = 0; x < dims_.x; ++x) {
          const std::size_t i = Linear(x, y, z);
          if (occupied_[i] == 0) continue;
          const bool touches_free = (x > 0 && occupied_[i - 1] == 0) || (x + 1 < dims_.x && occupied_[i + 1] == 0) ||
                                    (y > 0 && occupied_[i - sy] == 0) || (y + 1 < dims_.y && occupied_[i + sy] == 0) ||
                                    (z > 0 && occupied_[i - sz] == 0) || (z + 1 < dims_.z && occupied_[i + sz] == 0);
          if (touches_free) {
            neg_[i] = 1.0f;
          } else {
            deep_.push_back(Index3{x, y, z});
          }
        }
      }
    }
    if (deep_.size() * 32 > n) {
      transform(neg_);
    } else {
      const int max_r = std::max({dims_.x, dims_.y, dims_.z});
      for (const Index3& c : deep_) {
        float best = kInf;
        for (int r = 2; r <= max_r && static_cast<float>(r - 1) * static_cast<float>(r - 1) < best; ++r) {
          // Shell r-1 (Chebyshev radius): every voxel on it is at least r-1 away.
          const int rr = r - 1;
          for (int dz = -rr; dz <= rr; ++dz) {
            const int z = c.z + dz;
            if (z < 0 || z >= dims_.z) continue;
            for (int dy = -rr; dy <= rr; ++dy) {
              const int y = c.y + dy;
              if (y < 0 || y >= dims_.y) continue;
              const bool full_row = dz == -rr || dz == rr || dy == -rr || dy == rr;
              for (int dx = -rr; dx <= rr; dx += full_row ? 1 : 2 * rr) {
                const int x = c.x + dx;
                if (x < 0 || x >= dims_.x || occupied_[Linear(x, y, z)] != 0) continue;
                best = std::min(best, static_cast<float>(dx * dx + dy * dy + dz * dz));
              }
            }
          }
        }
        neg_[Linear(c.x, c.y, c.z)] = best;
      }
    }
  }

  const auto half = static_cast<float>(0.5 * resolution_m_);
  const auto res = static_cast<float>(resolution_m_);
  const auto cap = static_cast<float>(options_.max_distance_m);
  for (std::size_t i = 0; i < n; ++i) {
    float d;
    if (occupied_[i] != 0) {
      d = neg_[i] == kInf ? -cap : -(std::sqrt(neg_[i]) * res - half);
    } else {
      d = pos_[i] == kInf ? cap : std::sqrt(pos_[i]) * res - half;
    }
    distance_[i] = std::clamp(d, -cap, cap);
  }
}

double LocalEsdf::VoxelDistance(const VoxelKey& k) const {
  if (!valid_ || !InBox(k)) return options_.max_distance_m;
  return distance_[Linear(k.x - origin_.x, k.y - origin_.y, k.z - origin_.z)];
}

EsdfSample LocalEsdf::Evaluate(const Vec3d& p_W) const {
  EsdfSample s;
  s.distance_m = options_.max_distance_m;
  if (!valid_) return s;
  // Continuous coordinate in units of voxels, 0 at the centre of the box's first voxel.
  const double inv = 1.0 / resolution_m_;
  const Vec3d u(p_W.x() * inv - origin_.x - 0.5, p_W.y() * inv - origin_.y - 0.5, p_W.z() * inv - origin_.z - 0.5);
  const Vec3d upper(dims_.x - 1, dims_.y - 1, dims_.z - 1);
  // Inside the box's voxel faces; within half a voxel of a face the interpolation weight is
  // clamped, so the value there is that of the outermost centres.
  if ((u.array() < -0.5).any() || (u.array() > upper.array() + 0.5).any() || !u.allFinite()) return s;
  s.in_box = true;
  int i0[3];
  double f[3];
  const int dims[3] = {dims_.x, dims_.y, dims_.z};
  for (int a = 0; a < 3; ++a) {
    i0[a] = std::clamp(static_cast<int>(std::floor(u[a])), 0, dims[a] - 2);
    f[a] = std::clamp(u[a] - i0[a], 0.0, 1.0);
  }
  double c[2][2][2];
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) c[dx][dy][dz] = distance_[Linear(i0[0] + dx, i0[1] + dy, i0[2] + dz)];
  const double fx = f[0];
  const double fy = f[1];
  const double fz = f[2];
  // Trilinear value and its analytic derivative.
  const double c00 = c[0][0][0] * (1 - fx) + c[1][0][0] * fx;
  const double c10 = c[0][1][0] * (1 - fx) + c[1][1][0] * fx;
  const double c01 = c[0][0][1] * (1 - fx) + c[1][0][1] * fx;
  const double c11 = c[0][1][1] * (1 - fx) + c[1][1][1] * fx;
  const double c0 = c00 * (1 - fy) + c10 * fy;
  const double c1 = c01 * (1 - fy) + c11 * fy;
  s.distance_m = c0 * (1 - fz) + c1 * fz;
  const double dzv = c1 - c0;
  const double dyv = (c10 - c00) * (1 - fz) + (c11 - c01) * fz;
  const double dx00 = c[1][0][0] - c[0][0][0];
  const double dx10 = c[1][1][0] - c[0][1][0];
  const double dx01 = c[1][0][1] - c[0][0][1];
  const double dx11 = c[1][1][1] - c[0][1][1];
  const double dxv = ((dx00 * (1 - fy) + dx10 * fy) * (1 - fz) + (dx01 * (1 - fy) + dx11 * fy) * fz);
  s.gradient = Vec3d(dxv, dyv, dzv) * inv;
  return s;
}

}  // namespace airhunt::map
