airhunt_test(NAME ros_conversions SOURCES conversions_test.cpp DEPS airhunt::ros)
airhunt_test(NAME ros_odometry_history SOURCES odometry_history_test.cpp DEPS airhunt::ros)
airhunt_test(NAME ros_static_transforms SOURCES static_transforms_test.cpp DEPS airhunt::ros)
airhunt_test(NAME ros_seed_param SOURCES seed_param_test.cpp DEPS airhunt::ros)
# End to end over ROS topics: its own ROS master on a free port, the bridge and the node on a
# quick-suite episode (neighborhood-01, 300 s limit), and bad messages on the node's topics
# (scripts/ros-demo --test). The episode's success is reported, not required: no episode measured
# succeeds in every ROS run (quick neighborhood-01 in 7 of 11, ci neighborhood-00 in 15 of 16;
# docs/mission.md "Over ROS", 2026-12-24).
add_test(NAME ros_end_to_end COMMAND ${CMAKE_SOURCE_DIR}/scripts/ros-demo --test --build-dir ${CMAKE_BINARY_DIR})
set_tests_properties(ros_end_to_end PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL ON)
# GCC 12 at -O3 reports a false stringop-overflow inside std::vector's construction of the
# messages' VectorAllocator vectors (gcc bug 106199 family); the test's writes are in bounds.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(test_ros_conversions PRIVATE -Wno-stringop-overflow)
  target_compile_options(test_ros_odometry_history PRIVATE -Wno-stringop-overflow)
  target_compile_options(test_ros_static_transforms PRIVATE -Wno-stringop-overflow)
endif()
