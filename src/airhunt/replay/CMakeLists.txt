# Replay: the episode log (write/read), value-map deltas, keyframe images, top-down figures and
# the viewer's HTTP server. The browser viewer itself lives in web/ (option AIRHUNT_BUILD_VIEWER).
find_package(ZLIB REQUIRED)
# cpp-httplib: Debian builds it with OpenSSL/zlib/brotli and the header's layout follows those
# defines, so take them from its pkg-config file (as tests/reasoning does).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

airhunt_module(NAME replay
  SOURCES codec.cpp records.cpp writer.cpp reader.cpp value_delta.cpp frame.cpp figure.cpp world_raster.cpp
    viewer_server.cpp world_record.cpp episode_recorder.cpp
  DEPS airhunt::core airhunt::map airhunt::world airhunt::sim airhunt::reasoning airhunt::perception
    airhunt::planning airhunt::mission airhunt::harness nlohmann_json::nlohmann_json
  PRIVATE_LIBS fmt::fmt ZLIB::ZLIB PkgConfig::CPPHTTPLIB Threads::Threads)
