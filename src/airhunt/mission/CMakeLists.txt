airhunt_module(NAME mission
  SOURCES
    episode_observer.cpp
    episode_runner.cpp
    executor.cpp
    exploration.cpp
    mission_config.cpp
    reasoning_pathway.cpp
    state_machine.cpp
  DEPS airhunt::core airhunt::world airhunt::sim airhunt::map airhunt::perception airhunt::planning
       airhunt::reasoning nlohmann_json::nlohmann_json
  PRIVATE_LIBS fmt::fmt)
