airhunt_benchmark(NAME perception SOURCES perception_benchmark.cpp DEPS airhunt::perception airhunt::sim)
# The affinity table lives in the source tree's data/ (AIRHUNT_DATA_DIR is the same data/ folder).
target_compile_definitions(bench_perception PRIVATE AIRHUNT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
