#include "airhunt/mission/reasoning_pathway.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "airhunt/map/visibility.hpp"
#include "airhunt/perception/vlm_requests.hpp"

namespace airhunt::mission {
namespace {

std::string Snake(std::string s) {
  for (char& c : s) c = c == ' ' ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::vector<std::string> InstructionCategories(const std::string& instruction) {
  static constexpr std::string_view kFunctionWords[] = {
      "a", "an", "the", "find", "look", "search", "locate", "for", "is", "it", "its", "and", "or", "please", "some", "any"};
  // Words that end the first noun phrase (the target's surroundings follow them).
  static constexpr std::string_view kPrepositions[] = {"on",     "in",    "at",     "near",   "by",    "next",
                                                       "beside", "behind", "under", "over",   "with",  "of",
                                                       "from",   "to",    "along", "across", "inside", "outside"};
  const auto is = [](std::string_view w, const auto& list) { return std::find(std::begin(list), std::end(list), w) != std::end(list); };
  std::vector<std::string> words;
  std::string word;
  for (const char raw : instruction + " ") {
    const auto c = static_cast<unsigned char>(raw);
    if (std::isalnum(c) != 0 || c >= 0x80) {
      word.push_back(static_cast<char>(std::tolower(c)));
    } else if (!word.empty()) {
      words.push_back(std::exchange(word, {}));
    }
  }
  std::vector<std::string> out;
  const auto add = [&out](std::string c) {
    if (!c.empty() && std::find(out.begin(), out.end(), c) == out.end()) out.push_back(std::move(c));
  };
  std::vector<std::string> head;  // the first noun phrase
  for (const std::string& w : words) {
    if (is(w, kPrepositions)) {
      if (!head.empty()) break;
      continue;
    }
    if (!is(w, kFunctionWords)) head.push_back(w);
  }
  if (head.size() >= 2) add(head[head.size() - 2] + "_" + head.back());
  if (!head.empty()) add(head.back());
  for (std::size_t i = 0; i < words.size(); ++i) {
    const bool content = !is(words[i], kFunctionWords) && !is(words[i], kPrepositions);
    if (content && i + 1 < words.size() && !is(words[i + 1], kFunctionWords) && !is(words[i + 1], kPrepositions)) {
      add(words[i] + "_" + words[i + 1]);
    }
  }
  for (const std::string& w : words) {
    if (!is(w, kFunctionWords) && !is(w, kPrepositions)) add(w);
  }
  return out;
}

std::string ReasoningOptions::Validate() const {
  if (std::string w = coverage.Validate(); !w.empty()) return "coverage." + w;
  if (std::string w = task.Validate(); !w.empty()) return "task." + w;
  if (std::string w = objects.Validate(); !w.empty()) return "objects." + w;
  std::ostringstream s;
  if (top_k < 1) s << "top_k = " << top_k << ": must be >= 1";
  else if (visibility_stride_px < 1) s << "visibility_stride_px = " << visibility_stride_px << ": must be >= 1";
  else if (!(value_d_max_m > 0.0)) s << "value_d_max_m = " << value_d_max_m << ": must be > 0";
  else if (max_task1_in_flight < 1) s << "max_task1_in_flight = " << max_task1_in_flight << ": must be >= 1";
  else if (!(min_task1_interval_s >= 0.0)) s << "min_task1_interval_s = " << min_task1_interval_s << ": must be >= 0";
  else if (!(min_task2_interval_s >= 0.0)) s << "min_task2_interval_s = " << min_task2_interval_s << ": must be >= 0";
  else if (!(secondary_task2_interval_s >= 0.0))
    s << "secondary_task2_interval_s = " << secondary_task2_interval_s << ": must be >= 0";
  else if (!(confirm_view_timeout_s >= 0.0)) s << "confirm_view_timeout_s = " << confirm_view_timeout_s << ": must be >= 0";
  else if (clear_views_to_reject < 0) s << "clear_views_to_reject = " << clear_views_to_reject << ": must be >= 0";
  else if (!(clear_view_max_distance_m > 0.0)) s << "clear_view_max_distance_m = " << clear_view_max_distance_m << ": must be > 0";
  else if (!(rejudge_area_factor >= 1.0)) s << "rejudge_area_factor = " << rejudge_area_factor << ": must be >= 1";
  else if (task2_min_views < 1 || task2_min_views > objects.max_keyframes_per_object)
    s << "task2_min_views = " << task2_min_views << ": must be in [1, objects.max_keyframes_per_object = "
      << objects.max_keyframes_per_object << "]";
  else if (!(task2_single_view_score >= 0.0 && task2_single_view_score <= 1.0))
    s << "task2_single_view_score = " << task2_single_view_score << ": must be in [0, 1]";
  else if (task2_reserve_queries < 0) s << "task2_reserve_queries = " << task2_reserve_queries << ": must be >= 0";
  else if (vlm_failures_to_fall_back < 0)
    s << "vlm_failures_to_fall_back = " << vlm_failures_to_fall_back << ": must be >= 0";
  return s.str();
}

void VisitFields(FieldVisitor& v, ReasoningOptions& o, const ExtraFields& after_objects) {
  v.Section("coverage", &o.coverage, "coverage-aware keyframes (Task 1)");
  v.Section("task", &o.task, "task-aware keyframes (Task 2)");
  v.Section("objects", &o.objects, "3D object map");
  if (after_objects) after_objects(v);
  v.Field("top_k", &o.top_k, "Task 0: number of relevant categories");
  v.Field("visibility_stride_px", &o.visibility_stride_px, "pixel stride for a frame's visible-voxel set");
  v.Field("value_d_max_m", &o.value_d_max_m, "d_max of the value confidence [m]");
  v.Field("max_task1_in_flight", &o.max_task1_in_flight, "Task-1 queries in flight at most");
  v.Field("min_task1_interval_s", &o.min_task1_interval_s, "at least this long between Task-1 queries [s]");
  v.Field("min_task2_interval_s", &o.min_task2_interval_s, "at least this long between Task-2 queries [s]");
  v.Field("secondary_task2_interval_s", &o.secondary_task2_interval_s,
          "Task 2: batches with only look-alike categories wait this long after the previous query [s]");
  v.Field("confirm_view_timeout_s", &o.confirm_view_timeout_s,
          "confirmation on arrival: wait this long for a close frame showing the object [s]");
  v.Field("clear_views_to_reject", &o.clear_views_to_reject,
          "confirmation on arrival: clear close views without a detection that reject the verified object (0 = never)");
  v.Field("clear_view_max_distance_m", &o.clear_view_max_distance_m,
          "a view of the verified object's estimate counts as clear only this close [m]");
  v.Field("rejudge_area_factor", &o.rejudge_area_factor,
          "Task 2 asks about an object again only with a box this many times larger than before");
  v.Field("task2_min_views", &o.task2_min_views,
          "Task 2 asks about an object only once this many camera frames have detected it (1 = at once)");
  v.Field("task2_single_view_score", &o.task2_single_view_score,
          "an object with a detection scoring above this goes to Task 2 after one view (1 = never)");
  v.Field("task2_reserve_queries", &o.task2_reserve_queries, "Task 1 leaves the last this-many queries to Task 2");
  v.Field("pace_task1_to_horizon", &o.pace_task1_to_horizon,
          "spread Task-1 queries over the time left before the episode's limit");
  v.Field("vlm_failures_to_fall_back", &o.vlm_failures_to_fall_back,
          "failed VLM answers in a row before the fallback: Task 0 -> the instruction's words, hovering methods keep "
          "flying (0 = never)");
}

const char* ConfirmationName(Confirmation c) {
  switch (c) {
    case Confirmation::kNone: return "none";
    case Confirmation::kWaiting: return "waiting";
    case Confirmation::kInFlight: return "in_flight";
    case Confirmation::kConfirmed: return "confirmed";
  }
  return "unknown";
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
  const int share = dispatcher_->queries_remaining() - options_.task2_reserve_queries;
  if (batch.empty() || share <= 0) return;
  double interval = options_.min_task1_interval_s;
  if (options_.pace_task1_to_horizon && horizon_s_) interval = std::max(interval, (*horizon_s_ - now_s) / share);
  if (now_s - last_task1_s_ < interval ||
      static_cast<int>(task1_in_flight_.size()) >= options_.max_task1_in_flight) {
    waiting_task1_ = std::move(batch);
    return;
  }
  last_task1_s_ = now_s;
  waiting_task1_.clear();
  const reasoning::Ticket t = dispatcher_->Submit(perception::MakeTask1Request(instruction_, batch), now_s);
  task1_in_flight_[t.id] = std::move(batch);
}

bool ReasoningPathway::IsRejected(std::int64_t object_id) const {
  return std::find(rejected_.begin(), rejected_.end(), object_id) != rejected_.end();
}

void ReasoningPathway::DropRejected(std::vector<perception::TaskKeyframe>* batch) const {
  if (rejected_.empty()) return;
  for (perception::TaskKeyframe& k : *batch) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < k.detections.size(); ++i) {
      if (IsRejected(k.object_ids[i])) continue;
      if (kept != i) k.detections[kept] = std::move(k.detections[i]);
      k.object_ids[kept] = k.object_ids[i];
      ++kept;
    }
    k.detections.resize(kept);
    k.object_ids.resize(kept);
  }
  std::erase_if(*batch, [](const perception::TaskKeyframe& k) { return k.detections.empty(); });
}

namespace {
double BoxArea(const reasoning::PixelBox& b) {
  return std::max(0.0, b.x_max - b.x_min) * std::max(0.0, b.y_max - b.y_min);
}
}  // namespace

void ReasoningPathway::DropJudged(std::vector<perception::TaskKeyframe>* batch) {
  std::erase_if(*batch, [&](const perception::TaskKeyframe& k) {
    for (std::size_t i = 0; i < k.detections.size(); ++i) {
      auto it = judged_area_px_.find(k.object_ids[i]);
      if (it == judged_area_px_.end() || BoxArea(k.detections[i].box) >= options_.rejudge_area_factor * it->second) {
        return false;
      }
    }
    return true;
  });
  for (const perception::TaskKeyframe& k : *batch) {
    for (std::size_t i = 0; i < k.detections.size(); ++i) {
      double& area = judged_area_px_[k.object_ids[i]];
      area = std::max(area, BoxArea(k.detections[i].box));
    }
  }
}

void ReasoningPathway::RequestConfirmation(double now_s) {
  if (!verified_ || confirmation_ != Confirmation::kNone) return;
  confirmed_without_view_ = false;
  confirm_since_s_ = now_s;
  confirm_clear_misses_ = 0;
  confirmation_ = Confirmation::kWaiting;
}

bool ReasoningPathway::ShowsVerified(std::int64_t object_id) const {
  if (!verified_) return false;
  if (object_id == verified_->object_id) return true;
  // A closer view may place the object a little off and start a new map object for it: one of
  // the verified object's category within the association distance counts as it.
  const perception::MapObject* seen = objects_.Find(object_id);
  const perception::MapObject* verified = objects_.Find(verified_->object_id);
  return seen != nullptr && verified != nullptr && seen->category == verified->category &&
         (seen->p_W - verified->p_W).norm() <= options_.objects.association_distance_m;
}

void ReasoningPathway::CountClearMiss(const perception::CameraFrame& frame,
                                      const std::vector<perception::Detection>& detections,
                                      const std::vector<std::int64_t>& object_ids, double now_s) {
  if (!verified_ || options_.clear_views_to_reject <= 0) return;
  if (confirmation_ != Confirmation::kNone && confirmation_ != Confirmation::kWaiting) return;
  const perception::MapObject* verified = objects_.Find(verified_->object_id);
  const Vec3d p_W = verified != nullptr ? verified->p_W : verified_->p_W;
  const Vec3d p_C = frame.X_WC.inverse() * p_W;
  if (!(p_C.z() > 0.5) || p_C.norm() > options_.clear_view_max_distance_m) return;
  const map::PinholeCamera& k = frame.intrinsics;
  const double u = k.fx * p_C.x() / p_C.z() + k.cx;
  const double v = k.fy * p_C.y() / p_C.z() + k.cy;
  // Well inside the image (an object at the border may be cut off and missed).
  const double margin_u = 0.05 * k.width, margin_v = 0.05 * k.height;
  if (u < margin_u || u > k.width - margin_u || v < margin_v || v > k.height - margin_v) return;
  // Unoccluded: the depth at that pixel reaches the object (its estimate may sit a little inside
  // or behind the surface it stands on, hence the slack).
  const float depth = frame.depth_m[frame.Index(static_cast<int>(u), static_cast<int>(v))];
  if (depth > 0.0f && depth < p_C.z() - 1.5) return;
  bool category_in_view = false;
  for (std::size_t i = 0; i < detections.size() && i < object_ids.size(); ++i) {
    if (ShowsVerified(object_ids[i])) {
      confirm_clear_misses_ = 0;
      return;
    }
    category_in_view = category_in_view || (verified != nullptr && detections[i].category == verified->category);
  }
  // A detection of its category elsewhere in the frame is most likely the object itself, seen
  // where its (noisy, far-view) estimate is not: such a frame is no evidence against it.
  // (Measured: paper neighborhood-12 rejected the true target twice this way, its map objects
  // 3-6 m apart.)
  if (category_in_view) return;
  if (++confirm_clear_misses_ < options_.clear_views_to_reject) return;
  RejectVerified(now_s);
}

void ReasoningPathway::SubmitConfirmation(perception::TaskKeyframe keyframe, double now_s) {
  if (dispatcher_->queries_remaining() <= 0) {
    confirmation_ = Confirmation::kConfirmed;  // nothing left to ask with: the paper's behaviour
    return;
  }
  confirm_detection_ids_.clear();
  for (std::size_t i = 0; i < keyframe.detections.size(); ++i) {
    confirm_detection_ids_[keyframe.object_ids[i]] = keyframe.detections[i].detection_id;
  }
  std::vector<perception::TaskKeyframe> batch;
  batch.push_back(std::move(keyframe));
  const reasoning::Ticket t = dispatcher_->Submit(perception::MakeTask2Request(instruction_, batch), now_s);
  confirm_ticket_ = t.id;
  confirmation_ = Confirmation::kInFlight;
}

void ReasoningPathway::RejectVerified(double now_s) {
  (void)now_s;
  if (verified_ && !IsRejected(verified_->object_id)) rejected_.push_back(verified_->object_id);
  verified_.reset();
  confirmation_ = Confirmation::kNone;
}

void ReasoningPathway::OfferConfirmationFrame(std::uint64_t id, const perception::CameraFrame& frame,
                                              const std::vector<perception::Detection>& detections,
                                              const std::vector<std::int64_t>& object_ids, double now_s) {
  if (confirmation_ != Confirmation::kWaiting || !verified_) return;
  perception::TaskKeyframe k;
  k.id = id;
  bool shows_verified = false;
  for (std::size_t i = 0; i < detections.size() && i < object_ids.size(); ++i) {
    if (object_ids[i] == 0 || IsRejected(object_ids[i])) continue;
    k.detections.push_back(detections[i]);
    k.object_ids.push_back(object_ids[i]);
    shows_verified = shows_verified || ShowsVerified(object_ids[i]);
  }
  if (shows_verified) {
    k.frame = frame;
    SubmitConfirmation(std::move(k), now_s);
    return;
  }
}

void ReasoningPathway::SubmitTask2(std::vector<perception::TaskKeyframe> batch, double now_s, bool skip_judged,
                                   double within_m) {
  DropRejected(&batch);
  if (batch.empty() || dispatcher_->queries_remaining() <= 0 || verified_) return;
  const auto shows_primary = [&](const std::vector<perception::TaskKeyframe>& b) {
    return !categories_.empty() && std::any_of(b.begin(), b.end(), [&](const perception::TaskKeyframe& k) {
             return std::any_of(k.detections.begin(), k.detections.end(),
                                [&](const perception::Detection& d) { return d.category == categories_.front(); });
           });
  };
  const bool primary = shows_primary(batch);
  const double interval = primary ? options_.min_task2_interval_s
                                  : std::max(options_.min_task2_interval_s, options_.secondary_task2_interval_s);
  if (now_s - last_task2_s_ < interval || !task2_in_flight_.empty()) {
    // A waiting batch that shows the instruction's category is not displaced by one that does not.
    if (primary || !shows_primary(waiting_task2_)) waiting_task2_ = std::move(batch);
    return;
  }
  if (skip_judged) DropJudged(&batch);
  if (batch.empty()) return;
  last_task2_s_ = now_s;
  waiting_task2_.clear();
  reasoning::Task2Request request = perception::MakeTask2Request(instruction_, batch);
  request.within_m = within_m;
  const reasoning::Ticket t = dispatcher_->Submit(std::move(request), now_s);
  task2_in_flight_[t.id] = std::move(batch);
}

void ReasoningPathway::OnFrame(const perception::CameraFrame& frame_in, double now_s) {
  if (!task0_done_) Start(now_s);
  const std::uint64_t id = next_frame_id_++;
  perception::CameraFrame frame = frame_in;  // the keyframe sets keep their own copy
  if (!waiting_task1_.empty()) SubmitTask1(std::exchange(waiting_task1_, {}), now_s);
  if (!waiting_task2_.empty()) SubmitTask2(std::exchange(waiting_task2_, {}), now_s);

  // Detections feed the object map and the task-aware keyframes (after Task 0 named the categories).
  if (task0_done_ && !categories_.empty()) {
    Result<std::vector<perception::Detection>> detections = detector_->Detect(frame, categories_);
    if (detections.ok() && detections->empty()) CountClearMiss(frame, {}, {}, now_s);
    if (detections.ok() && !detections->empty()) {
      const perception::IntegrateResult ir = objects_.Integrate(*detections, frame, id);
      CountClearMiss(frame, *detections, ir.object_ids, now_s);
      OfferConfirmationFrame(id, frame, *detections, ir.object_ids, now_s);
      if (!verified_) {
        // Objects seen in fewer than task2_min_views frames are left out of the offer (id 0),
        // unless a detection of theirs scored above task2_single_view_score.
        std::vector<std::int64_t> offered_ids = ir.object_ids;
        for (std::int64_t& object_id : offered_ids) {
          const perception::MapObject* o = object_id != 0 ? objects_.Find(object_id) : nullptr;
          if (o != nullptr && static_cast<int>(o->keyframe_ids.size()) < options_.task2_min_views &&
              !(o->max_score > options_.task2_single_view_score)) {
            object_id = 0;
          }
        }
        perception::TaskOffer offer = task_.Offer(id, frame, *detections, offered_ids);
        if (!offer.batch.empty()) SubmitTask2(std::move(offer.batch), now_s);
      }
    }
    if (!verified_ && task2_in_flight_.empty()) {
      std::vector<perception::TaskKeyframe> due = task_.CheckTimeout(now_s);
      if (!due.empty()) SubmitTask2(std::move(due), now_s);
    }
  }
  if (confirmation_ == Confirmation::kWaiting && now_s - confirm_since_s_ >= options_.confirm_view_timeout_s) {
    // No close frame showed the object. The level cameras often cannot see a ground object from
    // where the drone may stop (known free space can be scarce near the ground), so not seeing
    // it is no evidence against it: it stays verified, as in the paper's pipeline.
      confirmation_ = Confirmation::kConfirmed;
    confirmed_without_view_ = true;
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

bool ReasoningPathway::SubmitRawFrame(const perception::CameraFrame& frame_in, double now_s, double within_m) {
  if (!task0_done_) {
    Start(now_s);
    return false;
  }
  if (dispatcher_->queries_remaining() <= 0 || !task2_in_flight_.empty() ||
      now_s - last_task2_s_ < options_.min_task2_interval_s) {
    return false;
  }
  const std::uint64_t id = next_frame_id_++;
  perception::CameraFrame frame = frame_in;  // the keyframe sets keep their own copy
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
  SubmitTask2(std::move(batch), now_s, /*skip_judged=*/false, within_m);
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
      } else if (++task0_failures_ >= options_.vlm_failures_to_fall_back && options_.vlm_failures_to_fall_back > 0) {
        // The fallback (issue 23): search for what the instruction names rather than for nothing.
        categories_ = InstructionCategories(instruction_);
        task_.SetTargetCategories(categories_);
        task0_done_ = true;
        task0_fallback_s_ = now_s;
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
          obs.depth_m = f.depth_m;
          const map::ValueUpdateResult r = values_->Update(obs, occupancy, wall);
          if (r.status.ok() && wall != nullptr) value_map_ms_.push_back(r.duration_s * 1000.0);
          new_values_.push_back({f.X_WC, t1->values[i], f.t_s});
        }
      }
      task1_in_flight_.erase(it);
      continue;
    }
    if (confirmation_ == Confirmation::kInFlight && a.ticket.id == confirm_ticket_) {
      const auto* t2 = a.task2();
      if (t2 == nullptr) {
        confirm_since_s_ = now_s;  // the query failed: wait for another close frame
        confirmation_ = Confirmation::kWaiting;
      } else if (t2->found && verified_ && t2->object_id == verified_->object_id) {
        confirmation_ = Confirmation::kConfirmed;
      } else {
        const perception::MapObject* other =
            t2->found && !IsRejected(t2->object_id) ? objects_.Find(t2->object_id) : nullptr;
        RejectVerified(now_s);
        if (other != nullptr) {
          verified_ = VerifiedTarget{other->id, other->p_W, confirm_detection_ids_[other->id], now_s};
          confirm_clear_misses_ = 0;
        }
      }
      continue;
    }
    auto it = task2_in_flight_.find(a.ticket.id);
    if (it == task2_in_flight_.end()) continue;
    if (const auto* t2 = a.task2(); t2 != nullptr && t2->found && !verified_ && !IsRejected(t2->object_id)) {
      if (const perception::MapObject* o = objects_.Find(t2->object_id)) {
        VerifiedTarget v;
        v.object_id = o->id;
        v.p_W = o->p_W;
        v.t_s = now_s;
        const auto& batch = it->second;
        if (t2->keyframe_index >= 0 && t2->keyframe_index < static_cast<int>(batch.size())) {
          const perception::TaskKeyframe& k = batch[static_cast<std::size_t>(t2->keyframe_index)];
          for (std::size_t d = 0; d < k.object_ids.size(); ++d) {
            if (k.object_ids[d] == o->id) v.detection_id = k.detections[d].detection_id;
          }
        }
        verified_ = v;
        confirm_clear_misses_ = 0;
      }
    }
    task2_in_flight_.erase(it);
  }
  return answers;
}

}  // namespace airhunt::mission
