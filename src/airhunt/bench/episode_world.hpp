#pragma once
/// @file
/// What the runner's episode functions share: the regenerated worlds of a suite (scene + ray
/// caster, cached because consecutive episodes use the same world), each episode's ground-truth
/// shortest path (the `l` of SPL, computed once per episode, not per run), and the `oracle`
/// reference method, which flies that path at v_max and stops — an upper bound on SR/SPL that
/// also exercises the whole bench pipeline without a planner.

#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "airhunt/bench/runner.hpp"
#include "airhunt/bench/suite.hpp"
#include "airhunt/sim/ground_truth_path.hpp"
#include "airhunt/world/ray_caster.hpp"
#include "airhunt/world/scene.hpp"

namespace airhunt::bench {

/// A scene with its ray caster. Immutable once built; shared between worker threads (held by
/// shared_ptr so a world evicted from the cache stays alive while a run still uses it).
struct EpisodeWorld {
  world::Scene scene;
  std::unique_ptr<world::RayCaster> caster;
};

/// Thread-safe cache of worlds and ground-truth paths of one suite.
class WorldCache {
 public:
  /// `capacity` worlds are kept (least recently used evicted); the paper suite's worlds are
  /// tens of MB each.
  /// `clock` (optional, must outlive the cache) times the ground-truth path searches.
  explicit WorldCache(SceneProvider provider = world::GenerateScene, int capacity = 3,
                      sim::GroundTruthPathOptions path_options = {}, const Clock* clock = nullptr);

  /// The episode's world. Errors: the provider's, or the target instance is not in the scene.
  [[nodiscard]] Result<std::shared_ptr<const EpisodeWorld>> World(const EpisodeSpec& episode);
  /// The episode's ground-truth shortest path (memoised per episode id).
  [[nodiscard]] Result<sim::GroundTruthPath> ShortestPath(const EpisodeSpec& episode);

 private:
  SceneProvider provider_;
  int capacity_;
  sim::GroundTruthPathOptions path_options_;
  const Clock* clock_;
  std::mutex mutex_;
  std::list<std::pair<std::string, std::shared_ptr<const EpisodeWorld>>> worlds_;  // most recent first
  std::map<std::string, std::shared_ptr<std::mutex>> building_;  // one builder per world key
  std::map<std::string, sim::GroundTruthPath> paths_;
};

/// The `oracle` method: flies the ground-truth path at `speed_mps` and stops. Other methods give
/// kInvalidArgument.
[[nodiscard]] EpisodeFunction MakeOracleEpisodeFunction(WorldCache* cache, double speed_mps = 2.0);

}  // namespace airhunt::bench
