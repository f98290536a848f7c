#pragma once
/// @file
/// Benchmark suites (paper §VI-A): lists of episodes built deterministically from a suite seed.
/// `paper` — 85 episodes over the four families (22 downtown, 21 each of the others, two worlds
/// per family), as many target categories as the worlds hold (≥ 25), instructions that use the
/// target's surroundings (sim::GenerateInstruction, which the simulated VLM parses back), in the
/// regime the paper evaluates: starts 7–61 m from the target from which the target is not
/// detectable (below 1 % in every frame of the initial rotation), 900 s; `quick` — 8 episodes of
/// the same regime, two per family; `ci` — 2 short episodes of that regime on small worlds;
/// `far` — the 85 episodes of the earlier suite, starts 60–180 m, beyond the paper. Another suite
/// seed gives a fresh suite of the same shape (episodes nobody tuned for). docs/bench.md gives
/// each choice and its source.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/rng.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/world/generator.hpp"
#include "airhunt/world/scene.hpp"

namespace airhunt::bench {

/// One episode: which world, which target, where the drone starts, what it is told. Everything a
/// mission needs to rebuild the episode exactly (the world is regenerated from family + seed +
/// size).
struct EpisodeSpec {
  std::string id;                 ///< "<family>-<nn>", unique in the suite
  std::string family;
  std::uint64_t world_seed = 0;
  double world_size_m = 0.0;      ///< 0 = the family's default size
  std::uint32_t target_instance = 0;
  std::string target_category;    ///< catalogue name, e.g. "boat"
  PoseYaw start;
  std::string instruction;
  double time_limit_s = 0.0;      ///< sim-time limit
  int max_vlm_queries = 50;       ///< paper §VI-A
  double start_distance_m = 0.0;  ///< horizontal distance start -> target, for reports
};

struct Suite {
  std::string name;
  std::uint64_t seed = 0;
  std::vector<EpisodeSpec> episodes;
  /// Stable hash of every episode field: a store refuses rows from a different suite.
  [[nodiscard]] std::uint64_t Hash() const;
  /// Number of distinct target categories.
  [[nodiscard]] int CategoryCount() const;
};

/// "paper", "quick", "ci", "far".
[[nodiscard]] const std::vector<std::string>& SuiteNames();
/// The seed a suite is built from when no --suite-seed is given.
[[nodiscard]] std::optional<std::uint64_t> DefaultSuiteSeed(const std::string& name);

/// Makes the world of a family/seed; injectable so tests can use small worlds and the runner
/// can cache scenes.
using SceneProvider = std::function<Result<world::Scene>(const world::GeneratorOptions&)>;

/// Builds a suite. `seed` = nullopt uses DefaultSuiteSeed(name). Errors: kInvalidArgument for an
/// unknown suite (the message lists the known ones); kInfeasible when a world has too few
/// targets with a free start pose; the provider's errors.
[[nodiscard]] Result<Suite> BuildSuite(const std::string& name, std::optional<std::uint64_t> seed,
                                       const SceneProvider& provider = world::GenerateScene);

/// The generator options of an episode's world.
[[nodiscard]] world::GeneratorOptions WorldOptionsOf(const EpisodeSpec& episode);

}  // namespace airhunt::bench
