#include "airhunt/perception/object_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <array>
#include <stdexcept>

#include <fmt/format.h>

namespace airhunt::perception {
namespace {

/// Box of a detection's unprojected mask points between the kExtentQuantile quantiles per axis;
/// nullopt with fewer than `min_points` usable pixels.
std::optional<Aabb> MaskExtent(const Detection& d, const CameraFrame& frame, const ObjectPositionOptions& options) {
  std::array<std::vector<double>, 3> axes;
  const auto width = static_cast<std::uint32_t>(frame.width());
  if (width == 0 || frame.depth_m.size() != frame.PixelCount()) return std::nullopt;
  for (const std::uint32_t m : d.mask) {
    if (m >= frame.PixelCount() || frame.depth_m[m] > options.max_depth_m) continue;
    const std::optional<Vec3d> p = frame.Unproject(static_cast<int>(m % width), static_cast<int>(m / width));
    if (!p) continue;
    for (int k = 0; k < 3; ++k) axes[static_cast<std::size_t>(k)].push_back((*p)[k]);
  }
  const std::size_t n = axes[0].size();
  if (n < static_cast<std::size_t>(std::max(1, options.min_points))) return std::nullopt;
  const auto lo = static_cast<std::size_t>(std::floor(kExtentQuantile * static_cast<double>(n - 1)));
  const auto hi = static_cast<std::size_t>(std::ceil((1.0 - kExtentQuantile) * static_cast<double>(n - 1)));
  Aabb box;
  for (int k = 0; k < 3; ++k) {
    std::vector<double>& a = axes[static_cast<std::size_t>(k)];
    std::nth_element(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(lo), a.end());
    box.min[k] = a[lo];
    std::nth_element(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(hi), a.end());
    box.max[k] = a[hi];
  }
  return box;
}

}  // namespace

std::string ObjectMapOptions::Validate() const {
  if (!(association_distance_m > 0.0) || !std::isfinite(association_distance_m)) {
    return fmt::format("association_distance_m = {}: must be finite and > 0", association_distance_m);
  }
  if (!(min_score >= 0.0 && min_score <= 1.0)) return fmt::format("min_score = {}: must be in [0, 1]", min_score);
  if (max_keyframes_per_object < 1) {
    return fmt::format("max_keyframes_per_object = {}: must be >= 1", max_keyframes_per_object);
  }
  if (std::string why = position.Validate(); !why.empty()) return "position." + why;
  return "";
}

void VisitFields(FieldVisitor& v, ObjectMapOptions& o) {
  v.Field("association_distance_m", &o.association_distance_m,
          "a detection farther than this from every object of its category starts a new object [m]");
  v.Field("min_score", &o.min_score, "detections below this score are not integrated");
  v.Field("max_keyframes_per_object", &o.max_keyframes_per_object, "most keyframe ids kept per object");
  v.Section("position", &o.position, "3D position from mask and depth");
}

ObjectMap::ObjectMap(ObjectMapOptions options) : options_(std::move(options)) {
  if (std::string why = options_.Validate(); !why.empty()) throw std::invalid_argument("ObjectMapOptions: " + why);
}

const MapObject* ObjectMap::Find(std::int64_t id) const {
  if (id < 1 || id > static_cast<std::int64_t>(objects_.size())) return nullptr;
  return &objects_[static_cast<std::size_t>(id - 1)];
}

std::vector<const MapObject*> ObjectMap::OfCategory(const std::string& category) const {
  std::vector<const MapObject*> out;
  for (const MapObject& o : objects_) {
    if (o.category == category) out.push_back(&o);
  }
  return out;
}

IntegrateResult ObjectMap::Integrate(std::span<const Detection> detections, const CameraFrame& frame,
                                     std::uint64_t keyframe_id) {
  IntegrateResult result;
  result.object_ids.assign(detections.size(), 0);
  // Highest score first, so when two detections of one frame compete for an object the surer one
  // gets it (index breaks ties: deterministic).
  std::vector<std::size_t> order(detections.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return detections[a].score > detections[b].score; });
  std::vector<std::int64_t> taken;  // objects already matched in this frame
  for (std::size_t i : order) {
    const Detection& d = detections[i];
    if (d.score < options_.min_score) {
      ++result.skipped;
      continue;
    }
    Result<ObjectPosition> position = EstimateObjectPosition(d, frame, options_.position);
    if (!position.ok()) {
      ++result.skipped;
      continue;
    }
    const Vec3d& p = position->p_W;
    const std::optional<Aabb> extent = MaskExtent(d, frame, options_.position);
    MapObject* best = nullptr;
    double best_distance = std::numeric_limits<double>::infinity();
    for (MapObject& o : objects_) {
      if (o.category != d.category) continue;
      if (std::find(taken.begin(), taken.end(), o.id) != taken.end()) continue;
      const double distance = (o.p_W - p).norm();
      if (distance <= options_.association_distance_m && distance < best_distance) {
        best = &o;
        best_distance = distance;
      }
    }
    // Weights never reach 0: a score-0 detection still counts a little toward the position.
    const double w = std::max(d.score, 1e-3);
    if (best == nullptr) {
      MapObject o;
      o.id = static_cast<std::int64_t>(objects_.size()) + 1;
      o.category = d.category;
      o.p_W = p;
      o.score = d.score;
      o.max_score = d.score;
      o.observations = 1;
      o.first_seen_s = frame.t_s;
      o.last_seen_s = frame.t_s;
      o.keyframe_ids.push_back(keyframe_id);
      o.weight = w;
      o.bounds_W = Aabb(p, p);
      if (extent) {
        o.bounds_W = *extent;
        o.bounds_W.Extend(p);
        o.extent_weight = w;
      }
      objects_.push_back(std::move(o));
      best = &objects_.back();
      ++result.created;
    } else {
      best->p_W = (best->weight * best->p_W + w * p) / (best->weight + w);
      best->weight += w;
      if (extent) {
        // Weighted mean of the corners: a running estimate that one leaky mask cannot blow up.
        const double total = best->extent_weight + w;
        best->bounds_W.min = (best->extent_weight * best->bounds_W.min + w * extent->min) / total;
        best->bounds_W.max = (best->extent_weight * best->bounds_W.max + w * extent->max) / total;
        best->extent_weight = total;
      }
      best->bounds_W.Extend(best->p_W);
      best->score = (best->score * best->observations + d.score) / (best->observations + 1);
      best->max_score = std::max(best->max_score, d.score);
      ++best->observations;
      best->first_seen_s = std::min(best->first_seen_s, frame.t_s);
      best->last_seen_s = std::max(best->last_seen_s, frame.t_s);
      if (std::find(best->keyframe_ids.begin(), best->keyframe_ids.end(), keyframe_id) == best->keyframe_ids.end()) {
        best->keyframe_ids.push_back(keyframe_id);
        if (static_cast<int>(best->keyframe_ids.size()) > options_.max_keyframes_per_object) {
          best->keyframe_ids.erase(best->keyframe_ids.begin());
        }
      }
      ++result.merged;
    }
    taken.push_back(best->id);
    result.object_ids[i] = best->id;
  }
  return result;
}

}  // namespace airhunt::perception
