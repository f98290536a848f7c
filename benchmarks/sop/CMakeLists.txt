airhunt_benchmark(NAME sop_solvers SOURCES sop_benchmark.cpp DEPS airhunt::sop)
