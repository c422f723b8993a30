// libFuzzer harness: the DP-SLAM native reader.
#include "dpslam/error.hpp"
#include "dpslam/io/log_io.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = dpslam::fuzz::WriteInput(data, size, "input.log");
  try {
    auto reader = dpslam::OpenLog(path, dpslam::LogFormat::kNative);
    while (reader->Next()) {
    }
  } catch (const dpslam::InputError&) {
  }
  return 0;
}
