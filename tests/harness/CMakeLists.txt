# Whole episodes: seconds each in Release, too slow for the sanitizer pass.
airhunt_test(NAME harness_episode_runner SOURCES episode_runner_test.cpp DEPS airhunt::harness LABELS integration)
# Real time with a fake VLM that takes 5 s per answer (about 6 s of wall time).
airhunt_test(NAME harness_realtime SOURCES realtime_executor_test.cpp DEPS airhunt::harness LABELS concurrency)
airhunt_test(NAME harness_episode_config SOURCES episode_config_test.cpp DEPS airhunt::harness)
airhunt_test(NAME harness_oracle_value_vlm SOURCES oracle_value_vlm_test.cpp DEPS airhunt::harness)
airhunt_test(NAME harness_ground_truth_detector SOURCES ground_truth_detector_test.cpp DEPS airhunt::harness)
# Whole real-time episodes against hostile loopback endpoints (issue 23), about one 8 s episode of
# wall time (five under ThreadSanitizer, which runs them two at a time and checks races, endings and
# bounded queries there, not real-time progress). Labelled concurrency too: `make test-tsan` runs it.
# The fake server and the TSan suppressions are the reasoning tests'.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
airhunt_test(NAME harness_hostile_episode SOURCES hostile_episode_test.cpp ${CMAKE_SOURCE_DIR}/tests/reasoning/tsan_suppressions.cpp
  DEPS airhunt::harness PkgConfig::CPPHTTPLIB LABELS integration concurrency)
target_include_directories(test_harness_hostile_episode PRIVATE ${CMAKE_SOURCE_DIR}/tests/reasoning)
