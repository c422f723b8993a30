include(GoogleTest)

# Shared helpers for tests: scene set-up, fixtures' paths, the reference filter.
add_library(dpslam_testing INTERFACE)
target_include_directories(dpslam_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(dpslam_testing INTERFACE
  DPSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DPSLAM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  DPSLAM_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

# dpslam_add_test(NAME SOURCES a.cpp ... [LIBS ...] [LABELS ...]): one GoogleTest binary whose
# tests are registered with ctest one by one.
function(dpslam_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE dpslam_testing ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  dpslam_set_warnings(${name})
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS "${labels}"
    DISCOVERY_TIMEOUT 60)
endfunction()

dpslam_add_test(slam_core_test
  SOURCES slam/pose_test.cpp slam/atomic_file_test.cpp
  LIBS dpslam::slam)

dpslam_add_test(slam_log_io_test
  SOURCES slam/log_io_test.cpp slam/log_invalid_input_test.cpp slam/log_summary_test.cpp
  LIBS dpslam::slam ZLIB::ZLIB)
dpslam_add_test(slam_trajectory_io_test
  SOURCES slam/trajectory_io_test.cpp slam/occupancy_image_io_test.cpp
  LIBS dpslam::slam)
dpslam_add_test(slam_log_info_cli_test
  SOURCES slam/log_info_cli_test.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(slam_log_info_cli_test PRIVATE DPSLAM_BINARY="$<TARGET_FILE:dpslam>")
add_dependencies(slam_log_info_cli_test dpslam)

dpslam_add_test(eval_metrics_test
  SOURCES eval/trajectory_metrics_test.cpp eval/map_metrics_test.cpp
          eval/metric_direction_test.cpp eval/statistics_test.cpp
  LIBS dpslam::eval)

# The lost-track detector, also on the library filter over the synthetic log.
dpslam_add_test(eval_track_health_test
  SOURCES eval/track_health_test.cpp
  LIBS dpslam::eval dpslam_reference_filter)

# The detector end to end on a wedged robot (simulator and filter, about 200 scans).
dpslam_add_test(eval_lost_track_scenario_test
  SOURCES eval/lost_track_scenario_test.cpp
  LIBS dpslam::slam nlohmann_json::nlohmann_json
  LABELS scenario)
target_compile_definitions(eval_lost_track_scenario_test PRIVATE
  DPSLAM_BINARY="$<TARGET_FILE:dpslam>")
add_dependencies(eval_lost_track_scenario_test dpslam)

dpslam_add_test(eval_report_test
  SOURCES eval/report_test.cpp
  LIBS dpslam_report)

# Runs the built dpslam binary on tests/data/eval/.
dpslam_add_test(eval_cli_test
  SOURCES eval/eval_cli_test.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(eval_cli_test PRIVATE DPSLAM_BINARY="$<TARGET_FILE:dpslam>")
add_dependencies(eval_cli_test dpslam)

dpslam_add_test(sim_test
  SOURCES sim/kinematics_test.cpp sim/laser_test.cpp sim/odometry_test.cpp sim/events_test.cpp
          sim/determinism_test.cpp sim/world_scenario_test.cpp sim/semireal_test.cpp
  LIBS dpslam::sim)
dpslam_add_test(sim_scenario_test
  SOURCES sim/simulate_scenario_test.cpp
  LIBS dpslam::sim
  LABELS scenario)
target_compile_definitions(sim_scenario_test PRIVATE DPSLAM_BINARY="$<TARGET_FILE:dpslam>")
add_dependencies(sim_scenario_test dpslam)

# The DP-SLAM filter (slam helper).
add_library(dpslam_reference_filter STATIC
  testing/synthetic_scans.cpp)
target_link_libraries(dpslam_reference_filter PUBLIC dpslam::slam dpslam_testing)
dpslam_set_warnings(dpslam_reference_filter)
dpslam_add_test(slam_model_test
  SOURCES slam/penetration_model_test.cpp slam/motion_model_test.cpp slam/resampler_test.cpp
          slam/culling_test.cpp slam/filter_steps_test.cpp slam/motion_fit_test.cpp
  LIBS dpslam::slam)
dpslam_add_test(slam_ancestry_map_test
  SOURCES slam/ancestry_map_test.cpp
  LIBS dpslam::slam)
dpslam_add_test(slam_filter_test
  SOURCES slam/filter_equivalence_test.cpp slam/filter_determinism_test.cpp
          slam/filter_memory_test.cpp slam/filter_recovery_test.cpp slam/hierarchical_filter_test.cpp
          slam/motion_learner_test.cpp slam/scan_matcher_test.cpp
  LIBS dpslam_reference_filter)
dpslam_add_test(slam_filter_loop5_test
  SOURCES slam/filter_loop5_equivalence_test.cpp
  LIBS dpslam_reference_filter
  LABELS slow)
dpslam_add_test(slam_config_test
  SOURCES tools/slam_config_test.cpp
  LIBS dpslam_slam_config)

# The scenario suite (issue 5; scenarios/README.md): `dpslam run` end to end, failing on exit 3
# (an expect: bound missed) or any other error. Label `scenario`: the fast set, part of
# `ctest --preset release`; label `slow`: the long runs and the scenarios that miss a goal
# (`ctest --preset release-slow`). Each run maps on one thread (the bytes are the same on any
# thread count, FilterDeterminismTest and scenario.determinism_tiny_room check that), so that
# ctest -j2 runs two at once: the second core of one run buys only about 1.35x (issue 12).
# COST is about the run's seconds on one core, so that the longest start first.
# Slow for their length.
# stranger_pivot, stranger_offcentre: the filter's defaults on robots nobody fitted (issue 11;
# two passes each, motion.learn.passes).
set(DPSLAM_FAST_SCENARIOS tiny_room loop_1lap loop_5laps stress_corrupted_scan stress_people
    stress_encoder_spike stress_wheel_slip stress_bump stranger_pivot stranger_offcentre)
# stress_wedged loses track on purpose (the lost-track detector); stress_clutter misses its
# goals with the filter's defaults so far (issue 11).
set(DPSLAM_SLOW_SCENARIOS loop_25laps office_tour long_hall symmetric_corridors open_hall warehouse
    cluttered_lab image_rooms stress_wedged stress_clutter)
set(DPSLAM_SCENARIO_COST_loop_5laps 360)
set(DPSLAM_SCENARIO_COST_stress_corrupted_scan 110)
set(DPSLAM_SCENARIO_COST_stress_people 85)
set(DPSLAM_SCENARIO_COST_loop_1lap 75)
set(DPSLAM_SCENARIO_COST_stress_bump 65)
set(DPSLAM_SCENARIO_COST_stress_wheel_slip 65)
set(DPSLAM_SCENARIO_COST_stress_encoder_spike 60)
set(DPSLAM_SCENARIO_COST_stranger_pivot 90)
set(DPSLAM_SCENARIO_COST_stranger_offcentre 120)
foreach(scenario IN LISTS DPSLAM_FAST_SCENARIOS DPSLAM_SLOW_SCENARIOS)
  set(label scenario)
  if(scenario IN_LIST DPSLAM_SLOW_SCENARIOS)
    set(label slow)
  endif()
  add_test(NAME scenario.${scenario}
    COMMAND $<TARGET_FILE:dpslam> run scenarios/${scenario}.yaml
            -o ${CMAKE_BINARY_DIR}/scenario_runs/${scenario} -q --threads 1
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set(cost 5)
  if(DEFINED DPSLAM_SCENARIO_COST_${scenario})
    set(cost ${DPSLAM_SCENARIO_COST_${scenario}})
  endif()
  set_tests_properties(scenario.${scenario} PROPERTIES LABELS ${label} COST ${cost})
endforeach()
add_test(NAME scenario.determinism_tiny_room
  COMMAND ${CMAKE_COMMAND} -DDPSLAM=$<TARGET_FILE:dpslam> -DSCENARIO=scenarios/tiny_room.yaml
          -DOUT=${CMAKE_BINARY_DIR}/scenario_runs/determinism_tiny_room
          -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/run_determinism.cmake
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(scenario.determinism_tiny_room PROPERTIES LABELS scenario PROCESSORS 2)

# Golden digests of the flat filter's outputs (issue 9): pinned before the engine refactor.
dpslam_add_test(slam_golden_output_test
  SOURCES slam/golden_output_test.cpp
  LIBS dpslam::slam)
target_compile_definitions(slam_golden_output_test PRIVATE DPSLAM_BINARY="$<TARGET_FILE:dpslam>")
add_dependencies(slam_golden_output_test dpslam)

# The command-line convention of every verb, and usage errors (tools/cli/command_line.hpp).
dpslam_add_test(cli_convention_test
  SOURCES tools/cli_convention_test.cpp)
target_compile_definitions(cli_convention_test PRIVATE DPSLAM_BINARY="$<TARGET_FILE:dpslam>")
add_dependencies(cli_convention_test dpslam)

# The hostile input suite (issue 13): tests/hostile/cases.tsv and tests/data/hostile, written by
# tests/hostile/make_cases.py; each case runs the dpslam binary under a 1 GiB address-space limit
# and a 60 s liveness limit.
dpslam_add_test(hostile_test
  SOURCES hostile/hostile_test.cpp)
target_compile_definitions(hostile_test PRIVATE DPSLAM_BINARY="$<TARGET_FILE:dpslam>"
  DPSLAM_HOSTILE_TABLE="${CMAKE_CURRENT_SOURCE_DIR}/hostile/cases.tsv")
add_dependencies(hostile_test dpslam)

# `dpslam sweep` (issue 14): the plan and the aggregation as libraries, the command line
# (including the Slurm --dry-run script) through the program, resuming after SIGINT, SIGKILL and
# a crashed run, and the Slurm engine against real daemons (skipped, with the reason, where
# they cannot start; .ci/run installs slurm-wlm and munge).
dpslam_add_test(sweep_test
  SOURCES tools/sweep_plan_test.cpp tools/sweep_results_test.cpp
  LIBS dpslam_sweep yaml-cpp)
dpslam_add_test(sweep_cli_test
  SOURCES tools/sweep_cli_test.cpp)
target_compile_definitions(sweep_cli_test PRIVATE DPSLAM_BINARY="$<TARGET_FILE:dpslam>")
add_dependencies(sweep_cli_test dpslam)
add_test(NAME sweep.resume
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/sweep_resume_test.sh $<TARGET_FILE:dpslam>
          tests/data/sweep/resume.yaml ${CMAKE_BINARY_DIR}/sweep_runs/resume
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep.resume PROPERTIES LABELS scenario PROCESSORS 2)
add_test(NAME sweep.slurm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/slurm_sweep_test.sh $<TARGET_FILE:dpslam>
          tests/data/sweep/tiny.yaml ${CMAKE_BINARY_DIR}/sweep_runs/slurm
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep.slurm PROPERTIES LABELS scenario PROCESSORS 2 SKIP_RETURN_CODE 77)

# `dpslam map`'s passes over a log whose motion model is learned (issue 11 item 3).
dpslam_add_test(map_passes_test
  SOURCES tools/map_passes_test.cpp
  LIBS dpslam::slam nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(map_passes_test PRIVATE DPSLAM_BINARY="$<TARGET_FILE:dpslam>")
add_dependencies(map_passes_test dpslam)

dpslam_add_test(cli_support_test
  SOURCES tools/cli_support_test.cpp
  LIBS dpslam_cli_support)

# Signals, killed processes, reused folders, full disks (issue 13 item 4), with child processes.
dpslam_add_test(cli_fault_test
  SOURCES tools/cli_fault_test.cpp
  LIBS dpslam_cli_support)
target_compile_definitions(cli_fault_test PRIVATE DPSLAM_BINARY="$<TARGET_FILE:dpslam>")
add_dependencies(cli_fault_test dpslam)

# The hostile suite's command-line cases (issue 13): flags and output paths.
dpslam_add_test(cli_hostile_test
  SOURCES hostile/cli_hostile_test.cpp
  LIBS dpslam::slam)
target_compile_definitions(cli_hostile_test PRIVATE DPSLAM_BINARY="$<TARGET_FILE:dpslam>")
add_dependencies(cli_hostile_test dpslam)
