airhunt_test(NAME replay_log SOURCES replay_log_test.cpp DEPS airhunt::replay)
airhunt_test(NAME replay_value_delta SOURCES value_delta_test.cpp DEPS airhunt::replay)
airhunt_test(NAME replay_frame SOURCES frame_test.cpp DEPS airhunt::replay)
airhunt_test(NAME replay_figure SOURCES figure_test.cpp DEPS airhunt::replay)
airhunt_test(NAME replay_size_budget SOURCES size_budget_test.cpp DEPS airhunt::replay LABELS integration)
# Fixture writer for the viewer's browser test (web/CMakeLists.txt); not a gtest.
add_executable(replay_fixture make_fixture.cpp)
target_link_libraries(replay_fixture PRIVATE airhunt::replay airhunt_warnings)
