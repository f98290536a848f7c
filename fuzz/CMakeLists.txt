# Fuzz targets for the parsers of outside input (fuzz/README.md). Each fuzz_<name>.cpp defines
# LLVMFuzzerTestOneInput and has a seed corpus in corpus/<name>/.
#  - AIRHUNT_FUZZ=ON (clang, `make fuzz`): libFuzzer executables fuzz_<name>, everything built
#    with -fsanitize=fuzzer-no-link,address,undefined.
#  - otherwise, with tests: fuzz_<name>_replay runs the corpus through the target with the normal
#    compiler (replay_corpus_main.cpp), as the unit test fuzz_corpus.<name>, so `make test` runs
#    every seed under ASan+UBSan without a clang build.
set(AIRHUNT_FUZZ_TARGETS tsplib yaml_config scene obj_import ply_import replay answer_parser prompt_template
  viewer_request tour_record)
set(fuzz_deps_tsplib airhunt::sop)
set(fuzz_deps_yaml_config airhunt::harness)
set(fuzz_deps_scene airhunt::world)
set(fuzz_deps_obj_import airhunt::world)
set(fuzz_deps_ply_import airhunt::world)
set(fuzz_deps_replay airhunt::replay)
set(fuzz_deps_answer_parser airhunt::reasoning)
set(fuzz_deps_prompt_template airhunt::reasoning)
set(fuzz_deps_viewer_request airhunt::replay)
set(fuzz_deps_tour_record airhunt::planning)
# The ROS node's message conversions, when the ROS node is built (AIRHUNT_ROS).
if(TARGET airhunt_ros)
  list(APPEND AIRHUNT_FUZZ_TARGETS ros_messages)
  set(fuzz_deps_ros_messages airhunt::ros)
endif()

foreach(name IN LISTS AIRHUNT_FUZZ_TARGETS)
  if(AIRHUNT_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${name} PRIVATE ${fuzz_deps_${name}} airhunt_warnings)
    set_property(GLOBAL APPEND PROPERTY AIRHUNT_FUZZERS fuzz_${name})
  elseif(AIRHUNT_BUILD_TESTS)
    add_executable(fuzz_${name}_replay fuzz_${name}.cpp replay_corpus_main.cpp)
    target_link_libraries(fuzz_${name}_replay PRIVATE ${fuzz_deps_${name}} airhunt_warnings)
    add_test(NAME fuzz_corpus.${name} COMMAND fuzz_${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_corpus.${name} PROPERTIES LABELS unit TIMEOUT 300)
    set_property(GLOBAL APPEND PROPERTY AIRHUNT_TESTS_unit fuzz_${name}_replay)
  endif()
endforeach()

if(AIRHUNT_FUZZ)
  get_property(fuzzers GLOBAL PROPERTY AIRHUNT_FUZZERS)
  add_custom_target(fuzzers DEPENDS ${fuzzers})
endif()
