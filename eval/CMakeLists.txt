# dpslam::eval: metrics against ground truth (DESIGN.md section 6). Depends on dpslam::slam.
add_library(dpslam_eval
  src/distance_transform.cpp
  src/map_metrics.cpp
  src/metric_direction.cpp
  src/statistics.cpp
  src/track_health.cpp
  src/trajectory_metrics.cpp
)
add_library(dpslam::eval ALIAS dpslam_eval)
target_include_directories(dpslam_eval
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dpslam_eval PUBLIC dpslam::slam)
dpslam_set_warnings(dpslam_eval)
