airhunt_module(NAME core
  SOURCES status.cpp clock.cpp rng.cpp options.cpp logging.cpp input_file.cpp
  DEPS Eigen3::Eigen spdlog::spdlog fmt::fmt
  PRIVATE_LIBS yaml-cpp)
