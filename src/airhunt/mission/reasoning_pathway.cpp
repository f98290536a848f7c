#include "airhunt/mission/reasoning_pathway.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <stdexcept>

#include "airhunt/map/visibility.hpp"
#include "airhunt/perception/vlm_requests.hpp"

namespace airhunt::mission {
namespace {

std::string Snake(std::string s) {
  for (char& c : s) c = c == ' ' ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::string ReasoningOptions::Validate() const {
  if (std::string w = coverage.Validate(); !w.empty()) return "coverage." + w;
  if (std::string w = task.Validate(); !w.empty()) return "task." + w;
  if (std::string w = objects.Validate(); !w.empty()) return "objects." + w;
  if (std::string w = detector.Validate(); !w.empty()) return "detector." + w;
  std::ostringstream s;
  if (top_k < 1) s << "top_k = " << top_k << ": must be >= 1";
  else if (visibility_stride_px < 1) s << "visibility_stride_px = " << visibility_stride_px << ": must be >= 1";
  else if (!(value_d_max_m > 0.0)) s << "value_d_max_m = " << value_d_max_m << ": must be > 0";
  else if (max_task1_in_flight < 1) s << "max_task1_in_flight = " << max_task1_in_flight << ": must be >= 1";
  return s.str();
}

void VisitFields(FieldVisitor& v, ReasoningOptions& o) {
  v.Section("coverage", &o.coverage, "coverage-aware keyframes (Task 1)");
  v.Section("task", &o.task, "task-aware keyframes (Task 2)");
  v.Section("objects", &o.objects, "3D object map");
  v.Section("detector", &o.detector, "simulated open-vocabulary detector");
  v.Field("top_k", &o.top_k, "Task 0: number of relevant categories");
  v.Field("visibility_stride_px", &o.visibility_stride_px, "pixel stride for a frame's visible-voxel set");
  v.Field("value_d_max_m", &o.value_d_max_m, "d_max of the value confidence [m]");
  v.Field("max_task1_in_flight", &o.max_task1_in_flight, "Task-1 queries in flight at most");
}

ReasoningPathway::ReasoningPathway(const ReasoningOptions& options, KeyframePolicy policy, std::string instruction,
                                   reasoning::VlmDispatcher* dispatcher, map::ValueMap* values,
                                   perception::Detector* detector)
    : options_(options),
      policy_(policy),
      instruction_(std::move(instruction)),
      dispatcher_(dispatcher),
      values_(values),
      detector_(detector),
      coverage_(options.coverage),
      task_(options.task),
      objects_(options.objects) {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("ReasoningOptions: " + why);
  if (dispatcher == nullptr || values == nullptr || detector == nullptr) {
    throw std::invalid_argument("ReasoningPathway: dispatcher, value map and detector are required");
  }
}

void ReasoningPathway::Start(double now_s) {
  if (task0_pending_ || task0_done_ || dispatcher_->queries_remaining() <= 0) return;
  dispatcher_->Submit(reasoning::Task0Request{instruction_, options_.top_k}, now_s);
  task0_pending_ = true;
}

void ReasoningPathway::SubmitTask1(std::vector<perception::CoverageKeyframe> batch, double now_s) {
  if (batch.empty() || dispatcher_->queries_remaining() <= 0) return;
  const reasoning::Ticket t = dispatcher_->Submit(perception::MakeTask1Request(instruction_, batch), now_s);
  task1_in_flight_[t.id] = std::move(batch);
}

void ReasoningPathway::SubmitTask2(std::vector<perception::TaskKeyframe> batch, double now_s) {
  if (batch.empty() || dispatcher_->queries_remaining() <= 0 || verified_) return;
  const reasoning::Ticket t = dispatcher_->Submit(perception::MakeTask2Request(instruction_, batch), now_s);
  task2_in_flight_[t.id] = std::move(batch);
}

void ReasoningPathway::OnFrame(const sim::CameraImage& image, double now_s) {
  if (!task0_done_) Start(now_s);
  const std::uint64_t id = next_frame_id_++;
  perception::CameraFrame frame = sim::ToCameraFrame(image);

  // Detections feed the object map and the task-aware keyframes (after Task 0 named the categories).
  if (task0_done_ && !categories_.empty()) {
    Result<std::vector<perception::Detection>> detections = detector_->Detect(frame, categories_);
    if (detections.ok() && !detections->empty()) {
      const perception::IntegrateResult ir = objects_.Integrate(*detections, frame, id);
      if (!verified_) {
        perception::TaskOffer offer = task_.Offer(id, frame, *detections, ir.object_ids);
        if (!offer.batch.empty()) SubmitTask2(std::move(offer.batch), now_s);
      }
    }
    if (!verified_ && task2_in_flight_.empty()) {
      std::vector<perception::TaskKeyframe> due = task_.CheckTimeout(now_s);
      if (!due.empty()) SubmitTask2(std::move(due), now_s);
    }
  }

  // Coverage-aware keyframes (§IV-A): V(I) from the frame's depth.
  std::vector<Vec3f> points;
  const int s = options_.visibility_stride_px;
  for (int v = s / 2; v < frame.height(); v += s) {
    for (int u = s / 2; u < frame.width(); u += s) {
      if (auto p = frame.Unproject(u, v)) points.push_back(p->cast<float>());
    }
  }
  map::VisibilitySet visible = map::VisibilityFromPoints(values_->geometry(), points);
  const bool can_send = static_cast<int>(task1_in_flight_.size()) < options_.max_task1_in_flight;
  if (policy_ == KeyframePolicy::kCoverage) {
    perception::CoverageOffer offer = coverage_.Offer(id, frame, std::move(visible));
    if (!offer.batch.empty()) SubmitTask1(std::move(offer.batch), now_s);
    if (can_send) {
      std::vector<perception::CoverageKeyframe> due = coverage_.CheckTimeout(now_s);
      if (!due.empty()) SubmitTask1(std::move(due), now_s);
    }
  } else {
    // rec-task1: the newest frames, sent as often as a coverage set would fill on average
    // (its timeout divided by its capacity), so the ablation changes which frames, not how many.
    recent_.push_back({id, std::move(frame), std::move(visible)});
    const auto capacity = static_cast<std::size_t>(options_.coverage.capacity);
    if (recent_.size() > capacity) recent_.erase(recent_.begin());
    const double period = options_.coverage.timeout_s / std::max(1, options_.coverage.capacity) * 2.0;
    if (recent_.size() == capacity && can_send && now_s - last_recent_query_s_ >= period) {
      last_recent_query_s_ = now_s;
      SubmitTask1(recent_, now_s);
    }
  }
}

bool ReasoningPathway::SubmitRawFrame(const sim::CameraImage& image, double now_s) {
  if (!task0_done_) {
    Start(now_s);
    return false;
  }
  if (dispatcher_->queries_remaining() <= 0 || !task2_in_flight_.empty()) return false;
  const std::uint64_t id = next_frame_id_++;
  perception::CameraFrame frame = sim::ToCameraFrame(image);
  Result<std::vector<perception::Detection>> detections = detector_->Detect(frame, categories_);
  if (!detections.ok() || detections->empty()) return false;
  const perception::IntegrateResult ir = objects_.Integrate(*detections, frame, id);
  perception::TaskKeyframe k;
  k.id = id;
  k.frame = std::move(frame);
  k.detections = std::move(*detections);
  k.object_ids = ir.object_ids;
  std::vector<perception::TaskKeyframe> batch;
  batch.push_back(std::move(k));
  SubmitTask2(std::move(batch), now_s);
  return true;
}

std::vector<reasoning::VlmAnswer> ReasoningPathway::Poll(double now_s, const map::OccupancyMap& occupancy,
                                                         const Clock* wall) {
  std::vector<reasoning::VlmAnswer> answers = dispatcher_->Poll(now_s);
  for (const reasoning::VlmAnswer& a : answers) {
    if (a.task == reasoning::VlmTask::kTask0) {
      task0_pending_ = false;
      if (const auto* t0 = a.task0(); t0 != nullptr && !t0->categories.empty()) {
        for (const std::string& c : t0->categories) categories_.push_back(Snake(c));
        task_.SetTargetCategories(categories_);
        task0_done_ = true;
      }
      continue;
    }
    if (a.task == reasoning::VlmTask::kTask1) {
      auto it = task1_in_flight_.find(a.ticket.id);
      if (it == task1_in_flight_.end()) continue;
      if (const auto* t1 = a.task1()) {
        for (std::size_t i = 0; i < it->second.size() && i < t1->values.size(); ++i) {
          const perception::CameraFrame& f = it->second[i].frame;
          map::ValueObservation obs;
          obs.X_WC = f.X_WC;
          obs.camera = f.intrinsics;
          obs.value = t1->values[i];
          obs.d_max_m = options_.value_d_max_m;
          const map::ValueUpdateResult r = values_->Update(obs, occupancy, wall);
          if (r.status.ok() && wall != nullptr) value_map_ms_.push_back(r.duration_s * 1000.0);
          new_values_.push_back({f.X_WC, t1->values[i], f.t_s});
        }
      }
      task1_in_flight_.erase(it);
      continue;
    }
    auto it = task2_in_flight_.find(a.ticket.id);
    if (it == task2_in_flight_.end()) continue;
    if (const auto* t2 = a.task2(); t2 != nullptr && t2->found && !verified_) {
      if (const perception::MapObject* o = objects_.Find(t2->object_id)) {
        VerifiedTarget v;
        v.object_id = o->id;
        v.p_W = o->p_W;
        v.t_s = now_s;
        const auto& batch = it->second;
        if (t2->keyframe_index >= 0 && t2->keyframe_index < static_cast<int>(batch.size())) {
          const perception::TaskKeyframe& k = batch[static_cast<std::size_t>(t2->keyframe_index)];
          for (std::size_t d = 0; d < k.object_ids.size(); ++d) {
            if (k.object_ids[d] == o->id) v.sim_instance_id = k.detections[d].sim_instance_id;
          }
        }
        verified_ = v;
      }
    }
    task2_in_flight_.erase(it);
  }
  return answers;
}

}  // namespace airhunt::mission
