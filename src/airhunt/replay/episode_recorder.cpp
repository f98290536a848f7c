#include "airhunt/replay/episode_recorder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <variant>

#include "airhunt/harness/episode_runner.hpp"

namespace airhunt::replay {

std::string RecorderOptions::Validate() const {
  if (!(pose_rate_hz > 0.0 && pose_rate_hz <= 1000.0)) return FieldError("pose_rate_hz", pose_rate_hz, "must be in (0, 1000]");
  // A whole value map per snapshot: more often than once a second would grow the replay without bound.
  if (!(full_values_period_s >= 1.0)) {
    return FieldError("full_values_period_s", full_values_period_s, "must be >= 1");
  }
  if (!(clusters_period_s >= 0.0)) return FieldError("clusters_period_s", clusters_period_s, "must be >= 0");
  if (!(detection_period_s >= 0.0)) return FieldError("detection_period_s", detection_period_s, "must be >= 0");
  if (!(object_period_s >= 0.0)) return FieldError("object_period_s", object_period_s, "must be >= 0");
  if (max_frames < 0) return FieldError("max_frames", max_frames, "must be >= 0");
  if (!(min_frame_interval_s >= 0.0)) return FieldError("min_frame_interval_s", min_frame_interval_s, "must be >= 0");
  if (image_history < 1) return FieldError("image_history", image_history, "must be >= 1");
  if (std::string w = values.Validate(); !w.empty()) return "values." + w;
  if (std::string w = world.Validate(); !w.empty()) return "world." + w;
  if (std::string w = frame.Validate(); !w.empty()) return "frame." + w;
  return "";
}

void VisitFields(FieldVisitor& v, RecorderOptions& o) {
  v.Field("pose_rate_hz", &o.pose_rate_hz, "pose samples per second in the replay");
  v.Field("full_values_period_s", &o.full_values_period_s, "a complete value-map snapshot at least this often [s]");
  v.Field("clusters_period_s", &o.clusters_period_s, "frontier cluster sets at most this often [s]");
  v.Field("detection_period_s", &o.detection_period_s, "per camera, detections at most this often [s]");
  v.Field("object_period_s", &o.object_period_s, "per object, a record at most this often unless its status changes [s]");
  v.Field("max_frames", &o.max_frames, "keyframe images kept");
  v.Field("min_frame_interval_s", &o.min_frame_interval_s, "at least this long between VLM requests whose images are kept [s]");
  v.Field("image_history", &o.image_history, "camera images remembered (name and pose) to place a request's images");
  v.Field("value_stride", &o.values.stride, "map voxels per replay voxel edge (value snapshots)");
  v.Field("value_deadband_q", &o.values.deadband_q, "re-send a value voxel when a channel moved this many 1/255 steps");
  v.Field("record_world", &o.record_world, "write the world's geometry (ground raster and primitives)");
  v.Section("world", &o.world, "the world record");
  v.Section("frame", &o.frame, "keyframe image encoding");
}

EpisodeRecorder::EpisodeRecorder(std::string path, const RecorderOptions& options, nlohmann::json metadata)
    : path_(std::move(path)), options_(options), metadata_(std::move(metadata)) {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("RecorderOptions: " + why);
  if (!metadata_.is_object()) throw std::invalid_argument("EpisodeRecorder: metadata must be a JSON object");
}

EpisodeRecorder::~EpisodeRecorder() = default;

std::size_t EpisodeRecorder::records_written() const {
  return writer_ ? writer_->records_written() : records_at_failure_;
}

void EpisodeRecorder::Fail(Status s) {
  if (!status_.ok()) return;
  status_ = s.WithContext("replay recording stopped");
  if (writer_) records_at_failure_ = writer_->records_written();
  writer_.reset();  // closes the file without an end record: it reads as truncated
}

template <class R>
void EpisodeRecorder::Put(const R& record) {
  if (!writer_) return;
  if (Status s = writer_->Write(record); !s.ok()) Fail(std::move(s));
}

void EpisodeRecorder::OnStart(const harness::EpisodeStartInfo& info) {
  if (writer_ || !status_.ok()) return;
  ReplayHeader h;
  h.world_family = info.family;
  h.world_seed = info.world_seed;
  h.world_size_m = info.world_size_m;
  h.instruction = info.instruction;
  h.method = info.method;
  h.target_instance_id = info.target_id;
  h.target_description = info.target_description;
  h.target_box = info.target_box;
  h.start_pose = info.start_W;
  h.config_hash = info.config_hash;
  h.value_resolution_m = info.value_resolution_m * options_.values.stride;
  h.metadata = metadata_;
  h.metadata["run_seed"] = info.run_seed;
  Result<ReplayWriter> w = ReplayWriter::Open(path_, h);
  if (!w.ok()) {
    Fail(w.status());
    return;
  }
  writer_.emplace(std::move(w).value());
  if (options_.record_world && info.scene != nullptr) {
    Result<WorldRecord> world = MakeWorldRecord(*info.scene, options_.world);
    if (!world.ok()) {
      Fail(world.status());
      return;
    }
    Put(*world);
  }
}

void EpisodeRecorder::OnPose(double t_s, const PoseYaw& pose_W, const Vec3d& velocity_W) {
  DrainFrames();
  last_pose_ = PoseSample{t_s, pose_W, velocity_W};
  last_pose_written_ = false;
  // Half a physics step of slack: 100 Hz times do not land exactly on 0.1 s.
  if (t_s + 1e-6 < next_pose_s_) return;
  next_pose_s_ = t_s + 1.0 / options_.pose_rate_hz - 1e-3;
  Put(*last_pose_);
  last_pose_written_ = true;
}

void EpisodeRecorder::OnTour(const mission::TourInfo& tour) {
  DrainFrames();
  FlushClusters();
  TourRecord r;
  r.t_s = tour.t_s;
  r.waypoints = tour.waypoints;
  for (const std::int64_t id : tour.cluster_ids) r.cluster_ids.push_back(static_cast<int>(id));
  r.cost_s = tour.cost_s;
  r.strategy = tour.strategy;
  Put(r);
}

void EpisodeRecorder::OnClusters(double t_s, std::span<const planning::FrontierCluster> clusters) {
  ClusterRecord r;
  r.t_s = t_s;
  r.clusters.reserve(clusters.size());
  for (const planning::FrontierCluster& c : clusters) {
    FrontierCluster out;
    out.id = static_cast<int>(c.id);
    out.centroid_W = c.centroid_W;
    out.value = c.mean_value;
    out.voxel_count = static_cast<int>(c.cells.size());
    if (!c.viewpoints.empty()) out.viewpoint = c.viewpoints.front().pose_W;
    r.clusters.push_back(std::move(out));
  }
  pending_clusters_ = std::move(r);
  if (t_s - last_clusters_s_ >= options_.clusters_period_s) FlushClusters();
}

void EpisodeRecorder::FlushClusters() {
  if (!pending_clusters_) return;
  last_clusters_s_ = pending_clusters_->t_s;
  Put(*pending_clusters_);
  pending_clusters_.reset();
}

void EpisodeRecorder::OnValueMap(double t_s, const map::ValueMap& values) {
  DrainFrames();
  if (!writer_) return;
  if (!values_ || t_s - last_full_values_s_ >= options_.full_values_period_s) {
    values_ = std::make_unique<ValueDeltaTracker>(options_.values);  // a fresh tracker makes a full snapshot
    last_full_values_s_ = t_s;
  }
  ValueSnapshot snap = values_->Take(values, t_s);
  if (snap.full || !snap.voxels.empty()) Put(snap);
}

void EpisodeRecorder::OnDetections(const perception::CameraFrame& frame,
                                   std::span<const perception::Detection> detections,
                                   std::span<const std::uint32_t> instance_ids) {
  DrainFrames();
  if (!writer_ || detections.empty()) return;
  auto [it, inserted] = last_detection_s_.try_emplace(frame.camera, -1e300);
  if (frame.t_s - it->second < options_.detection_period_s) return;
  it->second = frame.t_s;
  for (std::size_t k = 0; k < detections.size(); ++k) {
    const perception::Detection& d = detections[k];
    DetectionRecord r;
    r.t_s = frame.t_s;
    r.camera = d.camera.empty() ? frame.camera : d.camera;
    r.category = d.category;
    r.score = d.score;
    r.box_px = {static_cast<int>(std::lround(d.box.x_min)), static_cast<int>(std::lround(d.box.y_min)),
                static_cast<int>(std::lround(d.box.x_max)), static_cast<int>(std::lround(d.box.y_max))};
    r.instance_id = k < instance_ids.size() ? instance_ids[k] : 0;
    // Centre: the depth at the mask's middle pixel (the mask is sorted, so this is a pixel of
    // its middle row), else the box centre's.
    std::optional<Vec3d> p;
    if (!d.mask.empty() && frame.width() > 0) {
      const std::uint32_t m = d.mask[d.mask.size() / 2];
      p = frame.Unproject(static_cast<int>(m % static_cast<std::uint32_t>(frame.width())),
                          static_cast<int>(m / static_cast<std::uint32_t>(frame.width())));
    }
    if (!p) {
      p = frame.Unproject(static_cast<int>(0.5 * (d.box.x_min + d.box.x_max)),
                          static_cast<int>(0.5 * (d.box.y_min + d.box.y_max)));
    }
    if (!p) continue;  // no depth: nowhere to draw it
    r.p_W = *p;
    Put(r);
  }
}

void EpisodeRecorder::OnObjects(double t_s, const perception::ObjectMap& objects, std::optional<std::int64_t> verified) {
  DrainFrames();
  if (!writer_) return;
  for (const perception::MapObject& o : objects.objects()) {
    const std::string status = verified && *verified == o.id ? "verified"
                               : rejected_.count(o.id) != 0  ? "rejected"
                                                             : "candidate";
    auto [it, inserted] = objects_.try_emplace(o.id);
    ObjectState& s = it->second;
    const bool status_changed = s.status != status;
    const bool grew = s.observations != o.observations && t_s - s.t_s >= options_.object_period_s;
    if (!inserted && !status_changed && !grew) continue;
    s = ObjectState{o.observations, status, t_s};
    ObjectRecord r;
    r.t_s = t_s;
    r.object_id = static_cast<int>(o.id);
    r.category = o.category;
    r.p_W = o.p_W;
    r.size_m = o.bounds_W.IsEmpty() ? Vec3d::Zero() : o.bounds_W.Size();
    r.confidence = o.score;
    r.observations = o.observations;
    r.status = status;
    Put(r);
  }
}

void EpisodeRecorder::OnVlmQuery(const reasoning::QueryLogRecord& record) {
  DrainFrames();
  // A Task-2 answer rejects the candidates it did not pick (object-map ids in the summary).
  if (record.answer.task == reasoning::VlmTask::kTask2 && record.answer.ok()) {
    const reasoning::Task2Answer* a = record.answer.task2();
    const nlohmann::json& candidates = record.request_summary.value("candidates", nlohmann::json::array());
    for (const nlohmann::json& per_frame : candidates) {
      for (const nlohmann::json& c : per_frame) {
        if (!c.contains("id") || !c["id"].is_number_integer()) continue;
        const std::int64_t id = c["id"].get<std::int64_t>();
        if (a == nullptr || !a->found || a->object_id != id) rejected_.insert(id);
      }
    }
  }
  Put(FromQueryLog(record));
}

void EpisodeRecorder::OnTransition(double t_s, std::string_view from, std::string_view to, std::string_view reason) {
  DrainFrames();
  Put(StateTransition{t_s, std::string(from), std::string(to), std::string(reason)});
}

namespace {

/// FNV-1a over the pixels and the size: tells apart the images of one instant (three cameras).
std::uint64_t PixelHash(int width, int height, const std::vector<std::uint8_t>& rgb) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint64_t byte) {
    h ^= byte;
    h *= 1099511628211ull;
  };
  mix(static_cast<std::uint64_t>(width));
  mix(static_cast<std::uint64_t>(height));
  for (const std::uint8_t b : rgb) mix(b);
  return h;
}

std::int64_t TimeKey(double t_s) { return std::llround(t_s * 1000.0); }

}  // namespace

void EpisodeRecorder::OnCameraImage(double /*t_s*/, const perception::CameraFrame& frame) {
  DrainFrames();
  if (!writer_) return;
  const ImageKey key{TimeKey(frame.t_s), PixelHash(frame.width(), frame.height(), frame.rgb)};
  if (!images_.try_emplace(key, ImageInfo{frame.camera, CameraPoseOf(frame.X_WC)}).second) return;
  image_order_.push_back(key);
  while (static_cast<int>(image_order_.size()) > options_.image_history) {
    images_.erase(image_order_.front());
    image_order_.pop_front();
  }
}

void EpisodeRecorder::OnVlmRequest(double send_time_s, const reasoning::VlmRequest& request) {
  // The images of the batch as sent, with what the request says about each.
  struct Shown {
    const reasoning::Keyframe* keyframe;
    std::string detail;
  };
  std::vector<Shown> shown;
  std::string task;
  if (const auto* t1 = std::get_if<reasoning::Task1Request>(&request)) {
    task = "task1";
    for (const reasoning::Keyframe& k : t1->keyframes) shown.push_back({&k, ""});
  } else if (const auto* t2 = std::get_if<reasoning::Task2Request>(&request)) {
    task = "task2";
    for (const reasoning::TaskKeyframe& k : t2->keyframes) {
      std::string candidates;
      for (const reasoning::CandidateObject& c : k.candidates) {
        candidates += fmt::format("{}{} #{}", candidates.empty() ? "" : ", ", c.category, c.id);
      }
      shown.push_back({&k.keyframe, fmt::format("; candidates: {}", candidates.empty() ? "none" : candidates)});
    }
  }
  if (shown.empty()) return;
  std::lock_guard<std::mutex> lock(pending_mutex_);
  if (frames_ >= options_.max_frames || send_time_s - last_frame_s_ < options_.min_frame_interval_s) return;
  bool kept = false;
  for (std::size_t i = 0; i < shown.size() && frames_ < options_.max_frames; ++i) {
    const reasoning::Image& img = shown[i].keyframe->image;
    const ImageKey key{TimeKey(shown[i].keyframe->stamp_s), PixelHash(img.width, img.height, img.rgb)};
    if (!framed_.insert(key).second) continue;  // shown in an earlier request: kept once
    PendingFrame f;
    f.key = key;
    f.send_time_s = send_time_s;
    f.taken_s = shown[i].keyframe->stamp_s;
    f.image.width = img.width;
    f.image.height = img.height;
    f.image.rgb = img.rgb;  // pixels only: the labels are the simulator's
    f.note = fmt::format("{} request sent at {:.1f} s: image {} of {} (keyframe {}, taken at {:.1f} s){}", task,
                         send_time_s, i + 1, shown.size(), shown[i].keyframe->id, f.taken_s, shown[i].detail);
    pending_.push_back(std::move(f));
    ++frames_;
    kept = true;
  }
  if (kept) {
    last_frame_s_ = send_time_s;
    has_pending_.store(true, std::memory_order_release);
  }
}

void EpisodeRecorder::DrainFrames() {
  if (!has_pending_.load(std::memory_order_acquire)) return;
  std::vector<PendingFrame> pending;
  {
    std::lock_guard<std::mutex> lock(pending_mutex_);
    pending.swap(pending_);
    has_pending_.store(false, std::memory_order_release);
  }
  for (PendingFrame& f : pending) {
    if (!writer_) return;
    Result<FrameRecord> r = EncodeFrameImage(f.image, options_.frame, f.note);
    if (!r.ok()) {
      Fail(r.status().WithContext("keyframe image"));
      return;
    }
    r->t_s = f.send_time_s;
    r->taken_t_s = f.taken_s;
    if (const auto it = images_.find(f.key); it != images_.end()) {
      r->camera = it->second.camera;
      r->camera_pose = it->second.camera_pose;
    } else {
      // Not shown through OnCameraImage (an observer driven by hand): the drone's pose stands in.
      r->camera = "unknown";
      if (last_pose_) r->camera_pose = last_pose_->pose;
    }
    Put(*r);
  }
}

void EpisodeRecorder::OnEnd(const harness::EpisodeResult& result) {
  DrainFrames();
  if (!writer_) return;
  FlushClusters();
  if (last_pose_ && !last_pose_written_) Put(*last_pose_);
  EpisodeEnd end;
  end.t_s = result.sim_time_s;
  end.outcome = harness::FailureReasonName(result.failure);
  end.metrics = harness::ToJson(result);
  end.metrics.erase("trajectory");  // the pose records hold it
  if (!writer_) return;
  if (Status s = writer_->Close(end); !s.ok()) {
    Fail(std::move(s));
    return;
  }
  finished_ = true;
  records_at_failure_ = writer_->records_written();
}

}  // namespace airhunt::replay
