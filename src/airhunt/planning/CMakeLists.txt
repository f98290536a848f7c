find_package(NLopt REQUIRED)

airhunt_module(NAME planning
  SOURCES
    analytic_field.cpp
    map_adapters.cpp
    bspline.cpp
    path_search.cpp
    replan_monitor.cpp
    trajectory_optimizer.cpp
    trajectory_planner.cpp
    yaw_planner.cpp
    frontier_clusters.cpp
    viewpoints.cpp
    tour_costs.cpp
    tour_strategies.cpp
    tour_record.cpp
    local_refinement.cpp
    exploration_planner.cpp
  DEPS airhunt::core airhunt::map airhunt::sop
  PRIVATE_LIBS NLopt::nlopt fmt::fmt nlohmann_json::nlohmann_json)
