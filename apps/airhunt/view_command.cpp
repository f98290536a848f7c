// `airhunt view REPLAY [--port P]`: serves the 3D replay viewer on localhost.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "airhunt/core/data_path.hpp"
#include "airhunt/core/logging.hpp"
#include "airhunt/replay/reader.hpp"
#include "airhunt/replay/viewer_server.hpp"
#include "command.hpp"

#ifndef AIRHUNT_VIEWER_DIR
#define AIRHUNT_VIEWER_DIR ""  // the viewer was not built (-DAIRHUNT_BUILD_VIEWER=OFF or no npm)
#endif

namespace airhunt::app {
namespace {

// The viewer page: DATA/web (what `cmake --install` puts beside the binary, or --data-dir's),
// else the page this build made (its path is compiled in), else none ("").
std::string DefaultViewerDirectory() {
  std::error_code ec;
  const std::string installed = DataFilePath("web");
  if (std::filesystem::is_regular_file(installed + "/index.html", ec)) return installed;
  return AIRHUNT_VIEWER_DIR;
}

}  // namespace

void AddViewCommand(CLI::App& app, Action* action) {
  struct Args {
    std::string replay;
    bool allow_truncated = false;
    bool check = false;
    bool json = false;
    replay::ViewerOptions viewer;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("view", "Serve the 3D replay viewer of a replay on localhost");
  cmd->add_option("replay", a->replay, "replay file (.replay.gz)")->required();
  cmd->add_option("--port", a->viewer.port, "TCP port (0 = any free port)")->capture_default_str();
  cmd->add_option("--host", a->viewer.host, "address to listen on")->capture_default_str();
  cmd->add_option("--web-dir", a->viewer.web_dir,
                  "folder of the built viewer page (default: DATA/web when installed, else this build's page)");
  cmd->add_option("--world-cell", a->viewer.world.cell_m, "world raster cell sent to the page [m]")->capture_default_str();
  cmd->add_flag("--allow-truncated", a->allow_truncated, "serve a killed run's replay (the page shows what it holds)");
  cmd->add_flag("--check", a->check, "only read and check the replay, print its summary, do not serve");
  cmd->add_flag("--json", a->json, "print the URL (or the --check summary) as one JSON object");
  cmd->callback([a, action] {
    *action = [a] {
      if (!a->check && !replay::IsLoopbackHost(a->viewer.host)) {
        // Said before the replay is read, so the warning comes first whatever fails after.
        Logger().warn("--host {}: the viewer is reachable from other machines and has no authentication; "
                      "anyone who can reach this address can read the replay (use 127.0.0.1 unless you "
                      "mean it)",
                      a->viewer.host);
      }
      if (a->viewer.web_dir.empty()) a->viewer.web_dir = DefaultViewerDirectory();
      replay::ReadOptions ro;
      ro.allow_truncated = a->allow_truncated;
      ro.skip_frame_bytes = true;
      auto log = replay::ReadReplay(a->replay, ro);
      if (!log.ok()) return ReportError(log.status());
      if (!log->complete) Logger().warn("{}", log->truncation);
      if (a->check) {
        const nlohmann::json j = {{"replay", a->replay},         {"records", log->record_count},
                                  {"complete", log->complete},   {"duration_s", log->Duration()},
                                  {"poses", log->poses.size()},  {"vlm_queries", log->vlm_queries.size()},
                                  {"frames", log->frames.size()}, {"value_snapshots", log->values.size()},
                                  {"tours", log->tours.size()},  {"cluster_sets", log->clusters.size()},
                                  {"transitions", log->transitions.size()}, {"objects", log->objects.size()},
                                  {"detections", log->detections.size()},
                                  {"format_version", log->header.format_version},
                                  {"world_primitives", log->world ? static_cast<long>(log->world->primitives.size()) : -1},
                                  {"outcome", log->end ? log->end->outcome : ""},
                                  {"web_dir", a->viewer.web_dir}};
        std::cout << (a->json ? JsonText(j) : JsonText(j, 2)) << "\n";
        return kExitOk;
      }
      if (a->viewer.web_dir.empty()) {
        return ReportError(Unavailable("this airhunt was built without the viewer page; configure with "
                                       "-DAIRHUNT_BUILD_VIEWER=ON (needs npm) or pass --web-dir"));
      }
      auto server = replay::ViewerServer::Create(a->replay, *log, a->viewer);
      if (!server.ok()) return ReportError(server.status());
      const std::string url = fmt::format("http://{}:{}/", a->viewer.host, (*server)->port());
      if (a->json) {
        std::cout << JsonText(nlohmann::json{{"url", url}, {"port", (*server)->port()}}) << std::endl;
      } else {
        std::cout << url << std::endl;
      }
      Logger().info("serving the replay viewer of {} at {} (Ctrl-C to stop)", a->replay, url);
      if (Status s = (*server)->Run(); !s.ok()) return ReportError(s);
      return kExitOk;
    };
  });
}

}  // namespace airhunt::app
