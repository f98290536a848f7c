airhunt_test(NAME replay_log SOURCES replay_log_test.cpp DEPS airhunt::replay)
airhunt_test(NAME replay_value_delta SOURCES value_delta_test.cpp DEPS airhunt::replay)
airhunt_test(NAME replay_frame SOURCES frame_test.cpp DEPS airhunt::replay)
airhunt_test(NAME replay_figure SOURCES figure_test.cpp DEPS airhunt::replay)
airhunt_test(NAME replay_size_budget SOURCES size_budget_test.cpp DEPS airhunt::replay LABELS integration)
# Fixture writer for the viewer's browser test (web/CMakeLists.txt); not a gtest.
add_executable(replay_fixture make_fixture.cpp)
target_link_libraries(replay_fixture PRIVATE airhunt::replay airhunt_warnings)
# The browser test (web/, label integration) runs it: build it with the integration tests.
set_property(GLOBAL APPEND PROPERTY AIRHUNT_TESTS_integration replay_fixture)
airhunt_test(NAME replay_world_raster SOURCES world_raster_test.cpp DEPS airhunt::replay)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
airhunt_test(NAME replay_viewer_server SOURCES viewer_server_test.cpp DEPS airhunt::replay PkgConfig::CPPHTTPLIB)
