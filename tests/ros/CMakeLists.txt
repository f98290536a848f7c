airhunt_test(NAME ros_conversions SOURCES conversions_test.cpp DEPS airhunt::ros)
airhunt_test(NAME ros_odometry_history SOURCES odometry_history_test.cpp DEPS airhunt::ros)
airhunt_test(NAME ros_static_transforms SOURCES static_transforms_test.cpp DEPS airhunt::ros)
airhunt_test(NAME ros_seed_param SOURCES seed_param_test.cpp DEPS airhunt::ros)
# End to end over ROS topics: its own ROS master on a free port, the bridge and the node on the
# test's episode (ci neighborhood-00 of suite seed 11: a 150 m world, the target 26.4 m from a
# start that hides it, 300 s limit), bad messages on the node's topics, and the episode's success
# required (scripts/ros-demo --test). That episode succeeds on every path measured: 50 of 50
# `airhunt run --run N` seeds, 29 of 29 ROS runs at load 2.4-8.3 (docs/mission.md "The test's
# episode"); the suites' own episodes do not (the benchmark measures the search, this test the
# ROS path).
add_test(NAME ros_end_to_end COMMAND ${CMAKE_SOURCE_DIR}/scripts/ros-demo --test --build-dir ${CMAKE_BINARY_DIR})
set_tests_properties(ros_end_to_end PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL ON)
# GCC 12 at -O3 reports a false stringop-overflow inside std::vector's construction of the
# messages' VectorAllocator vectors (gcc bug 106199 family); the test's writes are in bounds.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(test_ros_conversions PRIVATE -Wno-stringop-overflow)
  target_compile_options(test_ros_odometry_history PRIVATE -Wno-stringop-overflow)
  target_compile_options(test_ros_static_transforms PRIVATE -Wno-stringop-overflow)
endif()
