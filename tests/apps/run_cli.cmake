# Runs one `airhunt` command line and checks its exit code and output.
#   cmake -DCMD="a;b;c" -DEXPECT_RC=0 [-DSTDOUT_MATCH=regex] [-DSTDERR_MATCH=regex]
#         [-DSTDOUT_NOT_MATCH=regex] [-DSTDOUT_IS_ONE_JSON_OBJECT=ON] -P run_cli.cmake
# Used by tests/apps/CMakeLists.txt: the command-line contract (DESIGN.md §7) is tested on the
# real binary, exit codes included.
#   [-DSTDOUT_FILE=/dev/full]: stdout goes to that file instead (write errors on stdout).
#   [-DSHELL_SNIPPET=text -DAIRHUNT=path]: run `sh -c text` with $AIRHUNT the binary instead of CMD
#   (bytes CMake cannot pass, such as invalid UTF-8, written with printf).
if(DEFINED SHELL_SNIPPET)
  set(CMD ${CMAKE_COMMAND} -E env AIRHUNT=${AIRHUNT} sh -c "${SHELL_SNIPPET}")
endif()
if(DEFINED STDOUT_FILE)
  execute_process(COMMAND ${CMD} RESULT_VARIABLE rc OUTPUT_FILE ${STDOUT_FILE} ERROR_VARIABLE err)
  set(out "")
else()
  execute_process(COMMAND ${CMD} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
endif()
set(shown "command: ${CMD}\nexit code: ${rc}\n--- stdout ---\n${out}\n--- stderr ---\n${err}")
if(NOT rc STREQUAL EXPECT_RC)
  message(FATAL_ERROR "expected exit code ${EXPECT_RC}\n${shown}")
endif()
if(DEFINED STDOUT_MATCH AND NOT out MATCHES "${STDOUT_MATCH}")
  message(FATAL_ERROR "stdout does not match '${STDOUT_MATCH}'\n${shown}")
endif()
if(DEFINED STDOUT_NOT_MATCH AND out MATCHES "${STDOUT_NOT_MATCH}")
  message(FATAL_ERROR "stdout matches '${STDOUT_NOT_MATCH}' but should not\n${shown}")
endif()
if(DEFINED STDERR_MATCH AND NOT err MATCHES "${STDERR_MATCH}")
  message(FATAL_ERROR "stderr does not match '${STDERR_MATCH}'\n${shown}")
endif()
if(STDOUT_IS_ONE_JSON_OBJECT)
  string(STRIP "${out}" stripped)
  # One object: starts with { and ends with }, and CMake's JSON parser accepts it.
  if(NOT stripped MATCHES "^{.*}$")
    message(FATAL_ERROR "stdout is not one JSON object\n${shown}")
  endif()
  string(JSON type ERROR_VARIABLE json_error TYPE "${stripped}")
  if(json_error OR NOT type STREQUAL "OBJECT")
    message(FATAL_ERROR "stdout is not valid JSON (${json_error})\n${shown}")
  endif()
endif()
