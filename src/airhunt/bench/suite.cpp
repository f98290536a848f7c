#include "airhunt/bench/suite.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

#include "airhunt/core/rng.hpp"
#include "airhunt/harness/episode_config.hpp"
#include "airhunt/sim/detector.hpp"
#include "airhunt/sim/episode.hpp"
#include "airhunt/sim/instruction.hpp"
#include "airhunt/world/catalog.hpp"
#include "airhunt/world/ray_caster.hpp"

namespace airhunt::bench {
namespace {

/// What a suite looks like. The regime of each suite (start band, hidden-target rule, time
/// limit) and where each number comes from is written in docs/bench.md; it was fixed before any
/// method was run in it and is not tuned to a method.
struct SuiteShape {
  std::string name;
  std::uint64_t default_seed;
  std::vector<std::pair<std::string, int>> episodes_per_family;
  int worlds_per_family;
  double world_size_m;     ///< 0 = family default (the paper's 160 000–562 500 m²)
  double min_start_m;      ///< horizontal start-to-target distance band
  double max_start_m;
  double time_limit_s;     ///< sim time
  /// The target must stay undetectable from the start: under the simulated detector's own model
  /// its detection probability stays below this in every frame of the initial rotation
  /// (sim::MaxDetectionProbabilityDuringRotation). 1 = no such rule.
  double max_start_detection_probability;
};

// Paper regime (docs/bench.md): starts 7–61 m from the target (the public UAV-ON subset the
// paper's scenes come from), the target not detectable from the start (< 1 %), 900 s (the paper's
// slowest baseline averages 767.7 s of flight, so its limit is above that).
constexpr double kPaperMinStartM = 7.0;
constexpr double kPaperMaxStartM = 61.0;
constexpr double kPaperTimeLimitS = 900.0;
constexpr double kHiddenBelow = 0.01;

const std::vector<SuiteShape>& Shapes() {
  static const std::vector<SuiteShape> shapes = {
      {"paper", 2026, {{"downtown", 22}, {"cabinlake", 21}, {"neighborhood", 21}, {"venice", 21}}, 2, 0.0,
       kPaperMinStartM, kPaperMaxStartM, kPaperTimeLimitS, kHiddenBelow},
      {"quick", 7, {{"downtown", 2}, {"cabinlake", 2}, {"neighborhood", 2}, {"venice", 2}}, 1, 0.0, kPaperMinStartM,
       kPaperMaxStartM, kPaperTimeLimitS, kHiddenBelow},
      // Small worlds and a short limit so CI can fly it; the same start band and hidden rule.
      {"ci", 1, {{"downtown", 1}, {"neighborhood", 1}}, 1, 150.0, kPaperMinStartM, kPaperMaxStartM, 300.0, kHiddenBelow},
      // Beyond the paper: the 60–180 m starts of sessions 3–9 (the same episodes as the old
      // `paper` suite for the same seed), the target may be visible from the start.
      {"far", 2026, {{"downtown", 22}, {"cabinlake", 21}, {"neighborhood", 21}, {"venice", 21}}, 2, 0.0, 60.0, 180.0,
       900.0, 1.0},
  };
  return shapes;
}

std::uint64_t Fnv1a(std::string_view text, std::uint64_t h = 0xCBF29CE484222325ULL) {
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ULL;
  }
  return h;
}

struct Key3 {
  int category;
  std::string colour, type;
  auto operator<=>(const Key3&) const = default;
};

}  // namespace

std::uint64_t Suite::Hash() const {
  std::uint64_t h = Fnv1a(fmt::format("{}|{}|{}", name, seed, episodes.size()));
  for (const EpisodeSpec& e : episodes) {
    h = Fnv1a(fmt::format("{}|{}|{}|{:.6f}|{}|{}|{:.6f},{:.6f},{:.6f},{:.6f}|{}|{:.6f}|{}", e.id, e.family,
                          e.world_seed, e.world_size_m, e.target_instance, e.target_category, e.start.p_W.x(),
                          e.start.p_W.y(), e.start.p_W.z(), e.start.yaw_rad, e.instruction, e.time_limit_s,
                          e.max_vlm_queries),
              h);
  }
  return h;
}

int Suite::CategoryCount() const {
  std::set<std::string> cats;
  for (const EpisodeSpec& e : episodes) cats.insert(e.target_category);
  return static_cast<int>(cats.size());
}

const std::vector<std::string>& SuiteNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const SuiteShape& s : Shapes()) n.push_back(s.name);
    return n;
  }();
  return names;
}

std::optional<std::uint64_t> DefaultSuiteSeed(const std::string& name) {
  for (const SuiteShape& s : Shapes()) {
    if (s.name == name) return s.default_seed;
  }
  return std::nullopt;
}

world::GeneratorOptions WorldOptionsOf(const EpisodeSpec& e) {
  world::GeneratorOptions g;
  g.family = e.family;
  g.seed = e.world_seed;
  g.size_m = e.world_size_m;
  return g;
}

Result<Suite> BuildSuite(const std::string& name, std::optional<std::uint64_t> seed, const SceneProvider& provider) {
  const auto shape_it = std::find_if(Shapes().begin(), Shapes().end(), [&](const SuiteShape& s) { return s.name == name; });
  if (shape_it == Shapes().end()) {
    std::string known;
    for (const auto& n : SuiteNames()) known += (known.empty() ? "" : ", ") + n;
    return InvalidArgument(fmt::format("unknown suite '{}' (known: {})", name, known));
  }
  const SuiteShape& shape = *shape_it;
  Suite suite;
  suite.name = name;
  suite.seed = seed.value_or(shape.default_seed);
  const RngStreams streams(suite.seed);
  std::vector<int> used(static_cast<std::size_t>(world::CategoryCount()), 0);

  // A world that cannot give its share of episodes (too few targets with a free start that hides
  // them) passes the rest to the family's next world, and after the last one to extra worlds
  // drawn the same way, at most kMaxExtraWorlds of them. Suites whose worlds all give their share
  // are unchanged by this rule.
  constexpr int kMaxExtraWorlds = 4;
  for (const auto& [family, count] : shape.episodes_per_family) {
    int made = 0;
    int carried = 0;
    for (int w = 0; w < shape.worlds_per_family + kMaxExtraWorlds && made < count; ++w) {
      const int share = w < shape.worlds_per_family
                            ? count / shape.worlds_per_family + (w < count % shape.worlds_per_family ? 1 : 0)
                            : 0;
      const int want = share + carried;
      carried = 0;
      world::GeneratorOptions g;
      g.family = family;
      g.seed = streams.Stream(fmt::format("world/{}/{}", family, w)).Next() % 1000000;
      g.size_m = shape.world_size_m;
      auto scene = provider(g);
      if (!scene.ok()) return scene.status().WithContext(fmt::format("suite '{}' world {} seed {}", name, family, g.seed));
      auto caster = world::RayCaster::Create(*scene);
      if (!caster.ok()) return caster.status();
      Rng rng = streams.Stream(fmt::format("episodes/{}/{}", family, w));

      // Candidates: objects placed for their own sake (not as distractors), preferring those whose
      // (category, colour, type) is unique in the world so the instruction names one object.
      std::map<Key3, int> multiplicity;
      for (const auto& o : scene->objects) ++multiplicity[{o.category, o.colour, o.type}];
      std::vector<const world::SceneObject*> candidates;
      for (const auto& o : scene->objects) {
        if (o.distractor_kind == world::DistractorKind::kNone && multiplicity[{o.category, o.colour, o.type}] == 1) {
          candidates.push_back(&o);
        }
      }
      sim::SpawnOptions spawn;
      spawn.min_distance_to_target_m = shape.min_start_m;
      spawn.max_distance_to_target_m = shape.max_start_m;
      spawn.max_attempts = shape.max_start_detection_probability < 1.0 ? 2000 : 500;
      // The hidden-target rule sees the start as the mission's default sensors would: its
      // camera rig, its detector model, its initial rotation.
      const harness::EpisodeConfig sensors;
      const auto rig = sim::ThreeCameraRig(sensors.sim.camera);
      const sim::SimulatedDetector detector(*scene, sensors.detector, 0);
      sim::RotationViewOptions rotation;
      rotation.rotation_rad = sensors.mission.initial_rotation_rad;
      rotation.stop_at_probability = shape.max_start_detection_probability;
      for (int e = 0; e < want; ++e) {
        bool placed = false;
        while (!placed && !candidates.empty()) {
          // The least-used category so far across the suite (coverage of ≥ 25 categories), ties
          // broken at random.
          int least = std::numeric_limits<int>::max();
          for (const auto* c : candidates) least = std::min(least, used[static_cast<std::size_t>(c->category)]);
          std::vector<std::size_t> pool;
          for (std::size_t i = 0; i < candidates.size(); ++i) {
            if (used[static_cast<std::size_t>(candidates[i]->category)] == least) pool.push_back(i);
          }
          const std::size_t pick = pool[static_cast<std::size_t>(rng.UniformInt(0, pool.size() - 1))];
          const world::SceneObject& target = *candidates[pick];
          candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(pick));
          sim::SpawnFilter hidden;
          if (shape.max_start_detection_probability < 1.0) {
            hidden = [&](const PoseYaw& pose) {
              return sim::MaxDetectionProbabilityDuringRotation(**caster, pose, rig, detector, target, rotation) <
                     shape.max_start_detection_probability;
            };
          }
          auto start = sim::FindSpawnPose(*scene, **caster, target, spawn, rng, hidden);
          if (!start.ok()) continue;
          EpisodeSpec ep;
          ep.id = fmt::format("{}-{:02d}", family, made);
          ep.family = family;
          ep.world_seed = g.seed;
          ep.world_size_m = shape.world_size_m;
          ep.target_instance = target.instance_id;
          ep.target_category = std::string(world::CategoryInfoOf(target.category).name);
          ep.start = *start;
          ep.instruction = sim::GenerateInstruction(*scene, target, rng);
          ep.time_limit_s = shape.time_limit_s;
          ep.start_distance_m = (start->p_W - target.p_W).head<2>().norm();
          suite.episodes.push_back(std::move(ep));
          ++used[static_cast<std::size_t>(target.category)];
          ++made;
          placed = true;
        }
        if (!placed) {
          carried = want - e;  // the next world takes the rest
          break;
        }
      }
    }
    if (made < count) {
      return Infeasible(fmt::format("suite '{}': the {} worlds give only {} of {} episodes with a free start that hides "
                                    "the target",
                                    name, family, made, count));
    }
  }
  return suite;
}

}  // namespace airhunt::bench
