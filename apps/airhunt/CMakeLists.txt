# The `airhunt` executable: every *.cpp here is one sub-command (plus main.cpp).
file(GLOB AIRHUNT_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(airhunt ${AIRHUNT_APP_SOURCES})
target_include_directories(airhunt PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set(AIRHUNT_APP_LIBS "")
foreach(module IN LISTS AIRHUNT_PRESENT_MODULES)
  list(APPEND AIRHUNT_APP_LIBS airhunt::${module})
endforeach()
target_link_libraries(airhunt PRIVATE ${AIRHUNT_APP_LIBS} CLI11::CLI11 nlohmann_json::nlohmann_json airhunt_warnings)
target_compile_definitions(airhunt PRIVATE AIRHUNT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(airhunt PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# `cmake --install build --prefix P`: P/bin/airhunt and its data in P/share/airhunt, where the
# binary looks first (core/data_path.hpp), so an installed airhunt runs `demo` without the
# source tree.
include(GNUInstallDirs)
install(TARGETS airhunt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/data/prompts ${CMAKE_SOURCE_DIR}/data/affinity
  DESTINATION ${CMAKE_INSTALL_DATADIR}/airhunt)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/configs DESTINATION ${CMAKE_INSTALL_DATADIR}/airhunt)
