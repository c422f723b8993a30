// libFuzzer harness: the PGM reader, within a memory budget.
#include "dpslam/error.hpp"
#include "dpslam/io/occupancy_image_io.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    dpslam::ReadPgm(dpslam::fuzz::WriteInput(data, size, "input.pgm"),
                    dpslam::fuzz::kFuzzMemoryBudget);
  } catch (const dpslam::InputError&) {
  }
  return 0;
}
