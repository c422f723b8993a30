// libFuzzer harness: the world loader (with the repository's image_rooms.pgm beside the input,
// so that image layers are reached).
#include "dpsim/world.hpp"
#include "dpslam/error.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dpslam::fuzz::LinkInScratch(DPSLAM_SOURCE_DIR "/worlds/image_rooms.pgm", "image_rooms.pgm");
  try {
    dpsim::LoadWorld(dpslam::fuzz::WriteInput(data, size, "world.yaml"),
                     dpslam::fuzz::kFuzzMemoryBudget);
  } catch (const dpslam::InputError&) {
  }
  return 0;
}
