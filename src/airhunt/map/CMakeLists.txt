airhunt_module(NAME map
  SOURCES occupancy_map.cpp
  DEPS airhunt::core)
