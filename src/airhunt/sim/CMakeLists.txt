airhunt_module(NAME sim
  SOURCES camera.cpp lidar.cpp dynamics.cpp collision.cpp episode.cpp
    metrics.cpp ground_truth_path.cpp
  DEPS airhunt::core airhunt::world
  PRIVATE_LIBS fmt::fmt)
