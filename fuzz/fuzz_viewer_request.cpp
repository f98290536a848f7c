// The viewer's checks of each request before routing (replay/viewer_server.hpp): the Host header
// parsed against the bound host and port (DNS rebinding, IPv6 brackets, ports). Input: Host
// header, "\n=====\n", bound host.
#include "airhunt/replay/viewer_server.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = airhunt::fuzz;
  const std::vector<std::string> parts = fz::SplitParts(fz::AsString(data, size), 2);
  (void)airhunt::replay::IsLoopbackHost(parts[1]);
  (void)airhunt::replay::AllowedViewerHost(parts[0], parts[1], 8080);
  (void)airhunt::replay::AllowedViewerHost(parts[0], "127.0.0.1", 0);
  return 0;
}
