# The replay viewer page (three.js, bundled with esbuild) and its browser test.
# AIRHUNT_BUILD_VIEWER defaults to ON when npm is found: the C++ build never needs npm otherwise,
# and `airhunt view` then says the page was not built. The bundle goes to <build>/web/dist and
# its path is compiled into `airhunt` (view --web-dir overrides it).
find_program(AIRHUNT_NPM npm)
find_program(AIRHUNT_NODE node)
if(AIRHUNT_NPM AND AIRHUNT_NODE)
  set(viewer_default ON)
else()
  set(viewer_default OFF)
endif()
option(AIRHUNT_BUILD_VIEWER "Build the replay viewer page with npm (three.js + esbuild)" ${viewer_default})
if(NOT AIRHUNT_BUILD_VIEWER)
  return()
endif()
if(NOT AIRHUNT_NPM OR NOT AIRHUNT_NODE)
  message(FATAL_ERROR "AIRHUNT_BUILD_VIEWER=ON needs node and npm (or configure with -DAIRHUNT_BUILD_VIEWER=OFF)")
endif()

set(web_src ${CMAKE_CURRENT_SOURCE_DIR})
set(web_dist ${CMAKE_BINARY_DIR}/web/dist)
# npm ci from the committed package-lock.json (no browser download: playwright-core only).
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/web/npm-ci.stamp
  COMMAND ${AIRHUNT_NPM} ci --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_BINARY_DIR}/web/npm-ci.stamp
  WORKING_DIRECTORY ${web_src}
  DEPENDS ${web_src}/package.json ${web_src}/package-lock.json
  COMMENT "npm ci (replay viewer)")
file(GLOB web_sources CONFIGURE_DEPENDS ${web_src}/src/*.js ${web_src}/src/*.css ${web_src}/index.html)
add_custom_command(OUTPUT ${web_dist}/index.html ${web_dist}/viewer.js
  COMMAND ${AIRHUNT_NODE} ${web_src}/build.mjs ${web_dist}
  WORKING_DIRECTORY ${web_src}
  DEPENDS ${CMAKE_BINARY_DIR}/web/npm-ci.stamp ${web_sources} ${web_src}/build.mjs
  COMMENT "bundling the replay viewer (esbuild)")
add_custom_target(airhunt_viewer ALL DEPENDS ${web_dist}/index.html ${web_dist}/viewer.js)
add_dependencies(airhunt airhunt_viewer)
target_compile_definitions(airhunt PRIVATE AIRHUNT_VIEWER_DIR="${web_dist}")
# `cmake --install`: the page goes to PREFIX/share/airhunt/web, where an installed `airhunt view`
# looks first (apps/airhunt/view_command.cpp), so it serves the page after the tree is moved away.
include(GNUInstallDirs)
install(DIRECTORY ${web_dist}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/airhunt/web)

if(AIRHUNT_BUILD_TESTS)
  # Headless Debian chromium driven by playwright-core: the page loads a replay written by the
  # C++ writer, renders without console errors, and shows a clear error for a damaged file.
  add_test(NAME replay_viewer_browser
    COMMAND ${AIRHUNT_NODE} --test ${web_src}/test/
    WORKING_DIRECTORY ${web_src})
  set_tests_properties(replay_viewer_browser PROPERTIES LABELS integration TIMEOUT 300
    ENVIRONMENT "AIRHUNT_BIN=$<TARGET_FILE:airhunt>;AIRHUNT_REPLAY_FIXTURE=$<TARGET_FILE:replay_fixture>;AIRHUNT_TEST_TMP=${CMAKE_BINARY_DIR}/web/test-tmp")
endif()
