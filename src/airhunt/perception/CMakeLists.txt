# Perception: camera frames, detections, 3D object map and active keyframe sets (paper §IV-A).
# Depends on core, map (visibility sets, pinhole camera) and reasoning (request types); never on
# the simulator.
airhunt_module(NAME perception
  SOURCES camera_frame.cpp depth_scan.cpp detection.cpp object_position.cpp object_map.cpp keyframes.cpp vlm_requests.cpp
  DEPS airhunt::core airhunt::map airhunt::reasoning
  PRIVATE_LIBS fmt::fmt)
