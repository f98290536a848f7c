#pragma once
// A synthetic episode for the replay tests and benchmark: a drone flying a lawnmower pattern at
// 10 Hz, tours, clusters, value deltas over a growing explored region, detections, VLM queries,
// transitions and a few keyframes. Values come from simple closed forms so tests can predict them.

#include <algorithm>
#include <cmath>
#include <tuple>
#include <string>

#include "airhunt/core/rng.hpp"
#include "airhunt/replay/records.hpp"
#include "airhunt/replay/writer.hpp"

namespace airhunt::replay::testing {

inline ReplayHeader SyntheticHeader() {
  ReplayHeader h;
  h.world_family = "";
  h.world_seed = 7;
  h.instruction = "fly to the red car";
  h.method = "airhunt";
  h.target_instance_id = 42;
  h.target_description = "red sedan car on road";
  h.target_box = Aabb(Vec3d(38, 18, 0), Vec3d(42, 20, 1.5));
  h.start_pose.p_W = Vec3d(-40, -20, 5);
  h.start_pose.yaw_rad = 0.25;
  h.config_hash = "0123456789abcdef";
  h.value_resolution_m = 0.4;
  h.metadata = {{"run_seed", 3}};
  return h;
}

/// Drone position at time t on a sweep from the start toward the target.
inline Vec3d SyntheticPosition(double t_s, double duration_s) {
  const double f = t_s / duration_s;
  return {-40.0 + 80.0 * f, -20.0 + 40.0 * f + 10.0 * std::sin(f * 12.0), 5.0};
}

struct SyntheticSizes {
  double duration_s = 30.0;
  double pose_rate_hz = 10.0;
  double value_period_s = 2.0;       ///< one value delta every this often
  int voxels_per_delta = 400;        ///< new voxels per delta
  int frames = 3;
  int frame_width = 16, frame_height = 8;
};

/// A small fake JPEG-ish byte string (the replay stores bytes opaquely).
inline std::vector<std::uint8_t> FakeImageBytes(int n, std::uint8_t seed) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) b[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(seed + 31 * i);
  return b;
}

/// Writes the episode through `w`; `close` adds the end record.
inline Status WriteSyntheticEpisode(ReplayWriter* w, const SyntheticSizes& s, bool close = true) {
  Rng rng(11);
  const int n_pose = static_cast<int>(s.duration_s * s.pose_rate_hz);
  int delta_index = 0;
  int frames_written = 0;
  AIRHUNT_RETURN_IF_ERROR(w->Write(StateTransition{0.0, "idle", "initialise", "start"}));
  for (int i = 0; i <= n_pose; ++i) {
    const double t = i / s.pose_rate_hz;
    PoseSample p;
    p.t_s = t;
    p.pose.p_W = SyntheticPosition(t, s.duration_s);
    p.pose.yaw_rad = std::fmod(0.1 * t, 3.0);
    p.velocity_W = Vec3d(2.0, 0.5, 0.0);
    AIRHUNT_RETURN_IF_ERROR(w->Write(p));
    if (i == static_cast<int>(2 * s.pose_rate_hz)) {
      AIRHUNT_RETURN_IF_ERROR(w->Write(StateTransition{t, "initialise", "search", "rotation done"}));
    }
    if (t >= (delta_index + 1) * s.value_period_s - 1e-9) {
      ValueSnapshot v;
      v.t_s = t;
      v.resolution_m = 0.4;
      v.full = delta_index == 0;
      // A frustum-sized slab of contiguous voxels ahead of the drone, sorted by key as the
      // delta tracker emits them, with smooth values and distance-based confidence.
      const std::int32_t cx = static_cast<std::int32_t>(std::floor(p.pose.p_W.x() / 0.4));
      const std::int32_t cy = static_cast<std::int32_t>(std::floor(p.pose.p_W.y() / 0.4));
      for (int k = 0; k < s.voxels_per_delta; ++k) {
        const std::int32_t x = cx + k % 40, y = cy + (k / 40) % 40, z = k / 1600;
        const double value = 0.5 + 0.5 * std::sin(0.05 * x + 0.03 * y);
        const double conf = 1.0 - std::min(0.99, std::hypot(k % 40, (k / 40) % 40) / 60.0);
        v.voxels.push_back({x, y, z, static_cast<std::uint8_t>(std::lround(value * 255)),
                            static_cast<std::uint8_t>(std::lround(conf * 255))});
      }
      std::sort(v.voxels.begin(), v.voxels.end(), [](const ValueVoxelSample& a, const ValueVoxelSample& b) {
        return std::tie(a.z, a.y, a.x) < std::tie(b.z, b.y, b.x);
      });
      AIRHUNT_RETURN_IF_ERROR(w->Write(v));
      ClusterRecord cr;
      cr.t_s = t;
      for (int k = 0; k < 20; ++k) {
        FrontierCluster fc;
        fc.id = delta_index * 100 + k;
        fc.centroid_W = p.pose.p_W + Vec3d(10.0 * std::cos(k), 10.0 * std::sin(k), 0.0);
        fc.value = rng.Uniform01();
        fc.voxel_count = 50 + k;
        if (k % 2 == 0) fc.viewpoint = PoseYaw{fc.centroid_W + Vec3d(2, 0, 0), 1.0};
        cr.clusters.push_back(fc);
      }
      AIRHUNT_RETURN_IF_ERROR(w->Write(cr));
      TourRecord tr;
      tr.t_s = t;
      tr.waypoints.push_back(p.pose);
      for (int k = 0; k < 6; ++k) {
        tr.waypoints.push_back(PoseYaw{cr.clusters[static_cast<std::size_t>(k)].centroid_W, 0.5 * k});
        tr.cluster_ids.push_back(cr.clusters[static_cast<std::size_t>(k)].id);
      }
      tr.cost_s = 42.5;
      tr.strategy = "sgcp";
      AIRHUNT_RETURN_IF_ERROR(w->Write(tr));
      VlmQueryRecord q;
      q.send_time_s = t;
      q.receive_time_s = t + 1.5;
      q.task = "task1";
      q.status = "ok";
      q.detail = {{"ticket", delta_index + 1}, {"answer", {{"values", {0.2, 0.7}}}}};
      AIRHUNT_RETURN_IF_ERROR(w->Write(q));
      DetectionRecord d;
      d.t_s = t;
      d.camera = "front";
      d.category = "car";
      d.score = 0.75;
      d.p_W = Vec3d(40, 19, 0.7);
      d.box_px = {10, 20, 30, 40};
      d.instance_id = 42;
      AIRHUNT_RETURN_IF_ERROR(w->Write(d));
      AIRHUNT_RETURN_IF_ERROR(w->Write(ObjectRecord{t, 1, "car", Vec3d(40, 19, 0.7), Vec3d(4, 2, 1.5), 0.8,
                                                    delta_index + 1, "candidate"}));
      if (frames_written < s.frames) {
        FrameRecord fr;
        fr.t_s = t;
        fr.camera = "front";
        fr.camera_pose = p.pose;
        fr.width = s.frame_width;
        fr.height = s.frame_height;
        fr.format = "jpeg";
        fr.bytes = FakeImageBytes(s.frame_width * s.frame_height, static_cast<std::uint8_t>(frames_written));
        fr.note = "coverage keyframe " + std::to_string(frames_written);
        AIRHUNT_RETURN_IF_ERROR(w->Write(fr));
        ++frames_written;
      }
      ++delta_index;
    }
  }
  if (!close) return Status::Ok();
  EpisodeEnd e;
  e.t_s = s.duration_s;
  e.outcome = "success";
  e.metrics = {{"spl", 0.5}};
  return w->Close(e);
}

}  // namespace airhunt::replay::testing
