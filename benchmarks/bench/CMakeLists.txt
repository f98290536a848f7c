airhunt_benchmark(NAME bench SOURCES bench_benchmark.cpp DEPS airhunt::bench)
