// `airhunt demo` (what `make demo` runs): one default episode with the simulated VLM, a readable
// summary, the episode's replay and a top-down figure of it (trajectory over the value map).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <algorithm>
#include <optional>

#include <fmt/format.h>

#include "airhunt/bench/mission_episode.hpp"
#include "airhunt/bench/runner.hpp"
#include "airhunt/bench/suite.hpp"
#include "airhunt/core/logging.hpp"
#include "airhunt/core/output_file.hpp"
#include "airhunt/harness/episode_runner.hpp"
#include "airhunt/replay/episode_recorder.hpp"
#include "airhunt/replay/figure.hpp"
#include "airhunt/replay/reader.hpp"
#include "airhunt/world/generator.hpp"
#include "airhunt/world/ray_caster.hpp"
#include "command.hpp"

namespace airhunt::app {
namespace {

struct DemoFlags {
  /// The demo flies a benchmark episode of the paper regime (docs/bench.md): the first episode of
  /// the quick suite unless told otherwise, so what `make demo` shows is a draw from the
  /// benchmark's distribution, not an episode picked for its outcome.
  std::string suite = "quick";
  std::string episode;  // "" = the suite's first
  std::string method = "airhunt";
  std::string out_dir = "demo-out";
  std::string figure;  // "" = OUT/airhunt_demo.png
};

int RunDemo(const DemoFlags& flags) {
  Result<mission::Method> method = mission::ParseMethod(flags.method);
  if (!method.ok()) return ReportError(method.status().WithContext("--method"));
  Result<bench::Suite> suite = bench::BuildSuite(flags.suite, std::nullopt);
  if (!suite.ok()) return ReportError(suite.status().WithContext("--suite"));
  const auto episode = std::find_if(suite->episodes.begin(), suite->episodes.end(), [&](const bench::EpisodeSpec& e) {
    return flags.episode.empty() || e.id == flags.episode;
  });
  if (episode == suite->episodes.end()) {
    return ReportError(InvalidArgument("--episode '" + flags.episode + "': not in suite '" + flags.suite +
                                       "' (list them with `airhunt bench suite --suite " + flags.suite + "`)"));
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(flags.out_dir, ec);
  if (ec) return ReportError(IoError("--out '" + flags.out_dir + "': " + ec.message()));
  const std::string replay_path = (fs::path(flags.out_dir) / "episode.replay.gz").string();
  const std::string figure_path = flags.figure.empty() ? (fs::path(flags.out_dir) / "airhunt_demo.png").string() : flags.figure;

  harness::EpisodeConfig config;
  harness::EpisodeSpec spec;
  bench::ToMission(*episode, *method, bench::RunSeed(*suite, bench::RunKey{episode->id, flags.method, 0}), &spec,
                   &config);
  Result<world::Scene> scene = world::GenerateScene(bench::WorldOptionsOf(*episode));
  if (!scene.ok()) return ReportError(scene.status());
  Result<std::unique_ptr<world::RayCaster>> caster = world::RayCaster::Create(*scene);
  if (!caster.ok()) return ReportError(caster.status());

  // Under a temporary name until complete (core/output_file.hpp), as `run --out` does.
  replay::EpisodeRecorder recorder(TemporaryPathFor(replay_path), replay::RecorderOptions{},
                                   nlohmann::json{{"command", "demo"}});
  harness::RunHooks hooks;
  hooks.cached_scene = &*scene;
  hooks.cached_caster = caster->get();
  hooks.observer = &recorder;
  Result<harness::EpisodeResult> run = harness::RunEpisode(spec, config, hooks);
  if (!run.ok()) return ReportError(run.status());
  const harness::EpisodeResult& r = *run;

  std::printf("AirHunt demo: episode %s of the %s suite (the paper regime: target hidden from the start), a %s "
              "world (seed %llu, %.0f m x %.0f m), method %s\n",
              episode->id.c_str(), flags.suite.c_str(), episode->family.c_str(),
              static_cast<unsigned long long>(episode->world_seed), scene->size_x_m, scene->size_y_m, r.method.c_str());
  std::printf("  instruction   \"%s\"\n", r.instruction.c_str());
  std::printf("  target        object %u, %s\n", r.target_id, r.target_description.c_str());
  std::printf("  outcome       %s (%s)\n", r.success ? "SUCCESS: stopped within 5 m of the target" : "failure",
              harness::FailureReasonName(r.failure));
  std::printf("  flight        %.1f s, %.1f m flown (straight-line bound %.1f m), SPL %.3f, DTG %.1f m\n",
              r.flight_time_s, r.path_length_m, r.shortest_path_m, r.spl, r.dtg_m);
  std::printf("  VLM           %d queries (simulated, answered while the drone kept flying)\n", r.vlm_queries);
  const harness::ValueSignal& v = r.value_signal;
  const auto auroc = [](const std::optional<double>& a) { return a ? fmt::format("{:.3f}", *a) : std::string("n/a"); };
  std::printf("  value signal  AUROC at the target's surroundings %s after the first answer (t = %.1f s), %s at the "
              "end (0.5 = none); toward the target's bearing %s at %.0f s, %s at the end; SGCP precedence in %.0f %% of %d "
              "plans; cluster values spread %.2f\n",
              auroc(v.auroc_first).c_str(), v.first_t_s, auroc(v.auroc_end).c_str(), auroc(v.bearing_auroc_init).c_str(),
              harness::ValueSignal::kInitTimeS, auroc(v.bearing_auroc_end).c_str(), 100.0 * v.precedence_share, v.plans,
              v.value_spread_median);
  std::printf("  speed         %.1fx real time (%.2f s of wall time, replay recording included)\n", r.sim_speed,
              r.wall_time_s);
  std::printf("  timings [ms]  value map %.3f, frontiers %.3f, tour %.3f, trajectory %.3f (medians)\n",
              r.timing_ms.at("value_map"), r.timing_ms.at("frontier_viewpoint"), r.timing_ms.at("global_tour"),
              r.timing_ms.at("trajectory"));
  if (!recorder.status().ok()) return ReportError(recorder.status());
  if (!recorder.finished()) return ReportError(Internal("the replay '" + recorder.path() + "' did not finish"));
  if (Status s = CommitTemporaryFile(recorder.path(), replay_path); !s.ok()) return ReportError(s);

  // The figure is drawn from the replay, as `airhunt figure` would: what the file holds is what
  // the picture shows.
  replay::ReadOptions ro;
  ro.skip_frame_bytes = true;
  Result<replay::ReplayLog> log = replay::ReadReplay(replay_path, ro);
  if (!log.ok()) return ReportError(log.status());
  replay::FigureOptions figure;
  figure.metres_per_pixel = 0.5;
  if (Status s = replay::WriteTopDownFigure(*log, figure, figure_path); !s.ok()) return ReportError(s);
  const auto replay_bytes = static_cast<double>(fs::file_size(replay_path, ec));
  std::printf("  replay        %s (%.2f MB: %zu records, %zu value snapshots, %zu keyframe images; %.1f kB per "
              "simulated second)\n",
              replay_path.c_str(), replay_bytes / 1e6, log->record_count, log->values.size(), log->frames.size(),
              r.sim_time_s > 0.0 ? replay_bytes / 1e3 / r.sim_time_s : 0.0);
  std::printf("  figure        %s (trajectory magenta over the value map, start cyan, target red ring, last tour white)\n",
              figure_path.c_str());
  std::printf("  view it       airhunt view %s   (then open the printed URL)\n", replay_path.c_str());
  return kExitOk;
}

}  // namespace

void AddDemoCommand(CLI::App& app, Action* action) {
  auto flags = std::make_shared<DemoFlags>();
  CLI::App* cmd = app.add_subcommand("demo", "Run the demo: one episode with the simulated VLM, a summary, its replay "
                                             "and a PNG figure");
  cmd->add_option("--suite", flags->suite, "benchmark suite whose episode to fly (paper, quick, ci, far)")->capture_default_str();
  cmd->add_option("--episode", flags->episode, "episode id (default: the suite's first; `airhunt bench suite`)");
  cmd->add_option("--method", flags->method, "method name")->capture_default_str();
  cmd->add_option("--out", flags->out_dir, "output folder: episode.replay.gz and the figure")->capture_default_str();
  cmd->add_option("--figure", flags->figure, "PNG figure path (default: OUT/airhunt_demo.png)");
  cmd->callback([action, flags] { *action = [flags] { return RunDemo(*flags); }; });
}

}  // namespace airhunt::app
