airhunt_module(NAME core
  SOURCES status.cpp clock.cpp rng.cpp options.cpp logging.cpp input_file.cpp text.cpp output_file.cpp
    data_path.cpp
  DEPS Eigen3::Eigen spdlog::spdlog fmt::fmt
  PRIVATE_LIBS yaml-cpp)
# The last place data_path.cpp looks for data/ (builds run from the source tree); an installed
# binary finds <prefix>/share/airhunt first (data_path.hpp).
target_compile_definitions(airhunt_core PRIVATE AIRHUNT_SOURCE_DATA_DIR="${AIRHUNT_SOURCE_DATA_DIR}")
