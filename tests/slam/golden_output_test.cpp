// Golden outputs of the flat filter (issue 9): the exact bytes of `trajectory.tum` and of the
// map (`map.pgm`, `map.yaml`) for the first 100 scans of the authors' loop5 log and for the
// tiny_room scenario, each at a fixed seed, pinned by a 64-bit FNV-1a digest. They were recorded
// before the filter was moved onto the shared engine and must not move with a refactor; a change
// that alters results on purpose updates them and says why in its commit message. History:
// tiny_room moved once, when the simulator's samplers moved onto dpslam::Random's Gaussian and
// stream derivation (its noise draws changed; the filter's did not, loop5's digests held).
//
// To re-record after such a change: run the test and copy the digests it prints on failure.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "testing/run_dpslam.hpp"
#include "testing/scan_files.hpp"

namespace dpslam {
namespace {

using testing::ReadText;
using testing::RunDpslam;

std::uint64_t Fnv1a64(const std::string& bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

std::string Hex(std::uint64_t value) {
  char text[19];
  std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(value));
  return text;
}

std::filesystem::path FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("dpslam_golden_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

// Checks the digest of one output file; on a mismatch prints the new digest to record.
void ExpectDigest(const std::filesystem::path& dir, const char* file, std::uint64_t expected) {
  const std::string bytes = ReadText(dir / file);
  ASSERT_FALSE(bytes.empty()) << dir / file << " is missing or empty";
  EXPECT_EQ(Hex(Fnv1a64(bytes)), Hex(expected)) << file << " in " << dir;
}

TEST(GoldenOutput, Loop5First100ScansFlatDefaultFilter) {
  const auto dir = FreshDir("loop5");
  const auto result = RunDpslam("map '" + testing::Loop5Path().string() + "' -o '" +
                                dir.string() + "' --flat --max-scans 100 -q");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  ExpectDigest(dir, "trajectory.tum", 0xfd45287bb124f4f4ULL);
  ExpectDigest(dir, "map.pgm", 0xa98a9e0cd1dd75b0ULL);
  ExpectDigest(dir, "map.yaml", 0x7236276be1654234ULL);
  std::filesystem::remove_all(dir);
}

TEST(GoldenOutput, TinyRoomScenarioFlat) {
  const auto dir = FreshDir("tiny_room");
  const auto result = RunDpslam("run scenarios/tiny_room.yaml --flat -o '" + dir.string() + "' -q");
  // The scenario's own test checks its expect: bounds (exit 3); this one only its bytes.
  ASSERT_TRUE(result.exit_code == 0 || result.exit_code == 3) << result.err;
  ExpectDigest(dir, "trajectory.tum", 0xd0811eda30e44e75ULL);
  ExpectDigest(dir, "map.pgm", 0x6a1c71bc0f02bdc1ULL);
  ExpectDigest(dir, "map.yaml", 0xcc761997f2d554a6ULL);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dpslam
