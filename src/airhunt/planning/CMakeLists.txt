find_package(NLopt REQUIRED)

airhunt_module(NAME planning
  SOURCES
    analytic_field.cpp
    bspline.cpp
    path_search.cpp
    trajectory_optimizer.cpp
  DEPS airhunt::core
  PRIVATE_LIBS NLopt::nlopt fmt::fmt)
