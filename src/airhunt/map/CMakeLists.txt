airhunt_module(NAME map
  SOURCES occupancy_map.cpp frontier.cpp esdf.cpp value_map.cpp visibility.cpp
  DEPS airhunt::core)
