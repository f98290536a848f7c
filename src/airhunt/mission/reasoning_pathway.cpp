#include "airhunt/mission/reasoning_pathway.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "airhunt/core/clock.hpp"
#include "airhunt/map/camera.hpp"
#include "airhunt/world/catalog.hpp"
#include "airhunt/world/semantic.hpp"

namespace airhunt::mission {
namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
std::string Spaced(std::string_view name) {
  std::string s(name);
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}
std::string Snake(std::string s) {
  std::replace(s.begin(), s.end(), ' ', '_');
  return Lower(s);
}
// Whole-word containment (words separated by non-letters).
bool ContainsWords(const std::string& text, const std::string& words) {
  std::size_t pos = 0;
  while ((pos = text.find(words, pos)) != std::string::npos) {
    const bool left = pos == 0 || !std::isalpha(static_cast<unsigned char>(text[pos - 1]));
    const std::size_t end = pos + words.size();
    const bool right = end >= text.size() || !std::isalpha(static_cast<unsigned char>(text[end])) ||
                       (text[end] == 's' && (end + 1 >= text.size() || !std::isalpha(static_cast<unsigned char>(text[end + 1]))));
    if (left && right) return true;
    ++pos;
  }
  return false;
}

}  // namespace

std::string ReasoningOptions::Validate() const {
  std::ostringstream s;
  if (!(coverage_overlap_max > 0.0 && coverage_overlap_max <= 1.0))
    s << "coverage_overlap_max = " << coverage_overlap_max << ": must be in (0, 1]";
  else if (coverage_capacity < 1) s << "coverage_capacity = " << coverage_capacity << ": must be >= 1";
  else if (!(coverage_timeout_s > 0.0)) s << "coverage_timeout_s = " << coverage_timeout_s << ": must be > 0";
  else if (task_capacity < 1) s << "task_capacity = " << task_capacity << ": must be >= 1";
  else if (top_k < 1) s << "top_k = " << top_k << ": must be >= 1";
  else if (visibility_stride_px < 1) s << "visibility_stride_px = " << visibility_stride_px << ": must be >= 1";
  else if (!(value_d_max_m > 0.0)) s << "value_d_max_m = " << value_d_max_m << ": must be > 0";
  else if (detector_min_pixels < 1) s << "detector_min_pixels = " << detector_min_pixels << ": must be >= 1";
  else if (!(detector_max_range_m > 0.0)) s << "detector_max_range_m = " << detector_max_range_m << ": must be > 0";
  return s.str();
}

void VisitFields(FieldVisitor& v, ReasoningOptions& o) {
  v.Field("coverage_overlap_max", &o.coverage_overlap_max, "tau_cov: max overlap ratio with any kept keyframe");
  v.Field("coverage_capacity", &o.coverage_capacity, "coverage keyframes per Task 1 query");
  v.Field("coverage_timeout_s", &o.coverage_timeout_s, "Task 1 also fires when the oldest keyframe is this old [s]");
  v.Field("task_capacity", &o.task_capacity, "task keyframes per Task 2 query");
  v.Field("top_k", &o.top_k, "Task 0: number of relevant categories");
  v.Field("visibility_stride_px", &o.visibility_stride_px, "pixel stride for a frame's visible-voxel set");
  v.Field("value_d_max_m", &o.value_d_max_m, "d_max of the value confidence [m]");
  v.Field("detector_min_pixels", &o.detector_min_pixels, "interim detector: visible pixels for a detection");
  v.Field("detector_max_range_m", &o.detector_max_range_m, "interim detector: max range [m]");
}

std::string SimulatedVlmOptions::Validate() const {
  std::ostringstream s;
  if (!(task0_latency_s >= 0.0 && task1_latency_s >= 0.0 && task2_latency_s >= 0.0))
    s << "task latencies = " << task0_latency_s << ", " << task1_latency_s << ", " << task2_latency_s
      << ": must be >= 0";
  else if (!(latency_jitter_s >= 0.0)) s << "latency_jitter_s = " << latency_jitter_s << ": must be >= 0";
  else if (!(tail_probability >= 0.0 && tail_probability <= 1.0))
    s << "tail_probability = " << tail_probability << ": must be in [0, 1]";
  else if (!(tail_latency_s >= 0.0)) s << "tail_latency_s = " << tail_latency_s << ": must be >= 0";
  else if (!(value_noise >= 0.0)) s << "value_noise = " << value_noise << ": must be >= 0";
  else if (!(task2_accuracy >= 0.0 && task2_accuracy <= 1.0))
    s << "task2_accuracy = " << task2_accuracy << ": must be in [0, 1]";
  return s.str();
}

void VisitFields(FieldVisitor& v, SimulatedVlmOptions& o) {
  v.Field("task0_latency_s", &o.task0_latency_s, "Task 0 mean latency [s]");
  v.Field("task1_latency_s", &o.task1_latency_s, "Task 1 mean latency [s]");
  v.Field("task2_latency_s", &o.task2_latency_s, "Task 2 mean latency [s]");
  v.Field("latency_jitter_s", &o.latency_jitter_s, "uniform latency jitter half-width [s]");
  v.Field("tail_probability", &o.tail_probability, "probability of a slow answer");
  v.Field("tail_latency_s", &o.tail_latency_s, "latency of a slow answer [s]");
  v.Field("value_noise", &o.value_noise, "Task 1 value noise sigma");
  v.Field("task2_accuracy", &o.task2_accuracy, "probability that Task 2 answers correctly");
}

std::map<std::uint32_t, Appearance> AppearanceTable(const world::Scene& scene) {
  std::map<std::uint32_t, Appearance> table;
  for (const world::SceneObject& o : scene.objects) table[o.instance_id] = {o.category, o.colour, o.type};
  return table;
}

InstructionKeywords MatchInstruction(const std::string& instruction) {
  InstructionKeywords kw;
  const std::string text = Lower(instruction);
  std::size_t best_len = 0;
  for (int c = 0; c < world::CategoryCount(); ++c) {
    const std::string name = Spaced(world::CategoryInfoOf(c).name);
    if (name.size() > best_len && ContainsWords(text, name)) {
      kw.category = c;
      best_len = name.size();
    }
  }
  for (const world::ColourInfo& colour : world::Colours()) {
    if (ContainsWords(text, std::string(colour.name))) {
      kw.colour = std::string(colour.name);
      break;
    }
  }
  for (int s = 1; s < world::kSurfaceClassCount; ++s) {
    const auto cls = static_cast<world::SurfaceClass>(s);
    if (ContainsWords(text, Spaced(world::NameOf(cls)))) kw.surfaces.push_back(world::LabelOf(cls));
  }
  return kw;
}

// ------------------------------------------------------------------------------------------------
LabelVlm::LabelVlm(const SimulatedVlmOptions& options, std::uint64_t seed, std::map<std::uint32_t, Appearance> appearance)
    : options_(options), rng_(seed), appearance_(std::move(appearance)) {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("SimulatedVlmOptions: " + why);
}

double LabelVlm::Latency(double base_s) {
  const double jitter = rng_.Uniform(-options_.latency_jitter_s, options_.latency_jitter_s);
  const bool tail = rng_.Bernoulli(options_.tail_probability);
  return std::max(0.1, tail ? options_.tail_latency_s + jitter : base_s + jitter);
}

reasoning::BackendReply LabelVlm::Answer(const reasoning::VlmRequest& request, double send_time_s, std::stop_token) {
  using nlohmann::json;
  const InstructionKeywords kw = MatchInstruction(reasoning::InstructionOf(request));
  reasoning::BackendReply reply;
  double latency = 0.0;
  json answer;
  if (const auto* r0 = std::get_if<reasoning::Task0Request>(&request)) {
    latency = Latency(options_.task0_latency_s);
    json cats = json::array();
    if (kw.category >= 0) {
      const world::CategoryInfo& info = world::CategoryInfoOf(kw.category);
      cats.push_back(std::string(info.name));
      for (std::string_view c : info.confusable_with) {
        if (!c.empty() && static_cast<int>(cats.size()) < r0->k) cats.push_back(std::string(c));
      }
    } else {
      cats.push_back("object");
    }
    answer["categories"] = cats;
  } else if (const auto* r1 = std::get_if<reasoning::Task1Request>(&request)) {
    latency = Latency(options_.task1_latency_s);
    json values = json::array();
    const world::Label target_label = kw.category >= 0 ? world::LabelOfCategory(kw.category) : 0;
    for (const reasoning::Keyframe& k : r1->keyframes) {
      double v = 0.2;
      if (k.image.labels && !k.image.labels->class_ids.empty()) {
        int ground = 0, context = 0, target = 0;
        for (std::uint32_t c : k.image.labels->class_ids) {
          if (c == 0) continue;
          ++ground;
          if (std::find(kw.surfaces.begin(), kw.surfaces.end(), static_cast<world::Label>(c)) != kw.surfaces.end()) ++context;
          if (kw.category >= 0 && c == target_label) ++target;
        }
        const double frac = ground > 0 ? static_cast<double>(context) / ground : 0.0;
        v = 0.1 + 0.6 * std::min(1.0, 2.0 * frac) + (target >= 3 ? 0.3 : 0.0);
      }
      v = std::clamp(v + options_.value_noise * rng_.Normal(), 0.0, 1.0);
      values.push_back(v);
    }
    answer["values"] = values;
  } else if (const auto* r2 = std::get_if<reasoning::Task2Request>(&request)) {
    latency = Latency(options_.task2_latency_s);
    int match_image = -1;
    std::int64_t match_id = 0;
    std::vector<std::pair<int, std::int64_t>> all;
    for (int i = 0; i < static_cast<int>(r2->keyframes.size()); ++i) {
      const reasoning::TaskKeyframe& tk = r2->keyframes[i];
      const reasoning::Image& img = tk.keyframe.image;
      for (const reasoning::CandidateObject& cand : tk.candidates) {
        all.emplace_back(i, cand.id);
        if (!img.labels || img.labels->instance_ids.empty()) continue;
        // What the box shows: its most frequent instance.
        std::unordered_map<std::uint32_t, int> counts;
        for (int y = static_cast<int>(cand.box.y_min); y < static_cast<int>(std::ceil(cand.box.y_max)); ++y) {
          for (int x = static_cast<int>(cand.box.x_min); x < static_cast<int>(std::ceil(cand.box.x_max)); ++x) {
            const std::uint32_t inst = img.labels->instance_ids[static_cast<std::size_t>(y) * img.width + x];
            if (inst != 0) ++counts[inst];
          }
        }
        std::uint32_t shown = 0;
        int most = 0;
        for (const auto& [inst, n] : counts) {
          if (n > most || (n == most && inst < shown)) {
            most = n;
            shown = inst;
          }
        }
        const auto it = appearance_.find(shown);
        if (match_image < 0 && it != appearance_.end() && it->second.category == kw.category &&
            (kw.colour.empty() || it->second.colour == kw.colour)) {
          match_image = i;
          match_id = cand.id;
        }
      }
    }
    const bool correct = rng_.Bernoulli(options_.task2_accuracy);
    if (correct && match_image >= 0) {
      answer = {{"found", true}, {"image", match_image + 1}, {"object_id", match_id}, {"reason", "matches"}};
    } else if (!correct && match_image < 0 && !all.empty()) {
      const auto& pick = all[static_cast<std::size_t>(rng_.UniformInt(0, static_cast<std::int64_t>(all.size()) - 1))];
      answer = {{"found", true}, {"image", pick.first + 1}, {"object_id", pick.second}, {"reason", "looks right"}};
    } else {
      answer = {{"found", false}, {"reason", "no match"}};
    }
  }
  reply.raw_text = answer.dump();
  reply.usage.attempts = 1;
  reply.usage.latency_s = latency;
  reply.receive_time_s = send_time_s + latency;
  return reply;
}

// ------------------------------------------------------------------------------------------------
ReasoningPathway::ReasoningPathway(const ReasoningOptions& options, KeyframePolicy policy, std::string instruction,
                                   reasoning::VlmDispatcher* dispatcher, map::ValueMap* values)
    : options_(options), policy_(policy), instruction_(std::move(instruction)), dispatcher_(dispatcher), values_(values) {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("ReasoningOptions: " + why);
}

void ReasoningPathway::Start(double now_s) {
  if (task0_pending_ || task0_done()) return;
  dispatcher_->Submit(reasoning::Task0Request{instruction_, options_.top_k}, now_s);
  task0_pending_ = true;
}

ReasoningPathway::StoredFrame ReasoningPathway::MakeFrame(const sim::CameraImage& image, bool with_visibility) {
  StoredFrame f;
  f.id = next_frame_id_++;
  f.t_s = image.t_s;
  f.X_WC = image.X_WC;
  f.intrinsics = image.intrinsics;
  f.image.width = image.width;
  f.image.height = image.height;
  f.image.rgb = image.rgb;
  reasoning::PixelLabels labels;
  labels.class_ids.assign(image.class_id.begin(), image.class_id.end());
  labels.instance_ids = image.instance_id;
  f.image.labels = std::move(labels);
  if (with_visibility) {
    std::vector<Vec3f> points;
    const int s = options_.visibility_stride_px;
    for (int v = s / 2; v < image.height; v += s) {
      for (int u = s / 2; u < image.width; u += s) {
        if (auto p = image.Unproject(u, v)) points.push_back(p->cast<float>());
      }
    }
    f.visible = map::VisibilityFromPoints(values_->geometry(), points);
  }
  return f;
}

void ReasoningPathway::Detect(const sim::CameraImage& image, StoredFrame* frame) {
  if (categories_.empty()) return;
  struct Blob {
    int n = 0, x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
    int category = -1;
    std::vector<float> depths;
    std::vector<int> pixels;
  };
  std::unordered_map<std::uint32_t, Blob> blobs;
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const std::size_t i = image.Index(u, v);
      const std::uint32_t inst = image.instance_id[i];
      if (inst == 0 || !world::IsObjectLabel(image.class_id[i])) continue;
      Blob& b = blobs[inst];
      ++b.n;
      b.x0 = std::min(b.x0, u);
      b.y0 = std::min(b.y0, v);
      b.x1 = std::max(b.x1, u);
      b.y1 = std::max(b.y1, v);
      b.category = world::CategoryOfLabel(image.class_id[i]);
      b.pixels.push_back(static_cast<int>(i));
    }
  }
  std::vector<std::uint32_t> ids;
  for (const auto& [id, b] : blobs) ids.push_back(id);
  std::sort(ids.begin(), ids.end());  // deterministic order
  for (std::uint32_t id : ids) {
    Blob& b = blobs[id];
    if (b.n < options_.detector_min_pixels || b.category < 0 || b.category >= world::CategoryCount()) continue;
    const std::string name(world::CategoryInfoOf(b.category).name);
    if (std::find(categories_.begin(), categories_.end(), name) == categories_.end()) continue;
    // Position: per-axis median of the unprojected mask pixels.
    std::vector<double> xs, ys, zs;
    for (int i : b.pixels) {
      if (auto p = image.Unproject(i % image.width, i / image.width)) {
        xs.push_back(p->x());
        ys.push_back(p->y());
        zs.push_back(p->z());
      }
    }
    if (xs.empty()) continue;
    auto median = [](std::vector<double>& a) {
      std::nth_element(a.begin(), a.begin() + a.size() / 2, a.end());
      return a[a.size() / 2];
    };
    const Vec3d p(median(xs), median(ys), median(zs));
    const double range = (p - image.X_WC.translation()).norm();
    if (range > options_.detector_max_range_m) continue;
    MappedObject& o = objects_[id];
    o.id = id;
    o.category = b.category;
    o.p_W = (o.p_W * o.observations + p) / (o.observations + 1);
    ++o.observations;
    o.best_range_m = std::min(o.best_range_m, range);
    reasoning::CandidateObject cand;
    cand.id = id;
    cand.category = name;
    cand.box = {static_cast<double>(b.x0), static_cast<double>(b.y0), static_cast<double>(b.x1 + 1),
                static_cast<double>(b.y1 + 1)};
    cand.score = std::min(1.0, 0.5 + b.n / 100.0);
    frame->candidates.push_back(cand);
  }
}

void ReasoningPathway::SubmitTask1(double now_s) {
  std::vector<StoredFrame>& set = policy_ == KeyframePolicy::kCoverage ? coverage_ : recent_;
  reasoning::Task1Request req;
  req.instruction = instruction_;
  for (const StoredFrame& f : set) req.keyframes.push_back({f.id, f.t_s, f.image});
  const reasoning::Ticket t = dispatcher_->Submit(std::move(req), now_s);
  in_flight_task1_[t.id] = std::move(set);
  set.clear();
  ++task1_sent_;
}

void ReasoningPathway::OnFrame(const sim::CameraImage& image, double now_s) {
  if (!task0_done()) Start(now_s);
  const bool coverage = policy_ == KeyframePolicy::kCoverage;
  StoredFrame f = MakeFrame(image, coverage);
  Detect(image, &f);
  if (dispatcher_->queries_remaining() <= 0) return;
  // Task-aware keyframes: frames showing a Task-0 category that Task 2 has not ruled out.
  if (!verified_) {
    StoredFrame tf = f;
    tf.candidates.erase(std::remove_if(tf.candidates.begin(), tf.candidates.end(),
                                       [&](const reasoning::CandidateObject& c) {
                                         return rejected_.count(static_cast<std::uint32_t>(c.id)) > 0;
                                       }),
                        tf.candidates.end());
    if (!tf.candidates.empty()) {
      task_.push_back(std::move(tf));
      if (static_cast<int>(task_.size()) >= options_.task_capacity && in_flight_task2_.empty()) {
        reasoning::Task2Request req;
        req.instruction = instruction_;
        for (const StoredFrame& k : task_) req.keyframes.push_back({{k.id, k.t_s, k.image}, k.candidates});
        const reasoning::Ticket t = dispatcher_->Submit(std::move(req), now_s);
        in_flight_task2_[t.id] = std::move(task_);
        task_.clear();
        ++task2_sent_;
      } else if (static_cast<int>(task_.size()) > options_.task_capacity) {
        task_.erase(task_.begin());  // keep the freshest while a Task 2 is in flight
      }
    }
  }
  // Coverage-aware keyframes (§IV-A) or, for rec-task1, the most recent frames.
  if (coverage) {
    if (f.visible.empty()) return;
    bool novel = true;
    for (const StoredFrame& k : coverage_) {
      if (map::OverlapRatio(f.visible, k.visible) >= options_.coverage_overlap_max) {
        novel = false;
        break;
      }
    }
    if (novel) {
      f.candidates.clear();
      coverage_.push_back(std::move(f));
    }
    const bool full = static_cast<int>(coverage_.size()) >= options_.coverage_capacity;
    const bool stale = !coverage_.empty() && now_s - coverage_.front().t_s >= options_.coverage_timeout_s;
    if ((full || stale) && in_flight_task1_.size() < 2) SubmitTask1(now_s);
  } else {
    recent_.push_back(std::move(f));
    if (static_cast<int>(recent_.size()) > options_.coverage_capacity) recent_.erase(recent_.begin());
    // Same query rate as the coverage set's timeout: the ablation changes which frames, not how often.
    const bool due = static_cast<int>(recent_.size()) >= options_.coverage_capacity &&
                     (task1_sent_ == 0 || now_s - last_task1_s_ >= options_.coverage_timeout_s / 3.0);
    if (due && in_flight_task1_.size() < 2) {
      last_task1_s_ = now_s;
      SubmitTask1(now_s);
    }
  }
}

bool ReasoningPathway::SubmitRawFrame(const sim::CameraImage& image, double now_s) {
  if (!task0_done()) Start(now_s);
  if (dispatcher_->queries_remaining() <= 0 || !in_flight_task2_.empty()) return false;
  StoredFrame f = MakeFrame(image, false);
  Detect(image, &f);
  if (f.candidates.empty()) return false;
  reasoning::Task2Request req;
  req.instruction = instruction_;
  req.keyframes.push_back({{f.id, f.t_s, f.image}, f.candidates});
  const reasoning::Ticket t = dispatcher_->Submit(std::move(req), now_s);
  in_flight_task2_[t.id] = {std::move(f)};
  ++task2_sent_;
  return true;
}

std::vector<reasoning::VlmAnswer> ReasoningPathway::Poll(double now_s, const map::OccupancyMap& occupancy,
                                                         const Clock* wall) {
  std::vector<reasoning::VlmAnswer> answers = dispatcher_->Poll(now_s);
  for (const reasoning::VlmAnswer& a : answers) {
    if (a.task == reasoning::VlmTask::kTask0) {
      task0_pending_ = false;
      if (const auto* t0 = a.task0()) {
        for (const std::string& c : t0->categories) categories_.push_back(Snake(c));
      }
      continue;
    }
    if (a.task == reasoning::VlmTask::kTask1) {
      auto it = in_flight_task1_.find(a.ticket.id);
      if (it == in_flight_task1_.end()) continue;
      if (const auto* t1 = a.task1()) {
        for (std::size_t i = 0; i < it->second.size() && i < t1->values.size(); ++i) {
          const StoredFrame& f = it->second[i];
          map::ValueObservation obs;
          obs.X_WC = f.X_WC;
          obs.camera.fx = f.intrinsics.fx;
          obs.camera.fy = f.intrinsics.fy;
          obs.camera.cx = f.intrinsics.cx;
          obs.camera.cy = f.intrinsics.cy;
          obs.camera.width = f.intrinsics.width;
          obs.camera.height = f.intrinsics.height;
          obs.value = t1->values[i];
          obs.d_max_m = options_.value_d_max_m;
          const map::ValueUpdateResult r = values_->Update(obs, occupancy, wall);
          if (r.status.ok()) timings_.value_map_ms.push_back(r.duration_s * 1000.0);
          new_values_.push_back({f.X_WC, t1->values[i], f.t_s});
        }
      }
      in_flight_task1_.erase(it);
      continue;
    }
    auto it = in_flight_task2_.find(a.ticket.id);
    if (it == in_flight_task2_.end()) continue;
    const auto* t2 = a.task2();
    if (t2 != nullptr && t2->found) {
      const auto obj = objects_.find(static_cast<std::uint32_t>(t2->object_id));
      if (obj != objects_.end() && !verified_) verified_ = VerifiedTarget{obj->first, obj->second.p_W, now_s};
    } else if (t2 != nullptr) {
      for (const StoredFrame& f : it->second) {
        for (const reasoning::CandidateObject& c : f.candidates) rejected_.insert(static_cast<std::uint32_t>(c.id));
      }
    }
    in_flight_task2_.erase(it);
  }
  return answers;
}

}  // namespace airhunt::mission
