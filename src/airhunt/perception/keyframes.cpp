#include "airhunt/perception/keyframes.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace airhunt::perception {

const char* FireReasonName(FireReason reason) {
  switch (reason) {
    case FireReason::kNone: return "none";
    case FireReason::kCapacity: return "capacity";
    case FireReason::kTimeout: return "timeout";
    case FireReason::kFlush: return "flush";
  }
  return "unknown";
}

std::string CoverageKeyframeOptions::Validate() const {
  if (!(tau_cov > 0.0 && tau_cov <= 1.0)) return fmt::format("tau_cov = {}: must be in (0, 1]", tau_cov);
  if (capacity < 1) return fmt::format("capacity = {}: must be >= 1", capacity);
  if (!(timeout_s > 0.0)) return fmt::format("timeout_s = {}: must be > 0 (use a large value to disable)", timeout_s);
  if (min_visible_voxels < 1) return fmt::format("min_visible_voxels = {}: must be >= 1", min_visible_voxels);
  return "";
}

void VisitFields(FieldVisitor& v, CoverageKeyframeOptions& o) {
  v.Field("tau_cov", &o.tau_cov, "a frame joins only if its overlap with every kept keyframe is below this");
  v.Field("capacity", &o.capacity, "keyframes per Task-1 query");
  v.Field("timeout_s", &o.timeout_s, "fire with what is kept once the oldest keyframe is this old [s]");
  v.Field("min_visible_voxels", &o.min_visible_voxels, "frames showing fewer voxels never join");
}

CoverageKeyframeSet::CoverageKeyframeSet(CoverageKeyframeOptions options) : options_(options) {
  if (std::string why = options_.Validate(); !why.empty()) {
    throw std::invalid_argument("CoverageKeyframeOptions: " + why);
  }
}

CoverageOffer CoverageKeyframeSet::Offer(std::uint64_t id, const CameraFrame& frame, map::VisibilitySet visible) {
  CoverageOffer offer;
  if (static_cast<int>(visible.size()) < options_.min_visible_voxels) {
    offer.max_overlap = 1.0;
  } else {
    for (const CoverageKeyframe& k : kept_) offer.max_overlap = std::max(offer.max_overlap, map::OverlapRatio(visible, k.visible));
    // Eq. (1): R(I_t, I_i) < tau_cov for every kept keyframe.
    if (offer.max_overlap < options_.tau_cov) {
      kept_.push_back(CoverageKeyframe{id, frame, std::move(visible)});
      offer.joined = true;
    }
  }
  if (static_cast<int>(kept_.size()) >= options_.capacity) {
    offer.batch = Flush();
    offer.fired = FireReason::kCapacity;
    return offer;
  }
  offer.batch = CheckTimeout(frame.t_s);
  if (!offer.batch.empty()) offer.fired = FireReason::kTimeout;
  return offer;
}

std::vector<CoverageKeyframe> CoverageKeyframeSet::CheckTimeout(double now_s) {
  if (kept_.empty() || now_s - kept_.front().frame.t_s < options_.timeout_s) return {};
  return Flush();
}

std::vector<CoverageKeyframe> CoverageKeyframeSet::Flush() {
  std::vector<CoverageKeyframe> out = std::move(kept_);
  kept_.clear();
  return out;
}

void CoverageKeyframeSet::Reset() { kept_.clear(); }

std::string TaskKeyframeOptions::Validate() const {
  if (capacity < 1) return fmt::format("capacity = {}: must be >= 1", capacity);
  if (!(timeout_s > 0.0)) return fmt::format("timeout_s = {}: must be > 0 (use a large value to disable)", timeout_s);
  if (!(min_score >= 0.0 && min_score <= 1.0)) return fmt::format("min_score = {}: must be in [0, 1]", min_score);
  return "";
}

void VisitFields(FieldVisitor& v, TaskKeyframeOptions& o) {
  v.Field("capacity", &o.capacity, "keyframes per Task-2 query");
  v.Field("timeout_s", &o.timeout_s, "fire with what is kept this long after the first keyframe joined [s]");
  v.Field("min_score", &o.min_score, "detections below this score do not make a frame task-aware");
  v.Field("replace_same_objects", &o.replace_same_objects,
          "a frame showing the same objects as a kept keyframe replaces it when better instead of taking a slot");
}

TaskKeyframeSet::TaskKeyframeSet(TaskKeyframeOptions options) : options_(options) {
  if (std::string why = options_.Validate(); !why.empty()) throw std::invalid_argument("TaskKeyframeOptions: " + why);
}

void TaskKeyframeSet::SetTargetCategories(std::vector<std::string> categories) { categories_ = std::move(categories); }

namespace {

double SummedScore(const TaskKeyframe& k) {
  double s = 0.0;
  for (const Detection& d : k.detections) s += d.score;
  return s;
}

std::vector<std::int64_t> SortedIds(std::vector<std::int64_t> ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

}  // namespace

TaskOffer TaskKeyframeSet::Offer(std::uint64_t id, const CameraFrame& frame, std::span<const Detection> detections,
                                 std::span<const std::int64_t> object_ids) {
  if (detections.size() != object_ids.size()) {
    throw std::invalid_argument(fmt::format("TaskKeyframeSet::Offer: {} detections but {} object ids",
                                            detections.size(), object_ids.size()));
  }
  TaskOffer offer;
  TaskKeyframe candidate;
  candidate.id = id;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const Detection& d = detections[i];
    if (object_ids[i] == 0 || d.score < options_.min_score) continue;
    if (std::find(categories_.begin(), categories_.end(), d.category) == categories_.end()) continue;
    candidate.detections.push_back(d);
    candidate.object_ids.push_back(object_ids[i]);
  }
  if (!candidate.detections.empty()) {
    bool handled = false;
    if (options_.replace_same_objects) {
      const std::vector<std::int64_t> ids = SortedIds(candidate.object_ids);
      for (TaskKeyframe& kept : kept_) {
        if (SortedIds(kept.object_ids) != ids) continue;
        handled = true;
        if (SummedScore(candidate) > SummedScore(kept)) {
          candidate.frame = frame;
          kept = std::move(candidate);
          offer.joined = true;
          offer.replaced = true;
        }
        break;
      }
    }
    if (!handled) {
      if (kept_.empty()) first_join_s_ = frame.t_s;
      candidate.frame = frame;
      kept_.push_back(std::move(candidate));
      offer.joined = true;
    }
  }
  if (static_cast<int>(kept_.size()) >= options_.capacity) {
    offer.batch = Flush();
    offer.fired = FireReason::kCapacity;
    return offer;
  }
  offer.batch = CheckTimeout(frame.t_s);
  if (!offer.batch.empty()) offer.fired = FireReason::kTimeout;
  return offer;
}

std::vector<TaskKeyframe> TaskKeyframeSet::CheckTimeout(double now_s) {
  if (kept_.empty() || now_s - first_join_s_ < options_.timeout_s) return {};
  return Flush();
}

std::vector<TaskKeyframe> TaskKeyframeSet::Flush() {
  std::vector<TaskKeyframe> out = std::move(kept_);
  kept_.clear();
  return out;
}

void TaskKeyframeSet::Reset() { kept_.clear(); }

}  // namespace airhunt::perception
