# The simulator harness: world, spawn, physics, sensors, simulated VLM and detector, ground
# truth and metrics around the mission core (which links neither sim nor world).
airhunt_module(NAME harness
  SOURCES
    episode_config.cpp
    episode_runner.cpp
    ground_truth_detector.cpp
    oracle_value_vlm.cpp
    simulated_lidar.cpp
  DEPS airhunt::core airhunt::world airhunt::sim airhunt::map airhunt::perception airhunt::planning
       airhunt::reasoning airhunt::mission nlohmann_json::nlohmann_json
  PRIVATE_LIBS fmt::fmt)
