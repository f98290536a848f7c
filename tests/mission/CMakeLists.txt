airhunt_test(NAME mission_executor SOURCES executor_test.cpp DEPS airhunt::mission)
airhunt_test(NAME mission_state_machine SOURCES state_machine_test.cpp DEPS airhunt::mission)
airhunt_test(NAME mission_reasoning_pathway SOURCES reasoning_pathway_test.cpp DEPS airhunt::mission)
airhunt_test(NAME mission_config SOURCES mission_config_test.cpp DEPS airhunt::mission)
# Whole episodes: seconds each in Release, too slow for the sanitizer pass.
airhunt_test(NAME mission_episode_runner SOURCES episode_runner_test.cpp DEPS airhunt::mission LABELS integration)
# Real time with a fake VLM that takes 5 s per answer (about 6 s of wall time).
airhunt_test(NAME mission_realtime SOURCES realtime_executor_test.cpp DEPS airhunt::mission LABELS concurrency)
