# dpslam::sim: the Box2D testbed (namespace dpsim). Box2D types never appear in its public
# headers; it may use dpslam's public data types, Box2D, yaml-cpp and OpenCV.
add_library(dpslam_sim
  src/scenario.cpp
  src/scenes.cpp
  src/semireal.cpp
  src/simulation_output.cpp
  src/simulator.cpp
  src/version.cpp
  src/world.cpp
  src/yaml_file.cpp
  src/yaml_reader.cpp
)
add_library(dpslam::sim ALIAS dpslam_sim)
target_include_directories(dpslam_sim
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dpslam_sim
  PUBLIC dpslam::slam
  PUBLIC yaml-cpp
  PRIVATE box2d::box2d opencv_core opencv_imgproc opencv_imgcodecs)
# Bit-exact results across builds of the same compiler (STYLE.md, Box2D habits).
target_compile_options(dpslam_sim PRIVATE -ffp-contract=off)
dpslam_set_warnings(dpslam_sim)
