// `airhunt figure REPLAY --out fig.png`: the paper-style top-down figure of an episode.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "airhunt/core/logging.hpp"
#include "airhunt/replay/figure.hpp"
#include "airhunt/replay/reader.hpp"
#include "command.hpp"

namespace airhunt::app {

void AddFigureCommand(CLI::App& app, Action* action) {
  struct Args {
    std::string replay;
    std::string out;
    std::string config;
    bool allow_truncated = false;
    bool no_world = false;
    bool json = false;
    replay::FigureOptions figure;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("figure", "Draw the top-down figure of a replay: trajectory, start and target "
                                               "over the value map and the world");
  cmd->add_option("replay", a->replay, "replay file (.replay.gz) written by `airhunt run --out`")->required();
  cmd->add_option("--out", a->out, "output PNG")->required();
  cmd->add_option("--config", a->config, "YAML file whose `figure:` section holds figure options (flags override it)");
  cmd->add_option("--metres-per-pixel", a->figure.metres_per_pixel, "ground resolution [m/px]")->capture_default_str();
  cmd->add_option("--at", a->figure.at_time_s, "episode time of the figure [s]; < 0 = the whole episode")
      ->capture_default_str();
  cmd->add_flag("--no-world", a->no_world, "do not regenerate and draw the world underneath");
  cmd->add_flag("--allow-truncated", a->allow_truncated, "draw what a killed run's replay holds");
  cmd->add_flag("--json", a->json, "print a JSON summary");
  cmd->callback([a, action, cmd] {
    *action = [a, cmd] {
      replay::FigureOptions opts = a->figure;
      if (!a->config.empty()) {
        replay::FigureOptions from_file;
        if (Status s = LoadOptionsFromYamlFile(a->config, &from_file, "figure"); !s.ok()) return ReportError(s);
        if (cmd->count("--metres-per-pixel") == 0) opts.metres_per_pixel = from_file.metres_per_pixel;
        if (cmd->count("--at") == 0) opts.at_time_s = from_file.at_time_s;
        opts.draw_world = from_file.draw_world;
        opts.draw_value_map = from_file.draw_value_map;
        opts.value_alpha = from_file.value_alpha;
        opts.margin_m = from_file.margin_m;
        opts.trajectory_width_px = from_file.trajectory_width_px;
        opts.max_side_px = from_file.max_side_px;
      }
      if (a->no_world) opts.draw_world = false;
      if (const std::string why = opts.Validate(); !why.empty()) return ReportError(InvalidArgument("--" + why));
      replay::ReadOptions ro;
      ro.allow_truncated = a->allow_truncated;
      ro.skip_frame_bytes = true;
      auto log = replay::ReadReplay(a->replay, ro);
      if (!log.ok()) return ReportError(log.status());
      if (!log->complete) Logger().warn("{}", log->truncation);
      if (Status s = replay::WriteTopDownFigure(*log, opts, a->out); !s.ok()) return ReportError(s);
      Logger().info("figure of {} ({} poses) -> {}", a->replay, log->poses.size(), a->out);
      if (a->json) {
        std::cout << nlohmann::json{{"replay", a->replay}, {"out", a->out}, {"poses", log->poses.size()},
                                    {"complete", log->complete}}
                         .dump(-1, ' ', false, kReplaceInvalidUtf8)
                  << "\n";
      } else {
        std::cout << a->out << "\n";
      }
      return kExitOk;
    };
  });
}

}  // namespace airhunt::app
