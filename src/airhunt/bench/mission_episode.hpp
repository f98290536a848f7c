#pragma once
/// @file
/// The runner's episode function for the paper's methods: one bench episode becomes a
/// harness::EpisodeSpec (world, target, start and instruction fixed by the suite; method and run
/// seed from the runner) run by harness::RunEpisode on the cached world, with the suite's
/// sim-time limit and VLM query budget. `oracle` is served by MakeOracleEpisodeFunction.

#include "airhunt/bench/episode_world.hpp"
#include "airhunt/bench/replays.hpp"
#include "airhunt/bench/runner.hpp"
#include "airhunt/core/clock.hpp"
#include <optional>
#include <string>
#include "airhunt/harness/episode_runner.hpp"
#include "airhunt/harness/episode_config.hpp"

namespace airhunt::bench {

/// The ground-truth path options the mission uses, for a WorldCache whose oracle and SPL must
/// agree with the mission's (harness::GroundTruthOptionsOf: the drone's and the success radius).
using harness::GroundTruthOptionsOf;

/// What the runner flies for one bench episode: its world (family, seed), target, start,
/// instruction, sim-time limit and query budget set into `spec` and `config` (whose other fields
/// are kept); the world's size is WorldOptionsOf(e).size_m.
void ToMission(const EpisodeSpec& e, mission::Method method, std::uint64_t run_seed, harness::EpisodeSpec* spec,
               harness::EpisodeConfig* config);

/// Episode `episode_id` of suite `suite_name` (BuildSuite with `suite_seed`) as `airhunt run
/// --suite` flies it: world, target, start, instruction, run seed (RunSeed of the method name and
/// run index), and the suite's world size, sim-time limit and query budget into `config`.
/// kInvalidArgument for an unknown suite or episode, a negative run, or a `config` that sets a key
/// the suite owns (CheckSuiteOwnedKeys).
[[nodiscard]] Status SpecFromSuite(const std::string& suite_name, std::optional<std::uint64_t> suite_seed,
                                   const std::string& episode_id, const std::string& method_name, int run,
                                   harness::EpisodeSpec* spec, harness::EpisodeConfig* config);

/// A suite episode fixes its world's size, its start (hence no spawn), its sim-time limit and its
/// query budget, so a config that sets world.size_m, sim.spawn.*, mission.sim_time_limit_s or
/// mission.max_vlm_queries away from their defaults would be silently overridden (or, for the
/// size, fly another world than the suite's start and target belong to). kInvalidArgument naming
/// the first such key, `config_name` (the file) and what the suite does instead; Ok otherwise.
[[nodiscard]] Status CheckSuiteOwnedKeys(const harness::EpisodeConfig& config, const std::string& config_name);

/// `cache` and `wall_clock` (may be null) must outlive the function. Methods are parsed with
/// mission::ParseMethod (kInvalidArgument for unknown names); "oracle" is routed to the oracle.
/// With `replays.enabled`, runs with index < replays.runs are recorded into
/// ReplayPath(results_dir, episode, method) (replays.hpp: temporary name, renamed when complete;
/// the oracle flies no mission and gets none). A failed recording leaves the run valid and says
/// why in EpisodeRunOutput::replay_status. Throws std::invalid_argument for invalid replay options.
[[nodiscard]] EpisodeFunction MakeMissionEpisodeFunction(WorldCache* cache, const harness::EpisodeConfig& config,
                                                         const Clock* wall_clock = nullptr,
                                                         const SweepReplayOptions& replays = {},
                                                         const std::string& results_dir = "");

}  // namespace airhunt::bench
