#include "airhunt/replay/records.hpp"

#include <algorithm>
#include <map>

#include "airhunt/map/voxel_key.hpp"
#include "airhunt/reasoning/dispatcher.hpp"

namespace airhunt::replay {

VlmQueryRecord FromQueryLog(const reasoning::QueryLogRecord& record) {
  VlmQueryRecord r;
  r.send_time_s = record.answer.send_time_s;
  r.receive_time_s = record.answer.receive_time_s;
  r.task = reasoning::VlmTaskName(record.answer.task);
  r.detail = reasoning::ToJson(record);
  r.status = reasoning::QueryStatusName(record.answer.status);
  return r;
}

std::array<std::uint8_t, 3> WorldRecord::GroundColour(std::uint16_t label) const {
  for (const auto& [l, rgb] : palette) {
    if (l == label) return rgb;
  }
  return {90, 90, 90};
}

std::optional<PoseSample> ReplayLog::PoseAt(double t_s) const {
  if (poses.empty()) return std::nullopt;
  auto it = std::upper_bound(poses.begin(), poses.end(), t_s, [](double t, const PoseSample& p) { return t < p.t_s; });
  if (it == poses.begin()) return poses.front();
  return *(it - 1);
}

std::vector<ValueVoxelSample> ReplayLog::ValuesAt(double t_s) const {
  std::map<std::uint64_t, ValueVoxelSample> live;
  for (const ValueSnapshot& s : values) {
    if (s.t_s > t_s) break;
    if (s.full) live.clear();
    for (const ValueVoxelSample& v : s.voxels) {
      const map::VoxelKey k{v.x, v.y, v.z};
      if (!map::IsPackable(k)) continue;
      const std::uint64_t key = map::PackIndex(k);
      if (v.confidence_q == 0) {
        live.erase(key);
      } else {
        live[key] = v;
      }
    }
  }
  std::vector<ValueVoxelSample> out;
  out.reserve(live.size());
  for (const auto& [k, v] : live) out.push_back(v);
  return out;
}

double ReplayLog::Duration() const {
  double t = 0.0;
  auto upd = [&t](double x) { t = std::max(t, x); };
  if (!poses.empty()) upd(poses.back().t_s);
  for (const auto& r : tours) upd(r.t_s);
  for (const auto& r : clusters) upd(r.t_s);
  for (const auto& r : values) upd(r.t_s);
  for (const auto& r : detections) upd(r.t_s);
  for (const auto& r : objects) upd(r.t_s);
  for (const auto& r : vlm_queries) upd(std::max(r.send_time_s, r.receive_time_s));
  for (const auto& r : transitions) upd(r.t_s);
  for (const auto& r : frames) upd(r.t_s);
  if (end) upd(end->t_s);
  return t;
}

}  // namespace airhunt::replay
