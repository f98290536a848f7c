#include "airhunt/map/value_map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "airhunt/core/options.hpp"

namespace airhunt::map {
std::string ValueMapOptions::Validate() const {
  if (voxel_factor != 1 && voxel_factor != 2 && voxel_factor != 4 && voxel_factor != 8) {
    return FieldError("voxel_factor", voxel_factor, "must be 1, 2, 4 or 8");
  }
  if (occlusion_rays_x < 1 || occlusion_rays_x > 4096) return FieldError("occlusion_rays_x", occlusion_rays_x, "must be in [1, 4096]");
  if (occlusion_rays_y < 1 || occlusion_rays_y > 4096) return FieldError("occlusion_rays_y", occlusion_rays_y, "must be in [1, 4096]");
  if (!(occlusion_margin_voxels >= 0.0 && occlusion_margin_voxels <= 100.0)) {
    return FieldError("occlusion_margin_voxels", occlusion_margin_voxels, "must be in [0, 100]");
  }
  if (!(unobserved_value >= 0.0 && unobserved_value <= 1.0)) return FieldError("unobserved_value", unobserved_value, "must be in [0, 1]");
  return "";
}

void VisitFields(FieldVisitor& v, ValueMapOptions& o) {
  v.Field("voxel_factor", &o.voxel_factor, "value voxel edge in occupancy voxels: 1, 2, 4 or 8");
  v.Enum("occlusion", &o.occlusion, {{"occupancy", ValueOcclusion::kOccupancy}, {"depth", ValueOcclusion::kDepth}},
         "what hides voxels from a keyframe: rays through the occupancy map, or the keyframe's depth image");
  v.Field("occlusion_rays_x", &o.occlusion_rays_x, "occlusion ray grid columns");
  v.Field("occlusion_rays_y", &o.occlusion_rays_y, "occlusion ray grid rows");
  v.Field("occlusion_margin_voxels", &o.occlusion_margin_voxels, "visible depth beyond the first occupied entry [voxels]");
  v.Field("update_unknown_voxels", &o.update_unknown_voxels, "give values to voxels the occupancy map never observed");
  v.Field("unobserved_value", &o.unobserved_value, "value reported where confidence is 0");
}

ValueMap::ValueMap(const ValueMapOptions& options, double resolution_m)
    : options_(options),
      geometry_(resolution_m > 0 ? resolution_m : 1.0),
      factor_log2_(options.voxel_factor >= 8 ? 3 : options.voxel_factor >= 4 ? 2 : options.voxel_factor >= 2 ? 1 : 0),
      storage_(geometry_.resolution_m() * (1 << factor_log2_)) {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("ValueMapOptions: " + why);
  if (!(resolution_m >= 0.01 && resolution_m <= 10.0)) {
    throw std::invalid_argument(FieldError("ValueMap resolution_m", resolution_m, "must be in [0.01, 10]"));
  }
}

ValueVoxel ValueMap::At(const VoxelKey& k) const {
  const VoxelKey s = StorageKey(k);
  return Stored(blocks_.Find(BlockOf(s)), s);
}

ValueUpdateResult ValueMap::Update(const ValueObservation& obs, const OccupancyMap& occupancy, const Clock* clock) {
  const double t0 = clock != nullptr ? clock->NowSeconds() : 0.0;
  ValueUpdateResult r;
  if (occupancy.resolution_m() != geometry_.resolution_m()) {
    r.status = InvalidArgument(FieldError("occupancy resolution_m", occupancy.resolution_m(), "differs from the value map's"));
    return r;
  }
  if (!(obs.value >= 0.0 && obs.value <= 1.0)) {
    r.status = InvalidArgument(FieldError("value", obs.value, "must be in [0, 1]"));
    return r;
  }
  if (!(obs.d_max_m > 0.0 && obs.d_max_m <= 1000.0)) {
    r.status = InvalidArgument(FieldError("d_max_m", obs.d_max_m, "must be in (0, 1000]"));
    return r;
  }
  if (const std::string why = obs.camera.Validate(); !why.empty()) {
    r.status = InvalidArgument("camera: " + why);
    return r;
  }
  const Mat3d R_WC = obs.X_WC.linear();
  const Vec3d p_WC = obs.X_WC.translation();
  if (!R_WC.allFinite() || !geometry_.IsRepresentable(p_WC) ||
      (R_WC.transpose() * R_WC - Mat3d::Identity()).cwiseAbs().maxCoeff() > 1e-6) {
    r.status = InvalidArgument("X_WC must be a finite rigid transform (orthonormal rotation)");
    return r;
  }
  const PinholeCamera& cam = obs.camera;
  const bool by_depth = options_.occlusion == ValueOcclusion::kDepth;
  if (by_depth && obs.depth_m.size() != static_cast<std::size_t>(cam.width) * static_cast<std::size_t>(cam.height)) {
    r.status = InvalidArgument(fmt::format("depth_m has {} pixels, the camera {} x {}: occlusion 'depth' needs the "
                                           "keyframe's depth image",
                                           obs.depth_m.size(), cam.width, cam.height));
    return r;
  }
  const double res = storage_.resolution_m();
  const double d_max = obs.d_max_m;

  // 1. Occlusion depth per grid cell: where the cell's central ray enters its first occupied voxel
  // (occupancy), or the keyframe's own depth image (depth: nothing to cast).
  const int gx = by_depth ? cam.width : options_.occlusion_rays_x;
  const int gy = by_depth ? cam.height : options_.occlusion_rays_y;
  const double margin = options_.occlusion_margin_voxels * res;
  if (!by_depth) {
    depth_.assign(static_cast<std::size_t>(gx) * gy, std::numeric_limits<float>::infinity());
    for (int j = 0; j < gy; ++j) {
      for (int i = 0; i < gx; ++i) {
        const double u = (i + 0.5) * cam.width / gx;
        const double v = (j + 0.5) * cam.height / gy;
        const Vec3d dir_W = R_WC * cam.RayThroughPixel(u, v).normalized();
        const RaycastHit hit = occupancy.CastRay(p_WC, dir_W, d_max + margin);
        if (hit.hit) depth_[static_cast<std::size_t>(j) * gx + i] = static_cast<float>(hit.distance_m);
      }
    }
    r.occlusion_rays = gx * gy;
  }

  // 2. Bounding box of the frustum truncated at d_max: the camera centre plus points at d_max
  // along a grid of image directions (the far cap bulges between the corners).
  Aabb box;
  box.Extend(p_WC);
  constexpr int kSamples = 6;
  for (int j = 0; j <= kSamples; ++j) {
    for (int i = 0; i <= kSamples; ++i) {
      const Vec3d dir = cam.RayThroughPixel(cam.width * static_cast<double>(i) / kSamples,
                                            cam.height * static_cast<double>(j) / kSamples).normalized();
      box.Extend(p_WC + R_WC * dir * d_max);
    }
  }
  const VoxelKey lo = storage_.KeyOf(box.min - Vec3d::Constant(res));
  const VoxelKey hi = storage_.KeyOf(box.max + Vec3d::Constant(res));
  if (!IsPackable(lo) || !IsPackable(hi)) {
    r.status = InvalidArgument("frustum leaves the representable grid");
    return r;
  }

  // 3. Every voxel centre in the box: transform into C incrementally along x (one add per voxel),
  // test range and image bounds, then occlusion, then fuse.
  const Mat3d R_CW = R_WC.transpose();
  const Vec3d step_C = R_CW.col(0) * res;
  const double d_max2 = d_max * d_max;
  const double inv_d_max = 1.0 / d_max;
  const float vi = static_cast<float>(obs.value);
  const double cell_u = gx / static_cast<double>(cam.width);
  const double cell_v = gy / static_cast<double>(cam.height);
  OccupancyReader reader(occupancy);
  BlockKey cached_key;
  ValueBlock* cached = nullptr;
  for (std::int32_t z = lo.z; z <= hi.z; ++z) {
    for (std::int32_t y = lo.y; y <= hi.y; ++y) {
      Vec3d p_C = R_CW * (storage_.Center(VoxelKey{lo.x, y, z}) - p_WC);
      for (std::int32_t x = lo.x; x <= hi.x; ++x, p_C += step_C) {
        if (p_C.z() <= 0.0) continue;
        const double d2 = p_C.squaredNorm();
        if (d2 >= d_max2) continue;  // c = max(0, 1 - d/d_max) would be 0: skip (no 0/0 below)
        const double inv_z = 1.0 / p_C.z();
        const double u = cam.fx * p_C.x() * inv_z + cam.cx;
        const double v = cam.fy * p_C.y() * inv_z + cam.cy;
        if (!(u >= 0.0 && u < cam.width && v >= 0.0 && v < cam.height)) continue;
        const double d = std::sqrt(d2);
        const int ci = std::min(gx - 1, static_cast<int>(u * cell_u));
        const int cj = std::min(gy - 1, static_cast<int>(v * cell_v));
        if (by_depth) {
          // z-buffer test against the pixel's depth along the optical axis; 0 = sky, hides nothing.
          const float pixel_depth = obs.depth_m[static_cast<std::size_t>(cj) * gx + ci];
          if (pixel_depth > 0.0f && p_C.z() > pixel_depth + margin) {
            ++r.voxels_occluded;
            continue;
          }
        } else if (d > depth_[static_cast<std::size_t>(cj) * gx + ci] + margin) {
          ++r.voxels_occluded;
          continue;
        }
        const VoxelKey k{x, y, z};
        if (!options_.update_unknown_voxels &&
            reader.State(factor_log2_ == 0 ? k : geometry_.KeyOf(storage_.Center(k))) == VoxelState::kUnknown) {
          continue;
        }
        const float c = static_cast<float>(1.0 - d * inv_d_max);
        if (!(c > 0.0f)) continue;  // rounding at d ~ d_max: keep c > 0 for every write
        const BlockKey bk = BlockOf(k);
        if (cached == nullptr || !(bk == cached_key)) {
          cached = blocks_.FindOrCreate(bk);
          cached_key = bk;
        }
        ValueVoxel& vox = cached->voxels[LocalIndex(k)];
        // Paper §IV-C fusion; c_old >= 0 and c > 0, so c_old + c > 0.
        const float c_old = vox.confidence;
        const float sum = c_old + c;
        vox.value = (c_old * vox.value + c * vi) / sum;
        vox.confidence = (c_old * c_old + c * c) / sum;
        ++r.voxels_updated;
      }
    }
  }
  if (r.voxels_updated > 0) ++update_counter_;
  if (clock != nullptr) r.duration_s = clock->NowSeconds() - t0;
  return r;
}

ValueRanking RankRegion(const ValueMap& map, const Aabb& region, double radius_m) {
  const double r2 = radius_m * radius_m;
  return RankWhere(map, [&](const Vec3d& c) {
    const Vec3d q = c.cwiseMax(region.min).cwiseMin(region.max);
    return (c - q).squaredNorm() <= r2;
  });
}

ValueRanking RankWhere(const ValueMap& map, const std::function<bool(const Vec3d&)>& inside) {
  constexpr int kBins = 1024;
  std::array<std::int64_t, kBins> in{}, out{};
  const VoxelGeometry& g = map.storage_geometry();
  map.ForEachObserved([&](const VoxelKey& k, const ValueVoxel& v) {
    const int bin = std::clamp(static_cast<int>(static_cast<double>(v.value) * kBins), 0, kBins - 1);
    ++(inside(g.Center(k)) ? in : out)[static_cast<std::size_t>(bin)];
  });
  ValueRanking r;
  for (int b = 0; b < kBins; ++b) {
    r.inside += in[static_cast<std::size_t>(b)];
    r.outside += out[static_cast<std::size_t>(b)];
  }
  if (r.inside == 0 || r.outside == 0) return r;
  // Sum over region voxels of (outside voxels below + half the outside voxels in the same bin).
  double wins = 0.0;
  std::int64_t below = 0;
  for (int b = 0; b < kBins; ++b) {
    const auto n_in = static_cast<double>(in[static_cast<std::size_t>(b)]);
    const auto n_out = out[static_cast<std::size_t>(b)];
    wins += n_in * (static_cast<double>(below) + 0.5 * static_cast<double>(n_out));
    below += n_out;
  }
  r.auroc = wins / (static_cast<double>(r.inside) * static_cast<double>(r.outside));
  return r;
}

}  // namespace airhunt::map
