# Command-line contract tests (DESIGN.md §7): the real `airhunt` binary, its exit codes
# (0 ok, 1 runtime failure, 2 bad input), its messages and its --json output. Labelled
# `integration`: they run in `make test-fast`, not under the sanitizers.
set(AIRHUNT_CLI_RUNNER ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
set(CLI_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(CLI_TMP ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${CLI_TMP})

# airhunt_cli_test(NAME n RC code ARGS a b c [STDOUT re] [STDERR re] [NOT_STDOUT re] [JSON]
#                  [STDOUT_FILE f] [SHELL "sh snippet using $AIRHUNT"])
function(airhunt_cli_test)
  cmake_parse_arguments(C "JSON" "NAME;RC;STDOUT;STDERR;NOT_STDOUT;STDOUT_FILE;SHELL" "ARGS" ${ARGN})
  # The command travels as one -D argument; its own list separators are escaped.
  set(cmd $<TARGET_FILE:airhunt> ${C_ARGS})
  string(REPLACE ";" "\\;" cmd_escaped "${cmd}")
  set(defs "-DCMD=${cmd_escaped}" -DEXPECT_RC=${C_RC})
  if(DEFINED C_STDOUT_FILE)
    list(APPEND defs "-DSTDOUT_FILE=${C_STDOUT_FILE}")
  endif()
  if(DEFINED C_SHELL)
    list(APPEND defs "-DSHELL_SNIPPET=${C_SHELL}" "-DAIRHUNT=$<TARGET_FILE:airhunt>")
  endif()
  if(DEFINED C_STDOUT)
    list(APPEND defs "-DSTDOUT_MATCH=${C_STDOUT}")
  endif()
  if(DEFINED C_STDERR)
    list(APPEND defs "-DSTDERR_MATCH=${C_STDERR}")
  endif()
  if(DEFINED C_NOT_STDOUT)
    list(APPEND defs "-DSTDOUT_NOT_MATCH=${C_NOT_STDOUT}")
  endif()
  if(C_JSON)
    list(APPEND defs -DSTDOUT_IS_ONE_JSON_OBJECT=ON)
  endif()
  add_test(NAME cli.${C_NAME} COMMAND ${CMAKE_COMMAND} ${defs} -P ${AIRHUNT_CLI_RUNNER})
  set_tests_properties(cli.${C_NAME} PROPERTIES LABELS integration TIMEOUT 120)
endfunction()

airhunt_cli_test(NAME version RC 0 ARGS version STDOUT "^airhunt [0-9]+\\.[0-9]+\\.[0-9]+ \\(")
airhunt_cli_test(NAME help_lists_commands RC 0 ARGS help STDOUT "sop.*world.*vlm")
airhunt_cli_test(NAME unknown_command_is_bad_input RC 2 ARGS fly-away)

# sop solve: the JSON contract, exact optimum of the bundled instance.
airhunt_cli_test(NAME sop_solve_json RC 0 JSON
  ARGS sop solve ${CMAKE_SOURCE_DIR}/data/sop/ESC12.sop --json
  STDOUT "\"cost\": *1675[,}\n].*\"proven_optimal\": *true.*\"status\": *\"optimal\"")
airhunt_cli_test(NAME sop_solve_json_tour_starts_and_ends RC 0 JSON
  ARGS sop solve ${CMAKE_SOURCE_DIR}/data/sop/ESC12.sop --json
  STDOUT "\"n\": *14[,}\n].*\"tour\": *\\[ *0,.*, *13 *\\]")
airhunt_cli_test(NAME sop_solve_malformed_names_line RC 2
  ARGS sop solve ${CLI_DATA}/bad_count.sop
  STDERR "bad_count\\.sop' line 9")
airhunt_cli_test(NAME sop_solve_missing_file RC 2
  ARGS sop solve ${CLI_DATA}/does_not_exist.sop STDERR "does_not_exist\\.sop")
airhunt_cli_test(NAME sop_solve_cycle_is_infeasible RC 1
  ARGS sop solve ${CLI_DATA}/cycle.sop --json JSON
  STDOUT "\"status\": *\"infeasible\"")
airhunt_cli_test(NAME sop_solve_unknown_config_key RC 2
  ARGS sop solve ${CMAKE_SOURCE_DIR}/data/sop/ESC12.sop --config ${CLI_DATA}/unknown_key.yaml
  STDERR "heuristic\\.greedy_startz' \\(line 3\\): unknown key")
airhunt_cli_test(NAME sop_solve_bad_flag_value RC 2
  ARGS sop solve ${CMAKE_SOURCE_DIR}/data/sop/ESC12.sop --time-limit -1)

airhunt_cli_test(NAME demo RC 0 ARGS demo --figure ${CLI_TMP}/demo.png STDOUT "instruction.*outcome.*figure")

# run: one episode; the JSON contract; bad input exits 2 naming what is wrong.
airhunt_cli_test(NAME run_json RC 0 JSON
  ARGS run --world neighborhood --seed 3 --config ${CLI_DATA}/mission_small.yaml --json --out ${CLI_TMP}/run3
       --record-tours ${CLI_TMP}/run3_tours.jsonl
  STDOUT "\"failure\": *\"(success|collision|max_steps|wrong_object|timeout)\".*\"sim_speed\".*\"spl\".*\"timing_ms\": *{.*\"global_tour\".*\"trajectory\".*\"value_map\"")
# run --out writes DIR/episode.replay.gz (src/airhunt/replay/README.md) that view and figure read.
airhunt_cli_test(NAME run_out_replay_is_readable RC 0 JSON
  ARGS view ${CLI_TMP}/run3/episode.replay.gz --check --json
  STDOUT "\"complete\": *true.*\"format_version\": *2.*\"poses\": *[1-9].*\"tours\": *[1-9].*\"vlm_queries\": *[1-9].*\"world_primitives\": *[1-9]")
airhunt_cli_test(NAME run_out_replay_figure RC 0 JSON
  ARGS figure ${CLI_TMP}/run3/episode.replay.gz --out ${CLI_TMP}/run3/figure.png --json STDOUT "\"complete\": *true")
set_tests_properties(cli.run_json PROPERTIES FIXTURES_SETUP run3_replay)
# run --record-tours: the tours it wrote solve again with `sop tours` (times, and cost against a reference).
airhunt_cli_test(NAME sop_tours_of_a_recorded_run RC 0 JSON
  ARGS sop tours ${CLI_TMP}/run3_tours.jsonl --reference-iterations 400 --json
  STDOUT "\"gap_percent_mean\": *[-0-9].*\"records\": *[1-9].*\"same_first_cluster_percent\": *[0-9]")
set_tests_properties(cli.run_out_replay_is_readable cli.run_out_replay_figure cli.sop_tours_of_a_recorded_run
  PROPERTIES FIXTURES_REQUIRED run3_replay)
airhunt_cli_test(NAME sop_tours_malformed_names_line RC 2
  ARGS sop tours ${CLI_DATA}/bad_tours.jsonl STDERR "bad_tours\\.jsonl:3: field 'costs_s' has 3 entries")
airhunt_cli_test(NAME sop_tours_missing_file RC 2
  ARGS sop tours ${CLI_DATA}/no_such_tours.jsonl STDERR "no_such_tours\\.jsonl")
airhunt_cli_test(NAME sop_tours_unknown_config_key RC 2
  ARGS sop tours ${CLI_DATA}/bad_tours.jsonl --config ${CLI_DATA}/unknown_key.yaml STDERR "unknown key")
airhunt_cli_test(NAME sop_tours_unknown_reference_config_key RC 2
  ARGS sop tours ${CLI_DATA}/bad_tours.jsonl --reference-config ${CLI_DATA}/unknown_key.yaml STDERR "unknown key")
airhunt_cli_test(NAME run_unknown_method RC 2
  ARGS run --world neighborhood --seed 3 --method teleport STDERR "teleport")
airhunt_cli_test(NAME run_unknown_family RC 2
  ARGS run --world atlantis --seed 3 STDERR "atlantis")
airhunt_cli_test(NAME run_unknown_config_key RC 2
  ARGS run --world neighborhood --seed 3 --config ${CLI_DATA}/mission_unknown_key.yaml STDERR "mission\\.bogus_key")
airhunt_cli_test(NAME run_retired_config_key RC 2
  ARGS run --world neighborhood --seed 3 --config ${CLI_DATA}/retired_vehicle_key.yaml
  STDERR "key 'trajectory\\.optimizer\\.max_velocity_m_s' \\(line 5\\): removed: the vehicle's speed limit sets it \\(sim\\.drone\\.v_max_m_s")
airhunt_cli_test(NAME run_missing_config_file RC 2
  ARGS run --world neighborhood --seed 3 --config ${CLI_DATA}/no_such_config.yaml STDERR "no_such_config")
airhunt_cli_test(NAME run_requires_world RC 2 ARGS run --seed 3)
# run --suite/--episode: one benchmark episode (the ci suite's are short) and its bad input.
airhunt_cli_test(NAME run_suite_episode RC 0 JSON
  ARGS run --suite ci --episode neighborhood-00 --json
  STDOUT "\"failure\": *\"(success|collision|max_steps|wrong_object|timeout)\"")
airhunt_cli_test(NAME run_suite_unknown_episode RC 2
  ARGS run --suite ci --episode venice-99 STDERR "--episode 'venice-99': not in suite 'ci'")
airhunt_cli_test(NAME run_suite_needs_episode RC 2 ARGS run --suite ci STDERR "--suite needs --episode")
airhunt_cli_test(NAME run_suite_excludes_world RC 2
  ARGS run --suite ci --episode downtown-00 --world venice STDERR "replace --world")
airhunt_cli_test(NAME run_suite_unknown_suite RC 2 ARGS run --suite huge --episode x STDERR "--suite")
# --vlm openai: a server that is down fails at once (exit 1) naming the URL; a bad back end is bad input.
airhunt_cli_test(NAME run_vlm_server_down RC 1
  ARGS run --world downtown --seed 3 --vlm openai --vlm-url http://127.0.0.1:9/v1 --vlm-model test
  STDERR "127\\.0\\.0\\.1:9/v1/chat/completions")
airhunt_cli_test(NAME run_vlm_unknown_backend RC 2 ARGS run --world downtown --seed 3 --vlm gpt9 STDERR "--vlm 'gpt9'")

# world: generate a small scene, inspect it, render it; a missing scene is bad input.
airhunt_cli_test(NAME world_generate RC 0
  ARGS world generate --family venice --seed 3 --size 150 --out ${CLI_TMP}/venice3)
airhunt_cli_test(NAME world_info_json RC 0 JSON
  ARGS world info ${CLI_TMP}/venice3 --json STDOUT "\"hash\"")
set_tests_properties(cli.world_info_json PROPERTIES DEPENDS cli.world_generate)
airhunt_cli_test(NAME world_render RC 0
  ARGS world render ${CLI_TMP}/venice3 --out ${CLI_TMP}/venice3.png)
set_tests_properties(cli.world_render PROPERTIES DEPENDS cli.world_generate)
airhunt_cli_test(NAME world_info_missing_scene RC 2
  ARGS world info ${CLI_TMP}/no_such_scene STDERR "no_such_scene")
airhunt_cli_test(NAME world_generate_unknown_family RC 2
  ARGS world generate --family atlantis --seed 1 --out ${CLI_TMP}/atlantis STDERR "atlantis")

# bench: bad input is exit 2 with the offending value; the ci suite end to end with the oracle
# method (seconds; the planner's methods run in tests/bench/mission_episode_test), then report
# and merge of its results.
if(TARGET airhunt::bench)
  airhunt_cli_test(NAME bench_unknown_suite RC 2 ARGS bench --suite huge --out ${CLI_TMP}/b0
    STDERR "unknown suite 'huge' \\(known: paper, quick, ci, far\\)")
  airhunt_cli_test(NAME bench_bad_shard RC 2 ARGS bench --suite ci --shard 3/2 --out ${CLI_TMP}/b0
    STDERR "--shard '3/2' must be k/n")
  airhunt_cli_test(NAME bench_unknown_method RC 2 ARGS bench --suite ci --methods airhunt,teleport --out ${CLI_TMP}/b0
    STDERR "unknown method 'teleport'")
  airhunt_cli_test(NAME bench_missing_out RC 2 ARGS bench --suite ci STDERR "--out DIR is required")
  airhunt_cli_test(NAME bench_bad_config RC 2
    ARGS bench --suite ci --methods oracle --config ${CLI_DATA}/mission_unknown_key.yaml --out ${CLI_TMP}/b0
    STDERR "unknown key")
  # A suite fixes world size, start, time limit and query budget: a config setting them is refused.
  airhunt_cli_test(NAME bench_config_key_the_suite_owns RC 2
    ARGS bench --suite ci --methods oracle --config ${CLI_DATA}/mission_small.yaml --out ${CLI_TMP}/b0
    STDERR "mission_small\\.yaml: 'world\\.size_m' = 150 has no effect on a suite episode")
  airhunt_cli_test(NAME run_suite_config_key_the_suite_owns RC 2
    ARGS run --suite ci --episode neighborhood-00 --config ${CLI_DATA}/mission_small.yaml
    STDERR "'world\\.size_m' = 150 has no effect on a suite episode")
  # A fresh results directory each time (a rebuilt binary may hash its config differently).
  add_test(NAME cli.bench_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${CLI_TMP}/bench_ci ${CLI_TMP}/bench_ci_merged)
  set_tests_properties(cli.bench_clean PROPERTIES LABELS integration FIXTURES_SETUP bench_results)
  airhunt_cli_test(NAME bench_ci_oracle RC 0 JSON
    ARGS bench --suite ci --methods oracle --runs 2 --jobs 2 --out ${CLI_TMP}/bench_ci --json
    STDOUT "\"completed\":4,.*\"failed\":0.*\"planned\":4")
  set_tests_properties(cli.bench_ci_oracle PROPERTIES FIXTURES_REQUIRED bench_results)
  airhunt_cli_test(NAME bench_other_suite_refused RC 2
    ARGS bench --suite ci --suite-seed 5 --methods oracle --runs 1 --out ${CLI_TMP}/bench_ci
    STDERR "holds suite 'ci' seed 1 .*refusing to add suite 'ci' seed 5")
  set_tests_properties(cli.bench_other_suite_refused PROPERTIES DEPENDS cli.bench_ci_oracle)
  airhunt_cli_test(NAME bench_report_json RC 0 JSON ARGS bench report ${CLI_TMP}/bench_ci --json
    STDOUT "\"oracle\":\\{.*\"n_runs\":4.*\"sr\":1\\.0")
  set_tests_properties(cli.bench_report_json PROPERTIES DEPENDS cli.bench_ci_oracle)
  airhunt_cli_test(NAME bench_merge RC 0 ARGS bench merge ${CLI_TMP}/bench_ci_merged ${CLI_TMP}/bench_ci
    STDOUT "merged 1 directories")
  set_tests_properties(cli.bench_merge PROPERTIES DEPENDS cli.bench_ci_oracle)
  airhunt_cli_test(NAME bench_report_missing_store RC 2 ARGS bench report ${CLI_TMP}/no_such_results
    STDERR "no results store in")
  airhunt_cli_test(NAME bench_suite_lists_episodes RC 0 JSON ARGS bench suite --suite ci
    STDOUT "\"suite\": *\"ci\"")
endif()

# Hardening (issue 23): the viewer warns when it listens beyond loopback (it has no
# authentication); the warning comes before anything can fail.
airhunt_cli_test(NAME view_public_host_warns RC 2
  ARGS view ${CLI_DATA}/no_such.replay.gz --host 0.0.0.0
  STDERR "--host 0\\.0\\.0\\.0: the viewer is reachable from other machines")

# Hardening (issue 23): declared counts are checked against the file's size before anything is
# allocated; a directory given as a file says so.
airhunt_cli_test(NAME world_import_ply_count_beyond_file_size RC 2
  ARGS world import --mesh ${CLI_DATA}/huge_count.ply --labels ${CLI_DATA}/all_grass_labels.json --out ${CLI_TMP}/huge_ply
  STDERR "huge_count\\.ply' line 3: element 'vertex' declares 100000000000 entries")
airhunt_cli_test(NAME world_import_header_only_ply RC 2
  ARGS world import --mesh ${CLI_DATA}/header_only.ply --labels ${CLI_DATA}/all_grass_labels.json --out ${CLI_TMP}/header_ply
  STDERR "header_only\\.ply' line 3: element 'vertex' declares 10000000 entries")
airhunt_cli_test(NAME sop_solve_directory RC 2
  ARGS sop solve ${CLI_DATA} STDERR "sop file '.*data' is a directory, not a file")
airhunt_cli_test(NAME run_config_directory RC 2
  ARGS run --world neighborhood --seed 3 --config ${CLI_DATA} STDERR "is a directory, not a file")
airhunt_cli_test(NAME view_directory RC 2
  ARGS view ${CLI_DATA} --check STDERR "replay '.*data' is a directory, not a file")

# Hardening (issue 23): weights whose sum overflows are bad input, not a "feasible" tour of cost
# null; `sop tours` never prints a gap of nan.
airhunt_cli_test(NAME sop_solve_overflowing_weights RC 2
  ARGS sop solve ${CLI_DATA}/overflow_weights.sop --json
  STDERR "overflow_weights\\.sop': SOP problem: costs too large")
airhunt_cli_test(NAME sop_tours_overflowing_costs RC 2
  ARGS sop tours ${CLI_DATA}/overflow_tours.jsonl
  STDERR "tour record 1: SOP problem: costs too large" NOT_STDOUT "nan")

# Hardening (issue 23): a repeated config key is an error naming it and both lines; seed flags
# outside [0, 2^64 - 1] (or not decimal) are refused instead of wrapped.
airhunt_cli_test(NAME run_duplicate_config_key RC 2
  ARGS run --world neighborhood --seed 3 --config ${CLI_DATA}/duplicate_key.yaml
  STDERR "duplicate_key\\.yaml: key 'world\\.size_m' \\(line 4\\): duplicate key \\(first at line 3\\)")
airhunt_cli_test(NAME world_generate_negative_seed RC 2
  ARGS world generate --family venice --seed -1 --out ${CLI_TMP}/seed_neg STDERR "--seed: '-1' is not a seed")
airhunt_cli_test(NAME world_generate_seed_past_2_64 RC 2
  ARGS world generate --family venice --seed 18446744073709551616 --out ${CLI_TMP}/seed_big
  STDERR "--seed: '18446744073709551616' is not a seed")
airhunt_cli_test(NAME world_generate_octal_looking_seed RC 2
  ARGS world generate --family venice --seed 0x10 --out ${CLI_TMP}/seed_hex STDERR "--seed: '0x10' is not a seed")
airhunt_cli_test(NAME world_generate_leading_zero_seed_is_decimal RC 0 JSON
  ARGS world generate --family venice --seed 010 --size 150 --out ${CLI_TMP}/seed_010 --json STDOUT "\"seed\": *10[,}]")
airhunt_cli_test(NAME run_negative_run_seed RC 2
  ARGS run --world neighborhood --seed 3 --run-seed -5 STDERR "--run-seed: '-5' is not a seed")
airhunt_cli_test(NAME sop_solve_fractional_seed RC 2
  ARGS sop solve ${CMAKE_SOURCE_DIR}/data/sop/ESC12.sop --seed 1.5 STDERR "--seed: '1\\.5' is not a seed")

# Hardening (issue 23): poses and altitudes are bounded where they enter, not by an Embree
# assertion (exit 134).
airhunt_cli_test(NAME world_shoot_nan_pose RC 2
  ARGS world shoot ${CLI_TMP}/venice3 --pose nan,0,5,0 --out ${CLI_TMP}/shoot_nan
  STDERR "--pose 'nan,0,5,0': x = nan must be finite and within")
airhunt_cli_test(NAME world_shoot_far_pose RC 2
  ARGS world shoot ${CLI_TMP}/venice3 --pose 1e20,0,5,0 --out ${CLI_TMP}/shoot_far
  STDERR "--pose '1e20,0,5,0': x = 1e\\+20 must be finite")
airhunt_cli_test(NAME world_shoot_infinite_yaw RC 2
  ARGS world shoot ${CLI_TMP}/venice3 --pose 0,0,5,inf --out ${CLI_TMP}/shoot_inf
  STDERR "--pose '0,0,5,inf': yaw = inf must be finite")
set_tests_properties(cli.world_shoot_nan_pose cli.world_shoot_far_pose cli.world_shoot_infinite_yaw
  PROPERTIES DEPENDS cli.world_generate)
airhunt_cli_test(NAME run_altitude_1e20 RC 2
  ARGS run --world venice --seed 3 --config ${CLI_DATA}/altitude_1e20.yaml
  STDERR "max_altitude_m = 1e\\+20: must exceed .* and be at most 1000")
airhunt_cli_test(NAME run_spawn_distance_1e20 RC 2
  ARGS run --world venice --seed 3 --config ${CLI_DATA}/spawn_distance_1e20.yaml
  STDERR "sim.spawn.max_distance_to_target_m = 1e\\+20: must be at most 10000")

# Hardening (issue 23): rates that multiply work are bounded (1e9 Hz hung the episode).
airhunt_cli_test(NAME run_lidar_rate_1e9 RC 2
  ARGS run --world venice --seed 3 --config ${CLI_DATA}/lidar_rate_1e9.yaml
  STDERR "lidar_rate_1e9\\.yaml': sim\\.lidar\\.rate_hz = 1e\\+09: must be in \\(0, 100\\]")
airhunt_cli_test(NAME run_camera_rate_1e9 RC 2
  ARGS run --world venice --seed 3 --config ${CLI_DATA}/camera_rate_1e9.yaml
  STDERR "camera_rate_1e9\\.yaml': sim\\.camera\\.rate_hz = 1e\\+09: must be in \\(0, 60\\]")

# Hardening (issue 23): every write is checked. A failed write is exit 1 naming the file; stdout
# included (`--json > full disk`).
airhunt_cli_test(NAME run_events_to_full_device RC 1
  ARGS run --world neighborhood --seed 3 --config ${CLI_DATA}/mission_small.yaml --events /dev/full
  STDERR "--events: cannot write '/dev/full'")
airhunt_cli_test(NAME run_record_tours_to_full_device RC 1
  ARGS run --world neighborhood --seed 3 --config ${CLI_DATA}/mission_small.yaml --record-tours /dev/full
  STDERR "--record-tours: cannot write '/dev/full'")
airhunt_cli_test(NAME run_record_tours_to_a_directory RC 2
  ARGS run --world neighborhood --seed 3 --config ${CLI_DATA}/mission_small.yaml --record-tours ${CLI_DATA}
  STDERR "--record-tours: '.*data' is a directory, not a file")
airhunt_cli_test(NAME world_render_to_full_device RC 1
  ARGS world render ${CLI_TMP}/venice3 --out /dev/full STDERR "cannot write '/dev/full'")
set_tests_properties(cli.world_render_to_full_device PROPERTIES DEPENDS cli.world_generate)
airhunt_cli_test(NAME json_to_full_stdout RC 1 STDOUT_FILE /dev/full
  ARGS sop solve ${CMAKE_SOURCE_DIR}/data/sop/ESC12.sop --json STDERR "cannot write to standard output")
airhunt_cli_test(NAME run_out_leaves_no_temporaries RC 0
  SHELL "rm -rf ${CLI_TMP}/run_tmp_check && $AIRHUNT run --world neighborhood --seed 3 --config ${CLI_DATA}/mission_small.yaml --out ${CLI_TMP}/run_tmp_check >/dev/null && ls ${CLI_TMP}/run_tmp_check"
  STDOUT "config.yaml\nepisode.replay.gz\nresult.json\n$")

# Hardening (issue 23): text from outside is valid UTF-8 where it enters.
airhunt_cli_test(NAME run_instruction_invalid_utf8 RC 2
  SHELL "$AIRHUNT run --world neighborhood --seed 3 --instruction \"$(printf 'car \\377')\""
  STDERR "--instruction: .* is not UTF-8 text: invalid UTF-8 at byte 4")
airhunt_cli_test(NAME run_prompt_file_invalid_utf8 RC 2
  SHELL "rm -rf ${CLI_TMP}/bad_prompts && cp -r ${CMAKE_SOURCE_DIR}/data/prompts ${CLI_TMP}/bad_prompts && printf 'rate \\377\\n' >> ${CLI_TMP}/bad_prompts/task1.txt && $AIRHUNT run --world downtown --seed 3 --vlm openai --vlm-url http://127.0.0.1:9/v1 --vlm-model test --prompts ${CLI_TMP}/bad_prompts"
  STDERR "bad_prompts/task1\\.txt': invalid UTF-8 at byte [0-9]+ \\(line [0-9]+\\)")

# Hardening (issue 23): no silent wrong answers.
airhunt_cli_test(NAME run_vlm_openai_says_it_runs_in_real_time RC 1
  ARGS run --world downtown --seed 3 --vlm openai --vlm-url http://127.0.0.1:9/v1 --vlm-model test
  STDERR "--vlm openai: the episode runs in real time")
airhunt_cli_test(NAME run_openai_section_validated_unused RC 2
  ARGS run --world neighborhood --seed 3 --config ${CLI_DATA}/openai_bad_section.yaml
  STDERR "vlm\\.openai\\.max_attempts = 0: must be in \\[1, 20\\]")
airhunt_cli_test(NAME sop_tours_directory RC 2
  ARGS sop tours ${CLI_DATA} STDERR "tour records file '.*data' is a directory, not a file")
airhunt_cli_test(NAME run_config_too_large RC 2
  SHELL "head -c 17000000 /dev/zero | tr '\\000' '#' > ${CLI_TMP}/huge_config.yaml && $AIRHUNT run --world neighborhood --seed 3 --config ${CLI_TMP}/huge_config.yaml"
  STDERR "huge_config\\.yaml' is 17000000 bytes, more than the 16777216 this reader accepts")

# Hardening (issue 23): an installed airhunt finds its data beside itself (PREFIX/share/airhunt),
# not in the source tree: `demo` runs from the prefix, and with the prefix's affinity table gone
# it names the prefix's path (the source tree's copy is not used).
airhunt_cli_test(NAME installed_demo_uses_prefix_data RC 2
  SHELL "rm -rf ${CLI_TMP}/prefix && ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${CLI_TMP}/prefix >/dev/null && cd ${CLI_TMP} && ${CLI_TMP}/prefix/bin/airhunt demo --out ${CLI_TMP}/demo_installed >/dev/null && echo demo-ok >&2 && rm ${CLI_TMP}/prefix/share/airhunt/affinity/affinity.yaml && ${CLI_TMP}/prefix/bin/airhunt demo --out ${CLI_TMP}/demo_installed"
  STDERR "demo-ok.*prefix/share/airhunt/affinity/affinity\\.yaml")
set_tests_properties(cli.installed_demo_uses_prefix_data PROPERTIES TIMEOUT 300)
# The installed viewer page (web/CMakeLists.txt installs it to PREFIX/share/airhunt/web): after the
# prefix is moved, `view --check` names the page beside the moved binary. Without the viewer build
# (no npm) nothing installs the page, so the test puts one there: it then checks the lookup only.
if(AIRHUNT_BUILD_VIEWER)
  set(view_page_setup "test -f ${CLI_TMP}/prefix_view/share/airhunt/web/index.html")
else()
  set(view_page_setup "mkdir -p ${CLI_TMP}/prefix_view/share/airhunt/web && echo '<html></html>' > ${CLI_TMP}/prefix_view/share/airhunt/web/index.html")
endif()
airhunt_cli_test(NAME installed_view_finds_its_page_after_a_move RC 0
  SHELL "rm -rf ${CLI_TMP}/prefix_view ${CLI_TMP}/prefix_view_moved && ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${CLI_TMP}/prefix_view >/dev/null && ${view_page_setup} && mv ${CLI_TMP}/prefix_view ${CLI_TMP}/prefix_view_moved && cd ${CLI_TMP} && ${CLI_TMP}/prefix_view_moved/bin/airhunt view ${CLI_TMP}/run3/episode.replay.gz --check --json"
  STDOUT "\"web_dir\": *\"[^\"]*prefix_view_moved/share/airhunt/web\"")
set_tests_properties(cli.installed_view_finds_its_page_after_a_move PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED run3_replay)

# Found by fuzzing (issue 23): a PLY header with a garbled line made Assimp abort in an internal
# assertion (exit 134); the header check refuses it naming the line.
airhunt_cli_test(NAME world_import_garbled_ply_header RC 2
  ARGS world import --mesh ${CLI_DATA}/garbled_header.ply --labels ${CLI_DATA}/all_grass_labels.json --out ${CLI_TMP}/garbled_ply
  STDERR "garbled_header\\.ply' line 5: unknown header keyword 'proper'")
