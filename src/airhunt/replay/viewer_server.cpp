#include "airhunt/replay/viewer_server.hpp"

#include <fmt/format.h>
#include <httplib.h>

#include <filesystem>
#include <fstream>
#include <optional>

#include "airhunt/world/generator.hpp"

namespace airhunt::replay {

std::string ViewerOptions::Validate() const {
  if (port < 0 || port > 65535) return fmt::format("port = {} must be in [0, 65535]", port);
  if (host.empty()) return "host must not be empty";
  if (const std::string w = world.Validate(); !w.empty()) return "world: " + w;
  return "";
}

struct ViewerServer::Impl {
  httplib::Server server;
  std::string replay_path;
  std::string world_json;  // empty: no world
  nlohmann::json info;
  int port = 0;
};

ViewerServer::ViewerServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ViewerServer::~ViewerServer() { Stop(); }

Result<std::unique_ptr<ViewerServer>> ViewerServer::Create(const std::string& replay_path, const ReplayLog& log,
                                                           const ViewerOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) return InvalidArgument("viewer options: " + why);
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(fs::path(options.web_dir) / "index.html", ec)) {
    return NotFound(fmt::format("viewer page '{}/index.html' not found; build it with -DAIRHUNT_BUILD_VIEWER=ON "
                                "(needs npm) or pass --web-dir",
                                options.web_dir));
  }
  auto impl = std::make_unique<Impl>();
  impl->replay_path = replay_path;
  impl->info = {{"path", replay_path},
                {"bytes", fs::file_size(replay_path, ec)},
                {"complete", log.complete},
                {"truncation", log.truncation},
                {"records", log.record_count},
                {"world", !log.world && !log.header.world_family.empty()},
                {"world_in_replay", log.world.has_value()}};
  // A format-2 replay carries its world (the page draws the `world` record); older ones name a
  // generated world, regenerated here.
  if (!log.world && !log.header.world_family.empty()) {
    world::GeneratorOptions g;
    g.family = log.header.world_family;
    g.seed = log.header.world_seed;
    g.size_m = log.header.world_size_m;
    auto scene = world::GenerateScene(g);
    if (!scene.ok()) return scene.status().WithContext("regenerating the replay's world");
    auto caster = world::RayCaster::Create(*scene);
    if (!caster.ok()) return caster.status();
    auto raster = RasterizeWorld(*scene, **caster, options.world);
    if (!raster.ok()) return raster.status();
    impl->world_json = WorldRasterToJson(*raster, *scene).dump();
  }
  Impl* p = impl.get();
  p->server.set_mount_point("/", options.web_dir);
  p->server.Get("/api/info", [p](const httplib::Request&, httplib::Response& res) {
    res.set_content(p->info.dump(), "application/json");
  });
  p->server.Get("/api/world", [p](const httplib::Request&, httplib::Response& res) {
    if (p->world_json.empty()) {
      res.status = 404;
      res.set_content(R"({"error":"the replay names no generated world"})", "application/json");
      return;
    }
    res.set_content(p->world_json, "application/json");
  });
  p->server.Get("/api/replay", [p](const httplib::Request&, httplib::Response& res) {
    std::ifstream f(p->replay_path, std::ios::binary);
    if (!f) {
      res.status = 404;
      res.set_content("replay file is gone", "text/plain");
      return;
    }
    std::string bytes((std::istreambuf_iterator<char>(f)), {});
    // Opaque bytes: the page inflates them with DecompressionStream (no Content-Encoding, so the
    // browser hands over the gzip stream as it is, truncation included).
    res.set_content(std::move(bytes), "application/octet-stream");
  });
  p->port = options.port == 0 ? p->server.bind_to_any_port(options.host)
                              : (p->server.bind_to_port(options.host, options.port) ? options.port : -1);
  if (p->port <= 0) {
    return Unavailable(fmt::format("cannot listen on {}:{} (port in use?)", options.host, options.port));
  }
  return std::unique_ptr<ViewerServer>(new ViewerServer(std::move(impl)));
}

int ViewerServer::port() const { return impl_->port; }

Status ViewerServer::Run() {
  if (!impl_->server.listen_after_bind()) return Unavailable("viewer server stopped with an error");
  return Status::Ok();
}

void ViewerServer::Stop() {
  if (impl_) impl_->server.stop();
}

}  // namespace airhunt::replay
