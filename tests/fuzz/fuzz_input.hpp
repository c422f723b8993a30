#pragma once
// Shared by the libFuzzer harnesses (tests/fuzz): the readers take paths, so each input is
// written to a file in a scratch folder of this process (on /dev/shm when there is one). Every
// harness lets dpslam::InputError pass as the expected answer to bad input; any other exception
// escapes and libFuzzer reports it as a crash, as it does signals, sanitizer reports, hangs
// (-timeout) and memory beyond -rss_limit_mb.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace dpslam::fuzz {

// The scratch folder, made once per process.
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path shm = "/dev/shm";
    std::filesystem::path base =
        std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
    base /= "dpslam_fuzz_" + std::to_string(::getpid());
    std::filesystem::create_directories(base);
    return base;
  }();
  return dir;
}

// Writes the fuzzer's bytes to `name` in the scratch folder and returns its path.
inline std::filesystem::path WriteInput(const std::uint8_t* data, std::size_t size,
                                        const std::string& name) {
  const std::filesystem::path path = ScratchDir() / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// A link `name` in the scratch folder to `target` (worlds next to a fuzzed scenario, images next
// to a fuzzed world).
inline void LinkInScratch(const std::filesystem::path& target, const std::string& name) {
  const std::filesystem::path link = ScratchDir() / name;
  std::error_code ignored;
  if (!std::filesystem::exists(std::filesystem::symlink_status(link, ignored))) {
    std::filesystem::create_symlink(target, link, ignored);
  }
}

// Budget for the loaders under fuzzing, below libFuzzer's default -rss_limit_mb of 2048.
inline constexpr std::uint64_t kFuzzMemoryBudget = std::uint64_t{256} << 20;

}  // namespace dpslam::fuzz
