#pragma once
/// @file
/// The simulated detector as the mission sees it (a plain perception::Detector), with its ground
/// truth kept on the harness side: every detection gets a detection_id, and the side table maps
/// it to the scene instance it came from. The mission carries the id into its verdict
/// (mission::VerifiedTarget::detection_id); the harness turns it back into the instance for the
/// result, the event log and the replay (EpisodeObserver::OnDetections).

#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "airhunt/harness/episode_observer.hpp"
#include "airhunt/perception/detection.hpp"
#include "airhunt/sim/detector.hpp"

namespace airhunt::harness {

class GroundTruthDetector final : public perception::Detector {
 public:
  /// `inner` and `observer` (may be null) must outlive this.
  GroundTruthDetector(sim::SimulatedDetector* inner, EpisodeObserver* observer) : inner_(inner), observer_(observer) {}

  Result<std::vector<perception::Detection>> Detect(const perception::CameraFrame& frame,
                                                    std::span<const std::string> categories) override;

  /// The scene instance detection `detection_id` came from; 0 for a hallucination, a look-alike,
  /// or an id this detector did not hand out.
  [[nodiscard]] std::uint32_t InstanceOf(std::uint64_t detection_id) const;

 private:
  sim::SimulatedDetector* inner_;
  EpisodeObserver* observer_;
  std::uint64_t next_id_ = 1;
  std::unordered_map<std::uint64_t, std::uint32_t> instance_of_;  // only the non-zero ones
};

}  // namespace airhunt::harness
