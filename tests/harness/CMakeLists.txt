# Whole episodes: seconds each in Release, too slow for the sanitizer pass.
airhunt_test(NAME harness_episode_runner SOURCES episode_runner_test.cpp DEPS airhunt::harness LABELS integration)
# Real time with a fake VLM that takes 5 s per answer (about 6 s of wall time).
airhunt_test(NAME harness_realtime SOURCES realtime_executor_test.cpp DEPS airhunt::harness LABELS concurrency)
airhunt_test(NAME harness_episode_config SOURCES episode_config_test.cpp DEPS airhunt::harness)
airhunt_test(NAME harness_ground_truth_detector SOURCES ground_truth_detector_test.cpp DEPS airhunt::harness)
