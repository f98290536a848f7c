airhunt_module(NAME mission
  SOURCES
    arrival_confirmation.cpp
    episode_observer.cpp
    episode_runner.cpp
    event_sink.cpp
    executor.cpp
    exploration.cpp
    method_profile.cpp
    mission_config.cpp
    navigation_goal.cpp
    reasoning_pathway.cpp
    search_behaviour.cpp
    state_machine.cpp
    timings.cpp
    trajectory_follower.cpp
    world_model.cpp
  DEPS airhunt::core airhunt::world airhunt::sim airhunt::map airhunt::perception airhunt::planning
       airhunt::reasoning nlohmann_json::nlohmann_json
  PRIVATE_LIBS fmt::fmt)
