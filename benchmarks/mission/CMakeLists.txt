airhunt_benchmark(NAME mission_episode SOURCES episode_benchmark.cpp DEPS airhunt::harness)
