#include "airhunt/planning/viewpoints.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "airhunt/map/voxel_traversal.hpp"

namespace airhunt::planning {
namespace {

// The voxels a gain is evaluated on: all of them for small clusters, else a subset chosen by a
// hash of the voxel key, about max_gain_samples of them. Not a stride through the sorted cell list:
// sorted keys interleave opposite faces of a frontier shell (row by row), so a stride of 2 would
// sample one face only and every viewpoint facing the other would look blind.
std::vector<std::uint32_t> GainSamples(const FrontierCluster& c, int max_gain_samples) {
  std::vector<std::uint32_t> out;
  const std::size_t n = c.cells.size();
  const std::uint64_t keep_one_in = (n + static_cast<std::size_t>(max_gain_samples) - 1) / static_cast<std::size_t>(max_gain_samples);
  for (std::size_t i = 0; i < n; ++i) {
    if (keep_one_in <= 1 || map::MixKey(map::PackIndex(c.cells[i]) * 0x9E3779B97F4A7C15ULL) % keep_one_in == 0) {
      out.push_back(static_cast<std::uint32_t>(i));
    }
  }
  return out;
}

// Sampled sums are scaled to the whole cluster.
double GainScale(const FrontierCluster& c, std::size_t num_samples) {
  return num_samples == 0 ? 0.0 : static_cast<double>(c.cells.size()) / static_cast<double>(num_samples);
}

bool FiniteNonEmpty(const std::vector<double>& v) {
  return !v.empty() && std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// True when a voxel strictly between the viewpoint and the frontier voxel (both in voxel units)
// hides it: an occupied one, or an unknown one when `unknown_occludes`.
bool Occluded(map::OccupancyReader* reader, const Vec3d& from_v, const Vec3d& to_v, bool unknown_occludes) {
  const map::VoxelKey start{static_cast<std::int32_t>(std::floor(from_v.x())), static_cast<std::int32_t>(std::floor(from_v.y())),
                            static_cast<std::int32_t>(std::floor(from_v.z()))};
  bool hidden = false;
  map::TraverseSegment(from_v, to_v, /*include_end=*/false, [&](const map::VoxelKey& k, double) {
    if (k == start) return true;
    const map::VoxelState st = reader->State(k);
    hidden = st == map::VoxelState::kOccupied || (unknown_occludes && st == map::VoxelState::kUnknown);
    return !hidden;
  });
  return hidden;
}

void SortBestFirst(std::vector<Viewpoint>* vps) {
  std::stable_sort(vps->begin(), vps->end(), [](const Viewpoint& a, const Viewpoint& b) { return a.gain > b.gain; });
}

}  // namespace

std::string ViewpointOptions::Validate() const {
  if (!FiniteNonEmpty(ring_radii_m)) return "ring_radii_m: must be a non-empty list of finite values";
  for (double r : ring_radii_m) {
    if (!(r > 0.0)) return fmt::format("ring_radii_m: radius {} must be > 0", r);
  }
  if (!(angular_step_rad > 0.0 && angular_step_rad <= 2.0 * kPi)) {
    return fmt::format("angular_step_rad = {}: must be in (0, 2 pi]", angular_step_rad);
  }
  if (!FiniteNonEmpty(height_offsets_m)) return "height_offsets_m: must be a non-empty list of finite values";
  if (!(drone_radius_m >= 0.0) || !std::isfinite(drone_radius_m)) {
    return fmt::format("drone_radius_m = {}: must be finite and >= 0", drone_radius_m);
  }
  if (flight_volume_min_m.size() != 3 || flight_volume_max_m.size() != 3) {
    return fmt::format("flight_volume_min_m / flight_volume_max_m: need 3 values each, got {} and {}",
                       flight_volume_min_m.size(), flight_volume_max_m.size());
  }
  for (int i = 0; i < 3; ++i) {
    if (!(flight_volume_min_m[i] < flight_volume_max_m[i])) {
      return fmt::format("flight volume axis {}: min {} must be < max {}", i, flight_volume_min_m[i], flight_volume_max_m[i]);
    }
  }
  if (!(hfov_rad > 0.0 && hfov_rad < kPi)) return fmt::format("hfov_rad = {}: must be in (0, pi)", hfov_rad);
  if (!(vfov_rad > 0.0 && vfov_rad < kPi)) return fmt::format("vfov_rad = {}: must be in (0, pi)", vfov_rad);
  if (!(max_range_m > 0.0) || !std::isfinite(max_range_m)) return fmt::format("max_range_m = {}: must be finite and > 0", max_range_m);
  if (max_gain_samples < 1) return fmt::format("max_gain_samples = {}: must be >= 1", max_gain_samples);
  if (max_viewpoints < 1) return fmt::format("max_viewpoints = {}: must be >= 1", max_viewpoints);
  if (!(min_gain_fraction >= 0.0 && min_gain_fraction <= 1.0)) {
    return fmt::format("min_gain_fraction = {}: must be in [0, 1]", min_gain_fraction);
  }
  if (!(gain_value_floor >= 0.0) || !std::isfinite(gain_value_floor)) {
    return fmt::format("gain_value_floor = {}: must be finite and >= 0", gain_value_floor);
  }
  return "";
}

void VisitFields(FieldVisitor& v, ViewpointOptions& o) {
  v.Field("ring_radii_m", &o.ring_radii_m, "candidate ring radii around the cluster centroid [m]");
  v.Field("angular_step_rad", &o.angular_step_rad, "angle between candidates on a ring [rad]");
  v.Field("height_offsets_m", &o.height_offsets_m, "candidate heights relative to the centroid [m]");
  v.Field("drone_radius_m", &o.drone_radius_m, "no occupied voxel within this radius of a viewpoint [m]");
  v.Field("flight_volume_min_m", &o.flight_volume_min_m, "viewpoints lie inside this box: min corner [m]");
  v.Field("flight_volume_max_m", &o.flight_volume_max_m, "viewpoints lie inside this box: max corner [m]");
  v.Field("hfov_rad", &o.hfov_rad, "camera horizontal field of view for the gain [rad]");
  v.Field("vfov_rad", &o.vfov_rad, "camera vertical field of view for the gain [rad]");
  v.Field("max_range_m", &o.max_range_m, "camera range for the gain [m]");
  v.Field("unknown_occludes", &o.unknown_occludes, "unknown voxels hide the frontier voxels behind them");
  v.Field("max_gain_samples", &o.max_gain_samples, "gain evaluated on about this many (hash-sampled) voxels");
  v.Field("max_viewpoints", &o.max_viewpoints, "viewpoints kept per cluster, best first");
  v.Field("min_gain_fraction", &o.min_gain_fraction, "kept viewpoints reach this fraction of the prime gain");
  v.Field("gain_value_floor", &o.gain_value_floor, "added to each visible voxel's value in the gain");
}

bool FovTest::Inside(const Vec3d& d, double horizontal, double yaw_rad, const Vec2d& heading) const {
  constexpr double kMargin = 1e-9;  // far above the rounding of either form, far below any real angle
  if (horizontal > 0.0) {
    const double cos_angle = (d.x() * heading.x() + d.y() * heading.y()) / horizontal;
    if (cos_angle < cos_h - kMargin) return false;
    if (!(cos_angle > cos_h + kMargin) && AngleDistance(std::atan2(d.y(), d.x()), yaw_rad) > half_h) return false;
  } else if (AngleDistance(std::atan2(d.y(), d.x()), yaw_rad) > half_h) {
    return false;
  }
  const double excess = std::abs(d.z()) - tan_v * horizontal;
  const double scale = kMargin * (std::abs(d.z()) + horizontal);
  if (excess > scale) return false;
  if (excess < -scale) return true;
  return !(std::abs(std::atan2(d.z(), horizontal)) > half_v);
}

FovTest::FovTest(double half_h_rad, double half_v_rad)
    : half_h(half_h_rad), half_v(half_v_rad), cos_h(std::cos(half_h_rad)), tan_v(std::tan(half_v_rad)) {}

bool IsSafeViewpoint(const map::OccupancyMap& occupancy, const Vec3d& p_W, const Aabb& volume, double drone_radius_m) {
  return volume.Contains(p_W) && occupancy.State(p_W) == map::VoxelState::kFree &&
         occupancy.IsSafe(p_W, drone_radius_m, /*unknown_is_unsafe=*/false);
}

void GenerateViewpoints(const map::OccupancyMap& occupancy, const ViewpointOptions& options, FrontierCluster* cluster) {
  FrontierCluster& c = *cluster;
  c.viewpoints.clear();
  c.viewpoints_stale = false;
  c.gains_stale = false;
  ++c.viewpoint_version;
  const Aabb volume(Vec3d(options.flight_volume_min_m[0], options.flight_volume_min_m[1], options.flight_volume_min_m[2]),
                    Vec3d(options.flight_volume_max_m[0], options.flight_volume_max_m[1], options.flight_volume_max_m[2]));
  const map::VoxelGeometry& g = occupancy.geometry();
  std::vector<Vec3d> sample_p;
  std::vector<std::uint32_t> sample_index;
  for (std::uint32_t i : GainSamples(c, options.max_gain_samples)) {
    sample_p.push_back(g.Center(c.cells[i]));
    sample_index.push_back(i);
  }
  const double scale = GainScale(c, sample_index.size());
  const FovTest fov(0.5 * options.hfov_rad, 0.5 * options.vfov_rad);
  map::OccupancyReader reader(occupancy);
  const int steps = std::max(1, static_cast<int>(std::floor(2.0 * kPi / options.angular_step_rad + 1e-9)));
  std::vector<Viewpoint> candidates;
  for (double dz : options.height_offsets_m) {
    for (double r : options.ring_radii_m) {
      for (int s = 0; s < steps; ++s) {
        const double a = s * options.angular_step_rad;
        const Vec3d p = c.centroid_W + Vec3d(r * std::cos(a), r * std::sin(a), dz);
        if (!IsSafeViewpoint(occupancy, p, volume, options.drone_radius_m)) continue;
        Viewpoint vp;
        vp.pose_W.p_W = p;
        vp.pose_W.yaw_rad = std::atan2(c.centroid_W.y() - p.y(), c.centroid_W.x() - p.x());
        const Vec2d heading(std::cos(vp.pose_W.yaw_rad), std::sin(vp.pose_W.yaw_rad));
        double gain = 0.0;
        for (std::size_t k = 0; k < sample_p.size(); ++k) {
          const Vec3d d = sample_p[k] - p;
          const double dist = d.norm();
          if (!(dist > 1e-6) || dist > options.max_range_m) continue;
          if (!fov.Inside(d, std::hypot(d.x(), d.y()), vp.pose_W.yaw_rad, heading)) continue;
          if (Occluded(&reader, p * g.inv_resolution(), sample_p[k] * g.inv_resolution(), options.unknown_occludes)) {
            continue;
          }
          gain += c.cell_values[sample_index[k]] + options.gain_value_floor;
          vp.visible_cells.push_back(sample_index[k]);
        }
        vp.gain = gain * scale;
        if (!vp.visible_cells.empty()) candidates.push_back(std::move(vp));
      }
    }
  }
  SortBestFirst(&candidates);
  if (candidates.empty()) {
    c.dormant = true;
    return;
  }
  const double keep = candidates.front().gain * options.min_gain_fraction;
  for (auto& vp : candidates) {
    if (static_cast<int>(c.viewpoints.size()) >= options.max_viewpoints || vp.gain < keep) break;
    c.viewpoints.push_back(std::move(vp));
  }
  c.dormant = false;
}

void RefreshViewpointGains(FrontierCluster* cluster, const ViewpointOptions& options) {
  FrontierCluster& c = *cluster;
  c.gains_stale = false;
  if (c.viewpoints.empty()) return;
  const double scale = GainScale(c, GainSamples(c, options.max_gain_samples).size());
  const Vec3d prime_before = c.viewpoints.front().pose_W.p_W;
  for (Viewpoint& vp : c.viewpoints) {
    double gain = 0.0;
    for (std::uint32_t i : vp.visible_cells) gain += c.cell_values[i] + options.gain_value_floor;
    vp.gain = gain * scale;
  }
  SortBestFirst(&c.viewpoints);
  // A new prime viewpoint changes the tour costs of this cluster.
  if (!(c.viewpoints.front().pose_W.p_W == prime_before)) ++c.viewpoint_version;
}

}  // namespace airhunt::planning
