#include "airhunt/replay/viewer_server.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <httplib.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <optional>

#include "airhunt/world/generator.hpp"

namespace airhunt::replay {

std::string ViewerOptions::Validate() const {
  if (port < 0 || port > 65535) return FieldError("port", port, "must be in [0, 65535]");
  if (host.empty()) return "host must not be empty";
  if (const std::string w = world.Validate(); !w.empty()) return "world." + w;
  return "";
}

namespace {

// Workers and timeouts. httplib's defaults (max(8, cores - 1) workers, 5 s read and keep-alive
// timeouts) let 20 idle connections stall the next request ~17 s: each idle socket holds a
// worker until its timeout. A browser opens about 6 connections per host; 32 workers leave room
// for many idle ones, and a 2 s timeout frees a worker held by a silent client soon enough.
constexpr std::size_t kViewerWorkers = 32;
constexpr time_t kViewerReadTimeoutS = 2;
constexpr time_t kViewerKeepAliveTimeoutS = 2;
constexpr std::size_t kViewerKeepAliveMaxCount = 100;

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string StripBrackets(const std::string& host) {
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') return host.substr(1, host.size() - 2);
  return host;
}

bool IsIpv4Literal(const std::string& s, in_addr* out) { return inet_pton(AF_INET, s.c_str(), out) == 1; }
bool IsIpv6Literal(const std::string& s, in6_addr* out) { return inet_pton(AF_INET6, s.c_str(), out) == 1; }

bool HasControlCharacter(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](unsigned char c) { return c < 0x20 || c == 0x7f; });
}

}  // namespace

bool IsLoopbackHost(const std::string& host) {
  const std::string h = Lower(StripBrackets(host));
  if (h == "localhost") return true;
  in_addr v4{};
  if (IsIpv4Literal(h, &v4)) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (IsIpv6Literal(h, &v6)) {
    if (IN6_IS_ADDR_LOOPBACK(&v6)) return true;
    return IN6_IS_ADDR_V4MAPPED(&v6) && v6.s6_addr[12] == 127;
  }
  return false;
}

bool AllowedViewerHost(const std::string& host_header, const std::string& bound_host, int port) {
  if (host_header.empty() || HasControlCharacter(host_header)) return false;
  std::string name;
  std::string port_text;
  if (host_header.front() == '[') {
    const std::size_t close = host_header.find(']');
    if (close == std::string::npos) return false;
    name = host_header.substr(1, close - 1);
    const std::string rest = host_header.substr(close + 1);
    if (!rest.empty()) {
      if (rest.front() != ':') return false;
      port_text = rest.substr(1);
    }
    in6_addr v6{};
    if (!IsIpv6Literal(name, &v6)) return false;  // only IPv6 literals go in brackets
  } else {
    const std::size_t colon = host_header.find(':');
    if (colon != std::string::npos) {
      if (host_header.find(':', colon + 1) != std::string::npos) return false;  // bare IPv6: invalid Host
      port_text = host_header.substr(colon + 1);
    }
    name = host_header.substr(0, colon);
  }
  if (!port_text.empty() || host_header.back() == ':') {
    if (port_text.empty() || port_text.size() > 5 ||
        !std::all_of(port_text.begin(), port_text.end(), [](unsigned char c) { return std::isdigit(c); }) ||
        std::stoi(port_text) != port) {
      return false;
    }
  }
  name = Lower(name);
  if (name.empty()) return false;
  if (name == "localhost" || name == Lower(StripBrackets(bound_host))) return true;
  in_addr v4{};
  in6_addr v6{};
  return IsIpv4Literal(name, &v4) || IsIpv6Literal(name, &v6);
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
  p->server.new_task_queue = [] { return new httplib::ThreadPool(kViewerWorkers); };
  p->server.set_read_timeout(kViewerReadTimeoutS, 0);
  p->server.set_keep_alive_timeout(kViewerKeepAliveTimeoutS);
  p->server.set_keep_alive_max_count(kViewerKeepAliveMaxCount);
  // Runs before the static-file handler and the API routes (see the header's contract).
  p->server.set_pre_routing_handler([p, bound_host = options.host](const httplib::Request& req,
                                                                    httplib::Response& res) {
    if (HasControlCharacter(req.path)) {
      res.status = 400;
      res.set_content("bad request: control character in the path", "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (!AllowedViewerHost(req.get_header_value("Host"), bound_host, p->port)) {
      res.status = 421;
      res.set_content("misdirected request: the Host header does not name this viewer", "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  p->server.set_mount_point("/", options.web_dir);
  p->server.Get("/api/info", [p](const httplib::Request&, httplib::Response& res) {
    res.set_content(p->info.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), "application/json");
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
