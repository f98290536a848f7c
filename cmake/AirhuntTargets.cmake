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
