#include "airhunt/perception/object_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

namespace airhunt::perception {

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
      objects_.push_back(std::move(o));
      best = &objects_.back();
      ++result.created;
    } else {
      best->p_W = (best->weight * best->p_W + w * p) / (best->weight + w);
      best->weight += w;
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
