airhunt_benchmark(NAME world SOURCES world_benchmark.cpp DEPS airhunt::world)
