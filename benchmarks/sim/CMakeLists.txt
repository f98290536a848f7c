airhunt_benchmark(NAME sim SOURCES sim_benchmark.cpp DEPS airhunt::sim)
