airhunt_module(NAME map
  SOURCES occupancy_map.cpp frontier.cpp
  DEPS airhunt::core)
