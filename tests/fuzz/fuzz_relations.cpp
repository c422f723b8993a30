// libFuzzer harness: the relations reader (Kümmerle et al. 2009 format).
#include "dpslam/error.hpp"
#include "dpslam/io/trajectory_io.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    dpslam::ReadRelations(dpslam::fuzz::WriteInput(data, size, "input.relations"));
  } catch (const dpslam::InputError&) {
  }
  return 0;
}
