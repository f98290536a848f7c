#include "airhunt/bench/mission_episode.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "airhunt/core/options.hpp"
#include "airhunt/harness/episode_runner.hpp"
#include "airhunt/sim/episode.hpp"

namespace airhunt::bench {

void ToMission(const EpisodeSpec& e, mission::Method method, std::uint64_t run_seed, harness::EpisodeSpec* spec,
               harness::EpisodeConfig* config) {
  spec->family = e.family;
  spec->world_seed = e.world_seed;
  spec->instruction = e.instruction;
  spec->target_id = e.target_instance;
  spec->start_W = e.start;
  spec->method = method;
  spec->run_seed = run_seed;
  config->mission.sim_time_limit_s = e.time_limit_s;
  config->mission.max_vlm_queries = e.max_vlm_queries;
}

EpisodeFunction MakeMissionEpisodeFunction(WorldCache* cache, const harness::EpisodeConfig& config,
                                           const Clock* wall_clock, const SweepReplayOptions& replays,
                                           const std::string& results_dir) {
  if (const std::string why = replays.Validate(); !why.empty()) throw std::invalid_argument("replays: " + why);
  EpisodeFunction oracle = MakeOracleEpisodeFunction(cache);
  return [cache, config, wall_clock, oracle, replays, results_dir](const EpisodeSpec& e, const RunKey& key,
                                                                   std::uint64_t run_seed) -> Result<EpisodeRunOutput> {
    const std::string& method = key.method;
    if (method == "oracle") return oracle(e, key, run_seed);
    auto parsed = mission::ParseMethod(method);
    if (!parsed.ok()) return parsed.status();
    auto world = cache->World(e);
    if (!world.ok()) return world.status();
    harness::EpisodeSpec spec;
    harness::EpisodeConfig c = config;
    ToMission(e, *parsed, run_seed, &spec, &c);
    harness::RunHooks hooks;
    hooks.cached_scene = &(*world)->scene;
    hooks.cached_caster = (*world)->caster.get();
    hooks.wall_clock = wall_clock;
    std::optional<replay::EpisodeRecorder> recorder;
    std::string replay_path;
    if (replays.enabled && key.run < replays.runs) {
      replay_path = ReplayPath(results_dir, e.id, method);
      std::error_code ec;
      std::filesystem::create_directories(std::filesystem::path(replay_path).parent_path(), ec);
      recorder.emplace(replay_path + kReplayTempSuffix, replays.recorder,
                       nlohmann::json{{"episode", e.id}, {"run", key.run}, {"target_category", e.target_category}});
      hooks.observer = &*recorder;
    }
    auto r = harness::RunEpisode(spec, c, hooks);
    if (!r.ok()) {
      std::error_code ec;
      if (recorder) std::filesystem::remove(recorder->path(), ec);
      return r.status().WithContext(fmt::format("episode {} method {}", e.id, method));
    }
    EpisodeRunOutput out;
    if (recorder) {
      std::error_code ec;
      if (recorder->finished() && recorder->status().ok()) {
        out.replay_status = CommitTemporaryFile(recorder->path(), replay_path);
        if (out.replay_status.ok()) out.replay_path = replay_path;
      } else {
        out.replay_status = recorder->status().ok() ? Internal("replay recording did not finish") : recorder->status();
        std::filesystem::remove(recorder->path(), ec);
      }
    }
    out.metrics.success = r->success;
    out.metrics.oracle_success = r->oracle_success;
    out.metrics.spl = r->spl;
    out.metrics.dtg_m = r->dtg_m;
    out.metrics.ft_s = r->flight_time_s;
    out.metrics.path_length_m = r->path_length_m;
    out.metrics.shortest_path_m = r->shortest_path_m;
    out.metrics.failure = r->failure;
    // Closest approach over the logged trajectory and the stop point (the mission reports only
    // the OSR flag, and its log is sparser than physics, so the stop may be missing from it).
    const world::SceneObject& target = *(*world)->scene.FindObject(e.target_instance);
    double closest = r->dtg_m;
    for (const auto& s : r->trajectory) closest = std::min(closest, sim::DistanceToObject(s.pose_W.p_W, target));
    out.metrics.min_distance_m = closest;
    out.vlm_queries = r->vlm_queries;
    out.timings_ms = r->timing_ms;
    const nlohmann::json signal = harness::ToJson(r->value_signal);
    for (const auto& [k, v] : signal.items()) {
      if (v.is_number()) out.value_signal[k] = v.get<double>();
    }
    return out;
  };
}

Status CheckSuiteOwnedKeys(const harness::EpisodeConfig& config, const std::string& config_name) {
  const harness::EpisodeConfig defaults;
  const auto owned = [&](const std::string& key, const std::string& value, const char* instead) {
    return InvalidArgument(fmt::format("{}: '{}' = {} has no effect on a suite episode: {}; leave it out (it applies to "
                                       "`airhunt run --world/--seed`)",
                                       config_name, key, value, instead));
  };
  if (config.world.size_m != defaults.world.size_m) {
    return owned("world.size_m", fmt::format("{}", config.world.size_m), "the suite's worlds have their own size");
  }
  if (HashOptions(config.sim.spawn) != HashOptions(defaults.sim.spawn)) {
    return owned("sim.spawn", "(changed)", "the suite fixes each episode's start");
  }
  if (config.mission.sim_time_limit_s != defaults.mission.sim_time_limit_s) {
    return owned("mission.sim_time_limit_s", fmt::format("{}", config.mission.sim_time_limit_s),
                 "the suite sets the limit (the ROS bridge's ~time_limit_s overrides it)");
  }
  if (config.mission.max_vlm_queries != defaults.mission.max_vlm_queries) {
    return owned("mission.max_vlm_queries", fmt::format("{}", config.mission.max_vlm_queries),
                 "the suite sets the query budget (the paper's 50)");
  }
  return Status::Ok();
}

Status SpecFromSuite(const std::string& suite_name, std::optional<std::uint64_t> suite_seed,
                     const std::string& episode_id, const std::string& method_name, int run,
                     harness::EpisodeSpec* spec, harness::EpisodeConfig* config) {
  if (episode_id.empty()) return InvalidArgument("--suite needs --episode ID (see `airhunt bench suite`)");
  if (run < 0) return InvalidArgument("--run " + std::to_string(run) + ": must be >= 0");
  if (Status s = CheckSuiteOwnedKeys(*config, "config"); !s.ok()) return s;
  Result<Suite> suite = BuildSuite(suite_name, suite_seed);
  if (!suite.ok()) return suite.status().WithContext("--suite");
  const auto it = std::find_if(suite->episodes.begin(), suite->episodes.end(),
                               [&](const EpisodeSpec& e) { return e.id == episode_id; });
  if (it == suite->episodes.end()) {
    return InvalidArgument("--episode '" + episode_id + "': not in suite '" + suite_name +
                           "' (list them with `airhunt bench suite --suite " + suite_name + "`)");
  }
  if (it->world_size_m > 0.0) config->world.size_m = it->world_size_m;
  spec->family = it->family;
  spec->world_seed = it->world_seed;
  spec->instruction = it->instruction;
  spec->target_id = it->target_instance;
  spec->start_W = it->start;
  spec->run_seed = RunSeed(*suite, RunKey{it->id, method_name, run});
  config->mission.sim_time_limit_s = it->time_limit_s;
  config->mission.max_vlm_queries = it->max_vlm_queries;
  return Status::Ok();
}

}  // namespace airhunt::bench
