airhunt_module(NAME mission
  SOURCES
    arrival_confirmation.cpp
    event_sink.cpp
    executor.cpp
    exploration.cpp
    method_profile.cpp
    mission.cpp
    mission_config.cpp
    mission_observer.cpp
    navigation_goal.cpp
    reasoning_pathway.cpp
    search_behaviour.cpp
    state_machine.cpp
    timings.cpp
    trajectory_follower.cpp
    world_model.cpp
  DEPS airhunt::core airhunt::map airhunt::perception airhunt::planning
       airhunt::reasoning nlohmann_json::nlohmann_json
  PRIVATE_LIBS fmt::fmt)
