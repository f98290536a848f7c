airhunt_benchmark(NAME map SOURCES map_benchmark.cpp DEPS airhunt::map)
target_include_directories(bench_map PRIVATE ${CMAKE_SOURCE_DIR}/tests/map)
