// `airhunt run`: one episode (DESIGN.md §7). Flags → EpisodeSpec + MissionConfig → RunEpisode.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "airhunt/bench/runner.hpp"
#include "airhunt/bench/suite.hpp"
#include "airhunt/core/clock.hpp"
#include "airhunt/core/data_path.hpp"
#include "airhunt/core/input_file.hpp"
#include "airhunt/core/logging.hpp"
#include "airhunt/core/output_file.hpp"
#include "airhunt/harness/episode_runner.hpp"
#include "airhunt/planning/tour_record.hpp"
#include "airhunt/reasoning/openai_client.hpp"
#include "airhunt/reasoning/prompt_template.hpp"
#include "airhunt/replay/episode_recorder.hpp"
#include "command.hpp"

namespace airhunt::app {
namespace {

struct RunFlags {
  std::string family;
  std::optional<std::uint64_t> seed;
  std::optional<std::uint64_t> run_seed;
  std::string instruction;
  std::optional<std::uint32_t> target_id;
  std::string method = "airhunt";
  std::string config_file;
  bool json = false;
  bool print_config = false;
  std::string out_dir;
  // VLM back end (overrides vlm.* of the config when given).
  std::string vlm;
  std::string vlm_url;
  std::string vlm_model;
  std::string prompts_dir;  // "" = DataFilePath("prompts")
  // A benchmark episode instead of --world/--seed (the same world, target, start, limits and run
  // seed as `airhunt bench` uses, so one run of a sweep can be replayed with --out).
  std::string suite;
  std::optional<std::uint64_t> suite_seed;
  std::string episode;
  int run = 0;
  std::string events_file;  // every runner event as one JSON line (debugging)
  std::string record_tours_file;  // every tour problem as one JSON line (planning/tour_record.hpp)
};

// --suite S --episode ID [--suite-seed N] [--run R]: the spec `airhunt bench` runs for that key.
Status SpecFromSuite(const RunFlags& flags, harness::EpisodeSpec* spec, harness::EpisodeConfig* config) {
  return bench::SpecFromSuite(flags.suite, flags.suite_seed, flags.episode, flags.method, flags.run, spec, config);
}

// --vlm openai: the real back end under the real-time executor. The CLI reads the API key from
// the environment (the library never does) and asks one Task-0 question before the episode, so a
// server that is down or rejects the key fails here, at once and naming the URL, instead of
// after minutes of an episode whose every query fails.
Status SetUpOpenAi(const RunFlags& flags, const std::string& instruction, harness::EpisodeConfig* config,
                   harness::RunHooks* hooks, const Clock& clock) {
  namespace rs = reasoning;
  config->vlm.backend = "openai";
  // A real model answers in real seconds, so the episode runs on the wall clock whatever
  // mission.executor said; said here and recorded in result.json ("executor"), not silent.
  if (config->mission.executor != mission::ExecutorKind::kRealTime) {
    Logger().warn("--vlm openai: the episode runs in real time (mission.executor = realtime, not sim); "
                  "result.json says \"executor\": \"realtime\"");
    config->mission.executor = mission::ExecutorKind::kRealTime;
  }
  if (!flags.vlm_url.empty()) config->vlm.openai.base_url = flags.vlm_url;
  if (!flags.vlm_model.empty()) config->vlm.openai.model = flags.vlm_model;
  const rs::OpenAiClientOptions options = config->vlm.openai;
  if (const std::string why = options.Validate(); !why.empty()) return InvalidArgument("vlm.openai: " + why);
  std::string api_key;
  if (!options.api_key_env.empty()) {
    if (const char* value = std::getenv(options.api_key_env.c_str()); value != nullptr) {
      api_key = value;
    } else {
      Logger().warn("environment variable '{}' is not set; sending no API key", options.api_key_env);
    }
  }
  const std::string prompts_dir = flags.prompts_dir.empty() ? DataFilePath("prompts") : flags.prompts_dir;
  Result<rs::PromptSet> prompts = rs::LoadPromptSet(prompts_dir);
  if (!prompts.ok()) return prompts.status();
  rs::OpenAiCompatibleVlm probe(options, *prompts, api_key, clock);
  Logger().info("checking the VLM server at {}", probe.Endpoint());
  const rs::Task0Request question{instruction.empty() ? std::string("the red car") : instruction, 3};
  const rs::BackendReply reply = probe.Answer(question, clock.NowSeconds(), std::stop_token{});
  if (!reply.status.ok()) {
    return Status(reply.status.code() == StatusCode::kInvalidArgument ? StatusCode::kUnavailable : reply.status.code(),
                  "VLM server " + probe.Endpoint() + " (model '" + options.model + "') did not answer: " +
                      reply.status.message());
  }
  hooks->make_backend = [options, prompts = *prompts, api_key, &clock]() -> std::unique_ptr<rs::VlmBackend> {
    return std::make_unique<rs::OpenAiCompatibleVlm>(options, prompts, api_key, clock);
  };
  return Status::Ok();
}

Status WriteText(const std::filesystem::path& path, const std::string& text) {
  return WriteFileAtomically(path.string(), text);
}

int RunRun(const RunFlags& flags) {
  Result<mission::Method> method = mission::ParseMethod(flags.method);
  if (!method.ok()) return ReportError(method.status().WithContext("--method"));
  harness::EpisodeConfig config;
  if (!flags.config_file.empty()) {
    Result<harness::EpisodeConfig> loaded = harness::LoadEpisodeConfig(flags.config_file);
    if (!loaded.ok()) return ReportError(loaded.status());
    config = std::move(*loaded);
  }
  if (!flags.vlm.empty()) {
    if (flags.vlm != "simulated" && flags.vlm != "openai") {
      return ReportError(InvalidArgument("--vlm '" + flags.vlm + "': must be simulated or openai"));
    }
    config.vlm.backend = flags.vlm;
  }
  if ((!flags.vlm_url.empty() || !flags.vlm_model.empty()) && config.vlm.backend != "openai") {
    return ReportError(InvalidArgument("--vlm-url / --vlm-model need --vlm openai"));
  }
  if (flags.print_config) {
    if (!flags.family.empty()) config.world.family = flags.family;
    config.world.seed = flags.seed.value_or(config.world.seed);
    std::cout << DumpOptionsToYaml(config);
    return kExitOk;
  }
  harness::EpisodeSpec spec;
  spec.method = *method;
  if (!flags.suite.empty()) {
    if (!flags.family.empty() || flags.seed.has_value() || !flags.instruction.empty() || flags.target_id) {
      return ReportError(InvalidArgument("--suite/--episode replace --world, --seed, --instruction and --target-id"));
    }
    if (Status s = SpecFromSuite(flags, &spec, &config); !s.ok()) return ReportError(s);
  } else {
    if (flags.family.empty() || !flags.seed.has_value()) {
      return ReportError(InvalidArgument("give --world FAMILY --seed N, or --suite S --episode ID"));
    }
    spec.family = flags.family;
    spec.world_seed = *flags.seed;
    spec.run_seed = flags.run_seed.value_or(*flags.seed);
    spec.instruction = flags.instruction;
    spec.target_id = flags.target_id;
  }

  std::unique_ptr<replay::EpisodeRecorder> recorder;
  std::string replay_path;
  harness::RunHooks hooks;
  SteadyClock vlm_clock;  // outlives the episode's back ends
  if (config.vlm.backend == "openai") {
    if (Status s = SetUpOpenAi(flags, spec.instruction, &config, &hooks, vlm_clock); !s.ok()) return ReportError(s);
  }
  if (!flags.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(flags.out_dir, ec);
    if (ec) return ReportError(IoError("--out '" + flags.out_dir + "': " + ec.message()));
    config.world.family = spec.family;
    config.world.seed = spec.world_seed;
    if (Status s = WriteText(std::filesystem::path(flags.out_dir) / "config.yaml", DumpOptionsToYaml(config)); !s.ok()) {
      return ReportError(s);
    }
    // The replay (src/airhunt/replay/README.md): `airhunt view|figure DIR/episode.replay.gz`,
    // written under a temporary name and renamed once complete (core/output_file.hpp).
    replay_path = (std::filesystem::path(flags.out_dir) / "episode.replay.gz").string();
    recorder = std::make_unique<replay::EpisodeRecorder>(TemporaryPathFor(replay_path), replay::RecorderOptions{},
                                                         nlohmann::json{{"command", "run"}});
    hooks.observer = recorder.get();
  }
  std::unique_ptr<OutputFile> events;
  if (!flags.events_file.empty()) {
    Result<std::unique_ptr<OutputFile>> opened = OutputFile::Open(flags.events_file);
    if (!opened.ok()) return ReportError(opened.status().WithContext("--events"));
    events = std::move(*opened);
    hooks.on_event = [out = events.get()](const mission::EpisodeEvent& e) {
      out->Write(JsonText(nlohmann::json{{"t", e.t_s}, {"kind", e.kind}, {"data", e.payload}}) + "\n");
    };
  }
  std::unique_ptr<OutputFile> tours;
  if (!flags.record_tours_file.empty()) {
    Result<std::unique_ptr<OutputFile>> opened = OutputFile::Open(flags.record_tours_file);
    if (!opened.ok()) return ReportError(opened.status().WithContext("--record-tours"));
    tours = std::move(*opened);
    const double threshold = config.exploration.planner.two_stage_value_threshold;
    hooks.on_plan = [out = tours.get(), threshold](double t, const planning::ExplorationPlan& plan) {
      if (plan.tour_problem.values.empty()) return;
      out->Write(planning::FormatTourRecord({t, plan.strategy, threshold, plan.tour_problem}) + "\n");
    };
  }
  hooks.progress = [](double t, double limit) {
    if (static_cast<int>(t) % 30 == 0) Logger().debug("episode: t = {:.0f} / {:.0f} s", t, limit);
  };
  Logger().info("run: {} seed {} method {}", spec.family, spec.world_seed, flags.method);
  Result<harness::EpisodeResult> result = harness::RunEpisode(spec, config, hooks);
  if (!result.ok()) {
    if (recorder) {
      std::error_code ec;
      std::filesystem::remove(recorder->path(), ec);  // no half replay left behind
    }
    return ReportError(result.status());
  }
  nlohmann::json j = harness::ToJson(*result);
  // --vlm openai runs in real time whatever the config said: the result says so (issue 23).
  j["executor"] = config.mission.executor == mission::ExecutorKind::kRealTime ? "realtime" : "sim";
  // Streams written during the episode: a failed write (disk full, /dev/full) fails the run.
  bool write_failed = false;
  for (const auto& [flag, file] : {std::pair{"--events", events.get()}, std::pair{"--record-tours", tours.get()}}) {
    if (file == nullptr) continue;
    if (Status s = file->Commit(); !s.ok()) {
      ReportError(s.WithContext(flag));
      write_failed = true;
    }
  }
  if (!flags.out_dir.empty()) {
    if (Status s = WriteText(std::filesystem::path(flags.out_dir) / "result.json", JsonText(j, 2) + "\n"); !s.ok()) {
      return ReportError(s);
    }
  }
  // A recording that failed (disk full, ...) loses the replay's tail only: the result above is
  // written and printed, and the exit code says that something went wrong. The partial replay
  // keeps its temporary name; a complete one is renamed to episode.replay.gz.
  bool replay_failed = recorder && (!recorder->status().ok() || !recorder->finished());
  if (recorder && !replay_failed) {
    if (Status s = CommitTemporaryFile(recorder->path(), replay_path); !s.ok()) {
      Logger().error("{}", s.ToString());
      replay_failed = true;
    } else {
      Logger().info("replay: {} ({} records); open it with `airhunt view {}`", replay_path,
                    recorder->records_written(), replay_path);
    }
  } else if (replay_failed) {
    Logger().error("{} (the records before the error are in '{}', readable with --allow-truncated; result.json is "
                   "complete)",
                   recorder->status().ok() ? "the replay did not finish" : recorder->status().ToString(),
                   recorder->path());
  }
  if (flags.json) {
    std::cout << JsonText(j) << "\n";
  } else {
    const harness::EpisodeResult& r = *result;
    std::printf("episode   %s seed %llu, method %s\n", r.family.c_str(), static_cast<unsigned long long>(r.world_seed),
                r.method.c_str());
    std::printf("task      \"%s\" (target %u: %s)\n", r.instruction.c_str(), r.target_id, r.target_description.c_str());
    std::printf("outcome   %s (%s)\n", r.success ? "SUCCESS" : "failure", harness::FailureReasonName(r.failure));
    std::printf("metrics   SPL %.3f, DTG %.1f m, FT %.1f s, path %.1f m (shortest %.1f m), %d VLM queries\n", r.spl,
                r.dtg_m, r.flight_time_s, r.path_length_m, r.shortest_path_m, r.vlm_queries);
    std::printf("speed     %.1fx real time (%.1f s wall)\n", r.sim_speed, r.wall_time_s);
    if (recorder && !replay_failed) std::printf("replay    %s\n", replay_path.c_str());
  }
  return replay_failed || write_failed ? kExitFailure : kExitOk;
}

}  // namespace

void AddRunCommand(CLI::App& app, Action* action) {
  auto flags = std::make_shared<RunFlags>();
  CLI::App* cmd = app.add_subcommand("run", "Run one episode: a world, an instruction, a method");
  cmd->add_option("--world", flags->family, "world family (downtown, cabinlake, neighborhood, venice)");
  cmd->add_option("--seed", flags->seed, "world seed (also the run seed unless --run-seed)")
      ->transform(SeedCheck());
  cmd->add_option("--run-seed", flags->run_seed, "seed of the VLM, detector, spawn and target pick")
      ->transform(SeedCheck());
  cmd->add_option("--instruction", flags->instruction, "what to find; default: generated for a target picked by the seed")
      ->check(TextCheck());
  cmd->add_option("--target-id", flags->target_id, "target object instance id");
  cmd->add_option("--method", flags->method,
                  "airhunt, rec-task1, rec-task2, value-greedy, scalarization, two-stage, geometric, sequential, naive-async")
      ->capture_default_str();
  cmd->add_option("--suite", flags->suite, "run a benchmark episode instead of --world/--seed: paper, quick or ci");
  cmd->add_option("--suite-seed", flags->suite_seed, "--suite: the suite seed (default: the suite's own)")
      ->transform(SeedCheck());
  cmd->add_option("--episode", flags->episode, "--suite: episode id, e.g. cabinlake-06 (`airhunt bench suite`)");
  cmd->add_option("--run", flags->run, "--suite: run index (the run seed is the one `airhunt bench` uses)");
  cmd->add_option("--config", flags->config_file, "YAML config: any subset of configs/default.yaml (every key, its default and its meaning)");
  cmd->add_flag("--json", flags->json, "print the result as one JSON object");
  cmd->add_flag("--print-config", flags->print_config, "print the effective config as YAML and exit");
  cmd->add_option("--out", flags->out_dir, "write config.yaml, result.json and the replay episode.replay.gz here");
  cmd->add_option("--events", flags->events_file, "write every runner event (state changes, plans, VLM answers) as JSON lines");
  cmd->add_option("--record-tours", flags->record_tours_file,
                  "write every tour problem (values, travel-time matrix, warm start) as JSON lines, for `airhunt sop tours`");
  cmd->add_option("--vlm", flags->vlm,
                  "VLM back end: simulated (default) or openai (an OpenAI-compatible server, real time; "
                  "API key from the variable named by vlm.openai.api_key_env)");
  cmd->add_option("--vlm-url", flags->vlm_url, "--vlm openai: server base URL (without /chat/completions)");
  cmd->add_option("--vlm-model", flags->vlm_model, "--vlm openai: model name");
  cmd->add_option("--prompts", flags->prompts_dir,
                  "--vlm openai: prompt directory (default: DATA/prompts, see --data-dir)");
  cmd->callback([action, flags] { *action = [flags] { return RunRun(*flags); }; });
}

}  // namespace airhunt::app
