#pragma once
/// @file
/// The HTTP server behind `airhunt view`: serves the bundled viewer page (web/, built with npm) and
/// the replay through an API, on localhost.
///
/// Routes: GET / and static files from `web_dir`; GET /api/replay (the replay file's bytes,
/// gzip'd JSON lines: the page decompresses and parses them itself, so a damaged file gives the
/// page's own error); GET /api/world (WorldRasterToJson of the regenerated world, or 404 when
/// the header names no family); GET /api/info (path, size, whether the C++ reader found the
/// file complete, and its truncation message).
///
/// Every request passes two checks before routing: its decoded path holds no control character
/// (a NUL would cut the file name the static handler opens: `/index.html%00.js` served
/// index.html as JavaScript) -> 400; its Host header names this server (AllowedViewerHost) -> 421,
/// so a page whose DNS name was rebound to 127.0.0.1 cannot read the API.

#include <memory>
#include <string>

#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/replay/records.hpp"
#include "airhunt/replay/world_raster.hpp"

namespace airhunt::replay {

struct ViewerOptions {
  std::string host = "127.0.0.1";  ///< localhost only: the viewer has no authentication
  int port = 8080;                 ///< 0 = any free port
  std::string web_dir;             ///< folder holding index.html and the bundle
  WorldRasterOptions world;        ///< raster sent as the 3D world
  [[nodiscard]] std::string Validate() const;
};

/// True when `host` (a name or an address, IPv6 with or without brackets) is a loopback
/// address or "localhost": binding anywhere else exposes the unauthenticated viewer.
[[nodiscard]] bool IsLoopbackHost(const std::string& host);

/// True when the Host header value `host_header` may reach a viewer bound to `bound_host`:`port`:
/// "localhost", an IP literal (a DNS rebinding attack needs a name the attacker controls) or
/// `bound_host`, each with no port or with `port`. An empty header is refused.
[[nodiscard]] bool AllowedViewerHost(const std::string& host_header, const std::string& bound_host, int port);

class ViewerServer {
 public:
  /// Checks options and web_dir/index.html, regenerates the world named by `log`'s header (when
  /// any) and binds the port. Errors: kInvalidArgument (options), kNotFound (no index.html),
  /// kUnavailable (port in use), generator errors.
  static Result<std::unique_ptr<ViewerServer>> Create(const std::string& replay_path, const ReplayLog& log,
                                                      const ViewerOptions& options);
  ~ViewerServer();
  ViewerServer(const ViewerServer&) = delete;
  ViewerServer& operator=(const ViewerServer&) = delete;

  /// The bound port (the chosen one when options.port was 0).
  [[nodiscard]] int port() const;
  /// Serves until Stop() (from another thread or a signal handler's thread).
  Status Run();
  void Stop();

  struct Impl;

 private:
  explicit ViewerServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace airhunt::replay
