# The pipeline's determinism (DESIGN.md: same seed -> same bytes for any thread count): runs
# `dpslam run SCENARIO` with --threads 1 and --threads 2 and requires byte-identical
# trajectory.tum and metrics.json. Exit 3 (an expect: bound failed) is accepted here; the
# scenario's own test checks the bounds.
#   cmake -DDPSLAM=... -DSCENARIO=... -DOUT=... -P run_determinism.cmake
foreach(var DPSLAM SCENARIO OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_determinism.cmake: -D${var}= is required")
  endif()
endforeach()
file(REMOVE_RECURSE "${OUT}")
foreach(threads 1 2)
  execute_process(
    COMMAND "${DPSLAM}" run "${SCENARIO}" -o "${OUT}/threads_${threads}" -q --threads ${threads}
    RESULT_VARIABLE code)
  if(NOT code EQUAL 0 AND NOT code EQUAL 3)
    message(FATAL_ERROR "dpslam run --threads ${threads} failed with exit code ${code}")
  endif()
endforeach()
foreach(file trajectory.tum metrics.json)
  execute_process(
    COMMAND ${CMAKE_COMMAND} -E compare_files "${OUT}/threads_1/${file}" "${OUT}/threads_2/${file}"
    RESULT_VARIABLE differ)
  if(NOT differ EQUAL 0)
    message(FATAL_ERROR "${file} differs between --threads 1 and --threads 2 (${OUT})")
  endif()
endforeach()
message(STATUS "trajectory.tum and metrics.json identical for 1 and 2 threads")
