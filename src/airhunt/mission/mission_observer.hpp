#pragma once
/// @file
/// Typed observer of a running mission: the mission calls it in time order with what it did
/// (tours, frontier clusters, value-map changes, the object map, VLM queries, state transitions,
/// camera and keyframe images). The simulator harness extends it with what only the simulator
/// knows (harness::EpisodeObserver: start, poses, ground truth of detections, the end), and the
/// replay recorder implements that; the mission never depends on the replay module, so every
/// argument is a plain value or a type of a module the mission already uses.
///
/// Every callback has an empty default, so an observer overrides only what it needs. The
/// callbacks run on the executor's thread (the planning/simulation thread) and must be quick:
/// heavy work (JPEG encoding, value-map snapshots) is the observer's to decimate.

#include <cstdint>
#include <memory>
#include <stop_token>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "airhunt/core/geometry.hpp"
#include "airhunt/map/value_map.hpp"
#include "airhunt/mission/state_machine.hpp"
#include "airhunt/perception/camera_frame.hpp"
#include "airhunt/perception/detection.hpp"
#include "airhunt/perception/object_map.hpp"
#include "airhunt/planning/frontier_clusters.hpp"
#include "airhunt/reasoning/dispatcher.hpp"
#include "airhunt/reasoning/vlm_backend.hpp"

namespace airhunt::mission {

/// A global tour as the planner ordered it.
struct TourInfo {
  double t_s = 0.0;
  std::vector<PoseYaw> waypoints;         ///< the drone's pose first, then the route's viewpoints
  std::vector<std::int64_t> cluster_ids;  ///< cluster of each waypoint after the first (-1 unknown)
  double cost_s = 0.0;                    ///< the planner's tour cost
  std::string strategy;                   ///< TourStrategyName()
};

class MissionObserver {
 public:
  virtual ~MissionObserver() = default;

  /// When the planner picked a new goal (a changed tour).
  virtual void OnTour(const TourInfo& /*tour*/) {}
  /// After every planner update: the complete set of frontier clusters.
  virtual void OnClusters(double /*t_s*/, std::span<const planning::FrontierCluster> /*clusters*/) {}
  /// After VLM answers changed the value map.
  virtual void OnValueMap(double /*t_s*/, const map::ValueMap& /*values*/) {}
  /// After each camera tick: the object map and the verified object (object-map id), if any.
  virtual void OnObjects(double /*t_s*/, const perception::ObjectMap& /*objects*/,
                         std::optional<std::int64_t> /*verified_object_id*/) {}
  /// Each delivered VLM answer, as the dispatcher logged it (send and receive times inside).
  virtual void OnVlmQuery(const reasoning::QueryLogRecord& /*record*/) {}
  /// A state-machine transition.
  virtual void OnTransition(double /*t_s*/, std::string_view /*from*/, std::string_view /*to*/,
                            std::string_view /*reason*/) {}
  /// A camera image at which a VLM query (Task 1 or Task 2 keyframe batch) was sent.
  virtual void OnKeyframe(double /*t_s*/, const perception::CameraFrame& /*frame*/, std::string_view /*note*/) {}
  /// Every camera image handed to the reasoning pathway (all cameras at the camera rate; for
  /// rec-task2 the raw frames it may send), before the pathway sees it. With OnVlmRequest an
  /// observer can tell which camera and pose an image sent to the VLM came from.
  virtual void OnCameraImage(double /*t_s*/, const perception::CameraFrame& /*frame*/) {}
  /// A VLM request as the back end receives it (the images of the batch actually sent), via
  /// ObservedVlmBackend. Simulated back ends call it on the submitting (executor) thread in
  /// simulated-time order; blocking back ends on a dispatcher worker thread, so an observer that
  /// overrides it must be thread-safe here and should only queue the request.
  virtual void OnVlmRequest(double /*send_time_s*/, const reasoning::VlmRequest& /*request*/) {}
};

/// Why the state machine took `step` from `from` ("initial rotation done", "target verified",
/// or the ending's name): the reason of an OnTransition call.
[[nodiscard]] std::string TransitionReason(Phase from, const PhaseStep& step);

/// A VLM back end that forwards to `inner` and shows every request to `observer` first
/// (nullptr: forwards only). Name and blocking behaviour are the inner back end's.
class ObservedVlmBackend final : public reasoning::VlmBackend {
 public:
  ObservedVlmBackend(std::unique_ptr<reasoning::VlmBackend> inner, MissionObserver* observer)
      : inner_(std::move(inner)), observer_(observer) {}
  [[nodiscard]] std::string Name() const override { return inner_->Name(); }
  [[nodiscard]] bool IsBlocking() const override { return inner_->IsBlocking(); }
  reasoning::BackendReply Answer(const reasoning::VlmRequest& request, double send_time_s,
                                 std::stop_token stop) override;

 private:
  std::unique_ptr<reasoning::VlmBackend> inner_;
  MissionObserver* observer_;
};

}  // namespace airhunt::mission
