# dpslam::slam: the DP-SLAM library. Depends on Eigen, zlib, TBB and the standard library only
# (DESIGN.md section 1): no Box2D, OpenCV, YAML or CLI headers, and it never prints.
add_library(dpslam_slam
  # Core data types shared by both halves.
  src/error.cpp
  src/memory_budget.cpp
  # Log formats and file I/O (include/dpslam/io, src/io).
  src/io/atomic_file.cpp
  src/io/carmen_reader.cpp
  src/io/carmen_writer.cpp
  src/io/input_file.cpp
  src/io/line_reader.cpp
  src/io/log_open.cpp
  src/io/log_summary.cpp
  src/io/message_lines.cpp
  src/io/native_reader.cpp
  src/io/occupancy_image_io.cpp
  src/io/trajectory_io.cpp
  # The filter: models, tree, grid, cache, engine (include/dpslam/filter, src/filter).
  src/filter/ancestry_map.cpp
  src/filter/culling.cpp
  src/filter/filter_steps.cpp
  src/filter/flat_filter.cpp
  src/filter/hierarchical_filter.cpp
  src/filter/motion_fit.cpp
  src/filter/motion_learner.cpp
  src/filter/motion_model.cpp
  src/filter/parallel.cpp
  src/filter/penetration_model.cpp
  src/filter/resampler.cpp
  src/filter/scan_matcher.cpp
  src/filter/slam_filter.cpp
  src/filter/slam_options.cpp
)
add_library(dpslam::slam ALIAS dpslam_slam)
target_include_directories(dpslam_slam
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dpslam_slam PUBLIC Eigen3::Eigen PRIVATE ZLIB::ZLIB TBB::tbb)
# Bit-exact results across builds of the library and the reference filter (STYLE.md).
target_compile_options(dpslam_slam PUBLIC -ffp-contract=off)
dpslam_set_warnings(dpslam_slam)
