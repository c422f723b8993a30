# dpslam::sim: the Box2D testbed (namespace dpsim). Box2D types never appear in its public
# headers; it may use dpslam's public data types, Box2D, yaml-cpp and OpenCV.
add_library(dpslam_sim
  src/version.cpp
)
add_library(dpslam::sim ALIAS dpslam_sim)
target_include_directories(dpslam_sim
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dpslam_sim
  PUBLIC dpslam::slam
  PRIVATE box2d::box2d yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs)
dpslam_set_warnings(dpslam_sim)
