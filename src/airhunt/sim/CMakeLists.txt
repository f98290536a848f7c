airhunt_module(NAME sim
  SOURCES camera.cpp lidar.cpp dynamics.cpp collision.cpp episode.cpp
    detector.cpp instruction.cpp simulated_vlm.cpp
    metrics.cpp ground_truth_path.cpp
  DEPS airhunt::core airhunt::world airhunt::perception airhunt::reasoning
  PRIVATE_LIBS fmt::fmt yaml-cpp nlohmann_json::nlohmann_json)
