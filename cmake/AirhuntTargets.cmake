# Helpers shared by every module: warnings, sanitizers, and one-line target declarations.

add_library(airhunt_warnings INTERFACE)
target_compile_options(airhunt_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual
  -Wimplicit-fallthrough)
if(AIRHUNT_WERROR)
  target_compile_options(airhunt_warnings INTERFACE -Werror)
endif()

if(AIRHUNT_SANITIZE)
  add_compile_options(-fsanitize=${AIRHUNT_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${AIRHUNT_SANITIZE})
endif()

# LLVM's lld (Debian package lld, scripts/install-deps) links an ASan test executable in 1.5 s
# where GNU ld takes 3.8 s; a build has ~110 executables. GNU ld when lld is missing.
include(CheckLinkerFlag)
check_linker_flag(CXX "-fuse-ld=lld" AIRHUNT_HAVE_LLD)
if(AIRHUNT_HAVE_LLD)
  add_link_options(-fuse-ld=lld)
endif()

# airhunt_module(NAME sop SOURCES a.cpp b.cpp DEPS airhunt::core PUBLIC_LIBS ... PRIVATE_LIBS ...)
# Declares the library target airhunt_<NAME> with the alias airhunt::<NAME>.
function(airhunt_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPS;PRIVATE_LIBS" ${ARGN})
  add_library(airhunt_${M_NAME} ${M_SOURCES})
  add_library(airhunt::${M_NAME} ALIAS airhunt_${M_NAME})
  target_include_directories(airhunt_${M_NAME} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/src>
    $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
  target_link_libraries(airhunt_${M_NAME} PUBLIC ${M_DEPS} PRIVATE airhunt_warnings ${M_PRIVATE_LIBS})
endfunction()

# airhunt_test(NAME sop_reader SOURCES reader_test.cpp DEPS airhunt::sop [LABELS unit|concurrency|integration ...])
function(airhunt_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  add_executable(test_${T_NAME} ${T_SOURCES})
  target_link_libraries(test_${T_NAME} PRIVATE ${T_DEPS} GTest::gtest GTest::gmock GTest::gtest_main airhunt_warnings)
  target_compile_definitions(test_${T_NAME} PRIVATE
    AIRHUNT_DATA_DIR="${AIRHUNT_SOURCE_DATA_DIR}"
    AIRHUNT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # gtest_discover_tests cannot pass a list-valued property, so several labels are joined into
  # one ("unit+concurrency"); `ctest -L` takes a regular expression, so -L unit and
  # -L concurrency both select such a test.
  list(JOIN T_LABELS "+" joined_labels)
  gtest_discover_tests(test_${T_NAME} PROPERTIES LABELS "${joined_labels}" DISCOVERY_TIMEOUT 60)
  foreach(label IN LISTS T_LABELS)
    set_property(GLOBAL APPEND PROPERTY AIRHUNT_TESTS_${label} test_${T_NAME})
  endforeach()
endfunction()

# Aggregate targets `tests_unit`, `tests_concurrency`, `tests_integration`: build only the test
# executables with that label (the sanitizer passes build just what they run).
function(airhunt_add_test_group_targets)
  foreach(label unit concurrency integration)
    get_property(targets GLOBAL PROPERTY AIRHUNT_TESTS_${label})
    add_custom_target(tests_${label})
    if(targets)
      add_dependencies(tests_${label} ${targets})
    endif()
  endforeach()
endfunction()

# Aggregate target `benchmarks`: every Google Benchmark executable (CI compiles them in Release).
function(airhunt_add_benchmark_group_target)
  get_property(targets GLOBAL PROPERTY AIRHUNT_BENCHMARK_TARGETS)
  add_custom_target(benchmarks)
  if(targets)
    add_dependencies(benchmarks ${targets})
  endif()
endfunction()

# airhunt_benchmark(NAME sop_solver SOURCES solver_benchmark.cpp DEPS airhunt::sop)
function(airhunt_benchmark)
  cmake_parse_arguments(B "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(bench_${B_NAME} ${B_SOURCES})
  target_link_libraries(bench_${B_NAME} PRIVATE ${B_DEPS} benchmark::benchmark airhunt_warnings)
  target_compile_definitions(bench_${B_NAME} PRIVATE AIRHUNT_DATA_DIR="${AIRHUNT_SOURCE_DATA_DIR}")
  set_property(GLOBAL APPEND PROPERTY AIRHUNT_BENCHMARK_TARGETS bench_${B_NAME})
endfunction()

# Precompiled headers (option AIRHUNT_PCH). Parsing the same third-party headers (Eigen,
# libstdc++, spdlog/fmt, nlohmann/json, gtest/gmock) is most of what compiling a TU costs here,
# so two PCH-providing object libraries build them once per build tree and every other C++ target
# reuses one of them (REUSE_FROM): a PCH per one-file test executable would cost more than it saves.
# Only third-party and standard headers go in: project headers stay explicitly included.
# GCC silently falls back to parsing when a PCH does not match the TU's flags; CMake compiles
# with -Winvalid-pch and airhunt_warnings adds -Werror under AIRHUNT_WERROR, so a PCH that
# stops matching fails the build instead of quietly costing the time again.
set(AIRHUNT_PCH_LIB_HEADERS
  <algorithm> <array> <atomic> <chrono> <cmath> <condition_variable> <cstddef> <cstdint> <cstdio>
  <cstdlib> <cstring> <deque> <filesystem> <fstream> <functional> <iostream> <limits> <map>
  <memory> <mutex> <numeric> <optional> <queue> <set> <span> <sstream> <stdexcept> <string>
  <string_view> <thread> <unordered_map> <unordered_set> <utility> <variant> <vector>
  <Eigen/Core> <Eigen/Geometry> <fmt/format.h> <spdlog/spdlog.h> <nlohmann/json.hpp>)
set(AIRHUNT_PCH_TEST_HEADERS ${AIRHUNT_PCH_LIB_HEADERS} <gtest/gtest.h> <gmock/gmock.h>)

function(airhunt_add_pch_target name)
  cmake_parse_arguments(P "" "" "HEADERS;LIBS" ${ARGN})
  set(stub ${CMAKE_BINARY_DIR}/pch/${name}.cpp)
  file(CONFIGURE OUTPUT ${stub} CONTENT "// Translation unit that builds the ${name} precompiled header.\n")
  add_library(${name} OBJECT ${stub})
  # The same usage requirements (definitions such as SPDLOG_*, -pthread, include paths) as the
  # targets that reuse it, so GCC accepts the PCH in all of them.
  target_link_libraries(${name} PRIVATE ${P_LIBS} airhunt_warnings)
  target_precompile_headers(${name} PRIVATE ${P_HEADERS})
endfunction()

# Declares airhunt_pch_lib (library, app and benchmark TUs) and, with tests, airhunt_pch_test.
function(airhunt_add_pch_targets)
  set(libs Eigen3::Eigen spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
  airhunt_add_pch_target(airhunt_pch_lib HEADERS ${AIRHUNT_PCH_LIB_HEADERS} LIBS ${libs})
  if(AIRHUNT_BUILD_TESTS)
    airhunt_add_pch_target(airhunt_pch_test HEADERS ${AIRHUNT_PCH_TEST_HEADERS}
      LIBS ${libs} GTest::gtest GTest::gmock)
  endif()
endfunction()

# Makes every C++ target under `dir` (recursively) reuse a PCH: test executables (they link
# GTest) the test one, everything else the library one. Targets with their own PCH, or with the
# property AIRHUNT_NO_PCH set, are left alone.
function(airhunt_apply_pch dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(NOT type MATCHES "^(EXECUTABLE|STATIC_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|OBJECT_LIBRARY)$"
       OR t MATCHES "^airhunt_pch_")
      continue()
    endif()
    get_target_property(own ${t} PRECOMPILE_HEADERS)
    get_target_property(reuse ${t} PRECOMPILE_HEADERS_REUSE_FROM)
    get_target_property(opt_out ${t} AIRHUNT_NO_PCH)
    if(own OR reuse OR opt_out)
      continue()
    endif()
    get_target_property(link ${t} LINK_LIBRARIES)
    if(TARGET airhunt_pch_test AND "GTest::gtest" IN_LIST link)
      target_precompile_headers(${t} REUSE_FROM airhunt_pch_test)
    else()
      target_precompile_headers(${t} REUSE_FROM airhunt_pch_lib)
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    airhunt_apply_pch(${sub})
  endforeach()
endfunction()
