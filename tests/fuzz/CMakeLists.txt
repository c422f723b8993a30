# libFuzzer harnesses for every reader and loader of user input (issue 13). Built with clang
# (preset fuzz: the libraries with -fsanitize=fuzzer-no-link,address,undefined, the harnesses
# linked with -fsanitize=fuzzer); tests/fuzz/run_fuzzers.sh builds and runs them with the seed
# corpora of tests/data, worlds/ and scenarios/.
set(DPSLAM_FUZZERS carmen native tum relations pgm world scenario slam_config)
foreach(name IN LISTS DPSLAM_FUZZERS)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE DPSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE dpslam::slam)
endforeach()
target_link_libraries(fuzz_world PRIVATE dpslam::sim)
target_link_libraries(fuzz_scenario PRIVATE dpslam::sim)
target_link_libraries(fuzz_slam_config PRIVATE dpslam_slam_config)
list(TRANSFORM DPSLAM_FUZZERS PREPEND fuzz_ OUTPUT_VARIABLE DPSLAM_FUZZER_TARGETS)
add_custom_target(all_fuzzers DEPENDS ${DPSLAM_FUZZER_TARGETS})
