airhunt_benchmark(NAME planning_trajectory SOURCES trajectory_benchmark.cpp DEPS airhunt::planning)
airhunt_benchmark(NAME planning_path_search SOURCES path_search_benchmark.cpp DEPS airhunt::planning)
airhunt_benchmark(NAME planning_exploration SOURCES exploration_planner_benchmark.cpp DEPS airhunt::planning)
