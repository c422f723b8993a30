// libFuzzer harness: the TUM trajectory reader.
#include "dpslam/error.hpp"
#include "dpslam/io/trajectory_io.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    dpslam::ReadTum(dpslam::fuzz::WriteInput(data, size, "input.tum"));
  } catch (const dpslam::InputError&) {
  }
  return 0;
}
