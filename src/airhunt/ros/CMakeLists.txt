# Message conversions between ROS 1 and the mission core (built only with AIRHUNT_ROS, see the
# top-level CMakeLists.txt). Pure functions: the node and the bridge are in apps/airhunt_ros.
airhunt_module(NAME ros
  SOURCES
    conversions.cpp
    odometry_history.cpp
    seed_param.cpp
    static_transforms.cpp
    topic_detector.cpp
  DEPS airhunt::core airhunt::map airhunt::perception airhunt::planning airhunt::mission
       airhunt_ros1_deps
  PRIVATE_LIBS fmt::fmt nlohmann_json::nlohmann_json)
