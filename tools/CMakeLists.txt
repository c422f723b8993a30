# dpslam_report: pictures and reports for the tools (OpenCV lives here, not in the libraries).
add_library(dpslam_report
  report/animation.cpp
  report/html_report.cpp
  report/map_image.cpp
  report/metric_catalog.cpp
  report/plot_canvas.cpp
  report/plots.cpp
  report/run_stats.cpp
  report/sweep_report.cpp
  report/verdict.cpp
)
target_include_directories(dpslam_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dpslam_report
  PUBLIC dpslam::slam dpslam::eval nlohmann_json::nlohmann_json
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs fmt::fmt ZLIB::ZLIB)
dpslam_set_warnings(dpslam_report)

# YAML -> SlamOptions (a library so that the tests can check it).
add_library(dpslam_slam_config STATIC cli/slam_config.cpp)
target_include_directories(dpslam_slam_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dpslam_slam_config PUBLIC dpslam::slam dpslam::sim
                                                nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
dpslam_set_warnings(dpslam_slam_config)

# The command-line convention, the progress line and the output folders (a library so that the
# tests can check them).
add_library(dpslam_cli_support STATIC
  cli/command_line.cpp
  cli/output_folder.cpp
  cli/process_usage.cpp
  cli/progress.cpp
)
target_include_directories(dpslam_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dpslam_cli_support PUBLIC dpslam::slam CLI11::CLI11 fmt::fmt)
dpslam_set_warnings(dpslam_cli_support)

# The sweep machinery of `dpslam sweep` (issue 14): plan, run execution, engines, aggregation
# (a library so that the tests can check it).
add_library(dpslam_sweep STATIC
  cli/sweep_engines.cpp
  cli/sweep_execute.cpp
  cli/sweep_plan.cpp
  cli/sweep_results.cpp
)
target_include_directories(dpslam_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(dpslam_sweep PRIVATE DPSLAM_VERSION="${PROJECT_VERSION}")
target_link_libraries(dpslam_sweep
  PUBLIC dpslam::sim dpslam::eval dpslam_report dpslam_slam_config dpslam_cli_support
  PRIVATE yaml-cpp fmt::fmt nlohmann_json::nlohmann_json OpenSSL::Crypto)
dpslam_set_warnings(dpslam_sweep)

# The `dpslam` program: one executable, verbs in the style of git (DESIGN.md section 2).
add_executable(dpslam
  cli/eval_job.cpp
  cli/eval_report.cpp
  cli/main.cpp
  cli/map_yaml.cpp
  cli/map_job.cpp
  cli/verb_eval.cpp
  cli/verb_fit_motion.cpp
  cli/verb_info.cpp
  cli/verb_map.cpp
  cli/verb_run.cpp
  cli/verb_simulate.cpp
  cli/verb_sweep.cpp
  cli/simulate_job.cpp
)
target_compile_definitions(dpslam PRIVATE DPSLAM_VERSION="${PROJECT_VERSION}")
target_link_libraries(dpslam PRIVATE dpslam::slam dpslam::sim dpslam::eval dpslam_report CLI11::CLI11 fmt::fmt
                                     nlohmann_json::nlohmann_json dpslam_slam_config dpslam_sweep
                                     dpslam_cli_support)
dpslam_set_warnings(dpslam)

# Semi-real logs from corrected CARMEN logs (issue 11): real scans, synthetic odometry.
add_executable(dpslam_make_semireal semireal/make_semireal_log.cpp)
target_link_libraries(dpslam_make_semireal PRIVATE dpslam::sim CLI11::CLI11 fmt::fmt)
dpslam_set_warnings(dpslam_make_semireal)

# Benchmarks (Google Benchmark); numbers go to BENCHMARKS.md, never into tests (DESIGN.md 7).
if(DPSLAM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(dpslam_sim_bench bench/sim_bench.cpp)
  target_compile_definitions(dpslam_sim_bench PRIVATE DPSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(dpslam_sim_bench PRIVATE dpslam::sim benchmark::benchmark)
  dpslam_set_warnings(dpslam_sim_bench)
  # What the filter benchmarks share: fixed inputs, peak memory, fits, CSV (issue 12).
  add_library(dpslam_bench_support STATIC bench/bench_support.cpp)
  target_include_directories(dpslam_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(dpslam_bench_support PRIVATE
    DPSLAM_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  target_link_libraries(dpslam_bench_support PUBLIC dpslam::slam dpslam_cli_support
                                             PRIVATE dpslam::sim dpslam_slam_config)
  dpslam_set_warnings(dpslam_bench_support)
  # ms per iteration and peak memory of the flat filter (or the reference filter) against P.
  add_executable(dpslam_filter_bench bench/filter_bench.cpp)
  target_include_directories(dpslam_filter_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(dpslam_filter_bench PRIVATE dpslam_bench_support dpslam_report)
  dpslam_set_warnings(dpslam_filter_bench)
  # The kernels in cell visits per second beside the floor (a plain grid walk).
  add_executable(dpslam_kernel_bench bench/kernel_bench.cpp)
  target_link_libraries(dpslam_kernel_bench PRIVATE dpslam_bench_support)
  dpslam_set_warnings(dpslam_kernel_bench)
  # ms per iteration and memory lap by lap over a lapped scenario (the constant-time claim).
  add_executable(dpslam_lap_bench bench/lap_bench.cpp)
  target_compile_definitions(dpslam_lap_bench PRIVATE DPSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(dpslam_lap_bench PRIVATE dpslam_bench_support dpslam_report)
  dpslam_set_warnings(dpslam_lap_bench)
endif()
