# The `dpslam` program: one executable, verbs in the style of git (DESIGN.md section 2).
add_executable(dpslam
  cli/main.cpp
  cli/progress.cpp
  cli/verb_eval.cpp
  cli/verb_info.cpp
  cli/verb_map.cpp
  cli/verb_run.cpp
  cli/verb_simulate.cpp
)
target_include_directories(dpslam PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(dpslam PRIVATE DPSLAM_VERSION="${PROJECT_VERSION}")
target_link_libraries(dpslam PRIVATE dpslam::slam dpslam::sim dpslam::eval CLI11::CLI11 fmt::fmt
                                     nlohmann_json::nlohmann_json)
dpslam_set_warnings(dpslam)
