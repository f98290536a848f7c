# The ROS 1 node around the mission core and the simulator bridge (AIRHUNT_ROS). Binaries go to
# build/bin next to `airhunt`; ros/ holds the launch files and the RViz config.
foreach(target airhunt_node airhunt_sim_bridge)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE airhunt::ros airhunt::harness airhunt::bench airhunt::sim airhunt::world
    airhunt::reasoning airhunt_ros1_deps nlohmann_json::nlohmann_json airhunt_warnings)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endforeach()
