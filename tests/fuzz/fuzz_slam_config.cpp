// libFuzzer harness: SLAM options from YAML (`dpslam map --config`, a scenario's slam: block).
#include <string>

#include "cli/slam_config.hpp"
#include "dpslam/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    dpslam::cli::ParseSlamConfigYaml(std::string(reinterpret_cast<const char*>(data), size),
                                     "config.yaml");
  } catch (const dpslam::InputError&) {
  }
  return 0;
}
