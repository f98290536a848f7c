airhunt_benchmark(NAME reasoning SOURCES reasoning_benchmark.cpp DEPS airhunt::reasoning)
