#include "airhunt/bench/episode_world.hpp"

#include <fmt/format.h>

namespace airhunt::bench {
namespace {

std::string WorldKey(const EpisodeSpec& e) { return fmt::format("{}/{}/{}", e.family, e.world_seed, e.world_size_m); }

}  // namespace

WorldCache::WorldCache(SceneProvider provider, int capacity, sim::GroundTruthPathOptions path_options,
                       const Clock* clock)
    : provider_(std::move(provider)), capacity_(std::max(1, capacity)), path_options_(path_options), clock_(clock) {}

Result<std::shared_ptr<const EpisodeWorld>> WorldCache::World(const EpisodeSpec& episode) {
  const std::string key = WorldKey(episode);
  std::shared_ptr<std::mutex> builder;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& slot = building_[key];
    if (!slot) slot = std::make_shared<std::mutex>();
    builder = slot;
  }
  // Only one thread builds a given world; the others wait for it instead of building it too.
  std::lock_guard<std::mutex> build_lock(*builder);
  std::shared_ptr<const EpisodeWorld> found;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = worlds_.begin(); it != worlds_.end(); ++it) {
      if (it->first == key) {
        found = it->second;
        worlds_.splice(worlds_.begin(), worlds_, it);
        break;
      }
    }
  }
  if (!found) {
    auto scene = provider_(WorldOptionsOf(episode));
    if (!scene.ok()) return scene.status().WithContext(fmt::format("episode {} world {}", episode.id, key));
    auto world = std::make_shared<EpisodeWorld>();
    world->scene = std::move(scene).value();
    auto caster = world::RayCaster::Create(world->scene);
    if (!caster.ok()) return caster.status();
    world->caster = std::move(caster).value();
    found = world;
    std::lock_guard<std::mutex> lock(mutex_);
    worlds_.emplace_front(key, found);
    while (static_cast<int>(worlds_.size()) > capacity_) worlds_.pop_back();
  }
  if (found->scene.FindObject(episode.target_instance) == nullptr) {
    return InvalidArgument(fmt::format("episode {}: target instance {} is not an object of world {}", episode.id,
                                       episode.target_instance, key));
  }
  return found;
}

Result<sim::GroundTruthPath> WorldCache::ShortestPath(const EpisodeSpec& episode) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = paths_.find(episode.id); it != paths_.end()) return it->second;
  }
  auto world = World(episode);
  if (!world.ok()) return world.status();
  const world::SceneObject& target = *(*world)->scene.FindObject(episode.target_instance);
  auto path = sim::ShortestPathToTarget((*world)->scene, *(*world)->caster, episode.start.p_W, target, path_options_,
                                          clock_);
  if (!path.ok()) return path.status().WithContext(fmt::format("episode {} ground-truth path", episode.id));
  std::lock_guard<std::mutex> lock(mutex_);
  paths_[episode.id] = *path;
  return path;
}

EpisodeFunction MakeOracleEpisodeFunction(WorldCache* cache, double speed_mps) {
  return [cache, speed_mps](const EpisodeSpec& episode, const RunKey& key,
                            std::uint64_t /*run_seed*/) -> Result<EpisodeRunOutput> {
    const std::string& method = key.method;
    if (method != "oracle") return InvalidArgument(fmt::format("the oracle episode function cannot run method '{}'", method));
    auto world = cache->World(episode);
    if (!world.ok()) return world.status();
    auto path = cache->ShortestPath(episode);
    if (!path.ok()) return path.status();
    sim::MetricsInput in;
    in.trajectory_W = path->waypoints_W;
    in.termination = sim::Termination::kStopped;
    in.flight_time_s = path->length_m / speed_mps;
    in.shortest_path_m = path->length_m;
    auto metrics = sim::ComputeMetrics(in, *(*world)->scene.FindObject(episode.target_instance));
    if (!metrics.ok()) return metrics.status();
    EpisodeRunOutput out;
    out.metrics = *metrics;
    out.timings_ms["ground_truth_path"] = 1000.0 * path->seconds;
    return out;
  };
}

}  // namespace airhunt::bench
