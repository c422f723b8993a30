# dpslam::slam: the DP-SLAM library. Depends on Eigen, zlib, TBB and the standard library only
# (DESIGN.md section 1): no Box2D, OpenCV, YAML or CLI headers, and it never prints.
add_library(dpslam_slam
  src/ancestry_map.cpp
  src/atomic_file.cpp
  src/carmen_reader.cpp
  src/carmen_writer.cpp
  src/error.cpp
  src/filter_steps.cpp
  src/line_reader.cpp
  src/log_open.cpp
  src/log_summary.cpp
  src/motion_model.cpp
  src/native_reader.cpp
  src/occupancy_image.cpp
  src/particle_filter.cpp
  src/penetration_model.cpp
  src/resampler.cpp
  src/slam_options.cpp
  src/trajectory_io.cpp
)
add_library(dpslam::slam ALIAS dpslam_slam)
target_include_directories(dpslam_slam
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dpslam_slam PUBLIC Eigen3::Eigen PRIVATE ZLIB::ZLIB TBB::tbb)
# Bit-exact results across builds of the library and the reference filter (STYLE.md).
target_compile_options(dpslam_slam PUBLIC -ffp-contract=off)
dpslam_set_warnings(dpslam_slam)
