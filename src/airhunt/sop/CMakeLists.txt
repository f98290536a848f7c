airhunt_module(NAME sop
  SOURCES problem.cpp tsplib.cpp exact_solver.cpp local_search.cpp candidate_search.cpp heuristic_solver.cpp solver.cpp
          best_known.cpp
  DEPS airhunt::core)
