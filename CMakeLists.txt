cmake_minimum_required(VERSION 3.25)
project(airhunt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AIRHUNT_WERROR "Treat warnings as errors" OFF)
option(AIRHUNT_BUILD_TESTS "Build the unit tests" ON)
option(AIRHUNT_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
set(AIRHUNT_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined or thread")
# libFuzzer targets (fuzz/README.md, `make fuzz`): needs clang; instruments every target for
# coverage. Off: the fuzz targets only replay their seed corpora as unit tests.
option(AIRHUNT_FUZZ "Build the libFuzzer targets under fuzz/ (clang)" OFF)
if(AIRHUNT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AIRHUNT_FUZZ needs clang (cmake -DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
option(AIRHUNT_PCH "Precompiled headers for the third-party and standard headers (compile time)" ON)
# Unity build: CMake compiles each target's sources in batches of 8 as one translation unit, so
# the headers and the templates they instantiate (Eigen, nlohmann/json, fmt, CLI11) are compiled
# once per batch instead of once per file. `airhunt` and its libraries in Release: 341 CPU-s
# instead of 653 (the 10 sub-commands each spent 17-23 s on CLI11 and json). A file-local name
# must therefore be unique within its module. OFF for the edit loop (a change recompiles one
# file instead of its batch): `make build CMAKE_FLAGS=-DAIRHUNT_UNITY=OFF`.
option(AIRHUNT_UNITY "Unity (batched) build of the libraries and the CLI (compile time)" ON)
if(AIRHUNT_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

include(cmake/AirhuntTargets.cmake)

# Third-party dependencies: Debian packages only (scripts/install-deps).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Version information baked into the binary (`airhunt version`).
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE AIRHUNT_GIT_SHA
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT AIRHUNT_GIT_SHA)
  set(AIRHUNT_GIT_SHA "unknown")
endif()
configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/airhunt/core/version.hpp @ONLY)

# Data the tests and benchmarks read (TSPLIB SOP instances with best-known costs) is in the
# repository, so a clone outside this workplace builds and tests on its own.
set(AIRHUNT_SOURCE_DATA_DIR "${CMAKE_SOURCE_DIR}/data")

if(AIRHUNT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(AIRHUNT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
if(AIRHUNT_PCH)
  airhunt_add_pch_targets()
endif()

# Modules, in dependency order. A module joins the build once its folder has a CMakeLists.txt;
# its tests and benchmarks join with it.
set(AIRHUNT_MODULES core sop world sim map perception reasoning planning mission harness replay bench)
set(AIRHUNT_PRESENT_MODULES "")
foreach(module IN LISTS AIRHUNT_MODULES)
  if(EXISTS ${CMAKE_SOURCE_DIR}/src/airhunt/${module}/CMakeLists.txt)
    add_subdirectory(src/airhunt/${module})
    list(APPEND AIRHUNT_PRESENT_MODULES ${module})
  endif()
endforeach()

add_subdirectory(apps/airhunt)

# ROS 1 node around the mission core and the simulator bridge (apps/airhunt_ros, src/airhunt/ros,
# ros/): Debian's ROS 1 packages (scripts/install-deps). AUTO builds them when roscpp and the
# message headers are found; the library never needs them.
set(AIRHUNT_ROS AUTO CACHE STRING "Build the ROS 1 node and simulator bridge: AUTO, ON or OFF")
set_property(CACHE AIRHUNT_ROS PROPERTY STRINGS AUTO ON OFF)
set(AIRHUNT_ROS_BUILT OFF)
if(NOT AIRHUNT_ROS STREQUAL "OFF")
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(AIRHUNT_ROS1 QUIET IMPORTED_TARGET roscpp rostime roscpp_serialization)
  endif()
  find_path(AIRHUNT_ROS1_MSGS_DIR trajectory_msgs/MultiDOFJointTrajectory.h)
  find_path(AIRHUNT_ROS1_VIS_DIR visualization_msgs/MarkerArray.h)
  find_path(AIRHUNT_ROS1_TF_DIR tf2_msgs/TFMessage.h)
  if(AIRHUNT_ROS1_FOUND AND AIRHUNT_ROS1_MSGS_DIR AND AIRHUNT_ROS1_VIS_DIR AND AIRHUNT_ROS1_TF_DIR)
    set(AIRHUNT_ROS_BUILT ON)
  elseif(AIRHUNT_ROS STREQUAL "ON")
    message(FATAL_ERROR "AIRHUNT_ROS=ON: roscpp or the ROS message headers are missing (scripts/install-deps)")
  endif()
endif()
message(STATUS "AirHunt ROS 1 node: ${AIRHUNT_ROS_BUILT} (AIRHUNT_ROS=${AIRHUNT_ROS})")
if(AIRHUNT_ROS_BUILT AND EXISTS ${CMAKE_SOURCE_DIR}/apps/airhunt_ros/CMakeLists.txt)
  add_library(airhunt_ros1_deps INTERFACE)
  target_link_libraries(airhunt_ros1_deps INTERFACE PkgConfig::AIRHUNT_ROS1)
  add_subdirectory(src/airhunt/ros)
  add_subdirectory(apps/airhunt_ros)
endif()
add_subdirectory(web)  # replay viewer page (option AIRHUNT_BUILD_VIEWER, needs npm)

foreach(module IN LISTS AIRHUNT_PRESENT_MODULES)
  if(AIRHUNT_BUILD_TESTS AND EXISTS ${CMAKE_SOURCE_DIR}/tests/${module}/CMakeLists.txt)
    add_subdirectory(tests/${module})
  endif()
  if(AIRHUNT_BUILD_BENCHMARKS AND EXISTS ${CMAKE_SOURCE_DIR}/benchmarks/${module}/CMakeLists.txt)
    add_subdirectory(benchmarks/${module})
  endif()
endforeach()
if(AIRHUNT_BUILD_TESTS AND EXISTS ${CMAKE_SOURCE_DIR}/tests/apps/CMakeLists.txt)
  add_subdirectory(tests/apps)
endif()
if(AIRHUNT_BUILD_TESTS AND AIRHUNT_ROS_BUILT AND EXISTS ${CMAKE_SOURCE_DIR}/tests/ros/CMakeLists.txt)
  add_subdirectory(tests/ros)
elseif(AIRHUNT_BUILD_TESTS)
  # Says why instead of silently running nothing (ctest shows it as skipped).
  add_test(NAME ros_end_to_end COMMAND ${CMAKE_SOURCE_DIR}/scripts/ros-demo --test --build-dir ${CMAKE_BINARY_DIR})
  set_tests_properties(ros_end_to_end PROPERTIES LABELS integration SKIP_RETURN_CODE 77)
endif()
add_subdirectory(fuzz)
if(AIRHUNT_BUILD_TESTS)
  airhunt_add_test_group_targets()
endif()
if(AIRHUNT_BUILD_BENCHMARKS)
  airhunt_add_benchmark_group_target()
endif()
# After every target exists: each C++ target reuses one of the two precompiled headers.
if(AIRHUNT_PCH)
  airhunt_apply_pch(${CMAKE_SOURCE_DIR})
endif()
