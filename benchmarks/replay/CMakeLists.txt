airhunt_benchmark(NAME replay_log SOURCES replay_log_benchmark.cpp DEPS airhunt::replay)
target_include_directories(bench_replay_log PRIVATE ${CMAKE_SOURCE_DIR}/tests/replay)
airhunt_benchmark(NAME replay_recorder SOURCES episode_recorder_benchmark.cpp DEPS airhunt::replay)
