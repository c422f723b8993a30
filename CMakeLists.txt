cmake_minimum_required(VERSION 3.25)
project(dpslam VERSION 0.1.0 LANGUAGES CXX)

# DP-SLAM (Eliazar & Parr) with a Box2D simulator-in-the-loop testbed. See ../shared/DESIGN.md.

option(DPSLAM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(DPSLAM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(DPSLAM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(DPSLAM_BUILD_FUZZERS "Build the libFuzzer harnesses (clang; preset fuzz)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

include(cmake/warnings.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(TBB REQUIRED)
find_package(box2d CONFIG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenSSL REQUIRED)

add_subdirectory(slam)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(tools)

if(DPSLAM_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(DPSLAM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
