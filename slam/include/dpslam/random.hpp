#pragma once
// Reproducible random numbers: a xoshiro256** engine seeded through splitmix64, with our own
// uniform and Gaussian samplers (no std:: distributions), and streams derived from
// (seed, level, iteration, purpose, index) so that results do not depend on the thread count.

#include <cmath>
#include <cstdint>
#include <numbers>

namespace dpslam {

// One step of splitmix64: a bijective 64-bit mixer.
inline std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// What a stream is used for; part of the stream key.
enum class StreamPurpose : std::uint64_t {
  kMotion = 1,
  kResample = 2,
  kTest = 3,
  kRecovery = 4,
  kSimulation = 5,  // the simulator's sources (dpsim::RandomStream is the index)
};

class Random {
 public:
  explicit Random(std::uint64_t seed) {
    std::uint64_t s = seed;
    for (auto& word : state_) {
      s = SplitMix64(s);
      word = s;
    }
  }

  // The stream for one (seed, level, iteration, purpose, index): independent of evaluation
  // order. `level` is the filter level that draws (0 = the scan level, 1 = the first level of
  // the hierarchy above it, ...), so that two levels with one seed never draw the same numbers;
  // it is folded into the purpose word, which level 0 leaves as it is.
  static Random Stream(std::uint64_t seed, std::uint32_t level, std::uint64_t iteration,
                       StreamPurpose purpose, std::uint64_t index) {
    const std::uint64_t purpose_word =
        static_cast<std::uint64_t>(purpose) | (static_cast<std::uint64_t>(level) << 32);
    std::uint64_t key = SplitMix64(seed);
    key = SplitMix64(key ^ iteration);
    key = SplitMix64(key ^ purpose_word);
    key = SplitMix64(key ^ index);
    return Random(key);
  }

  // 64 random bits (xoshiro256**).
  std::uint64_t NextU64() {
    const std::uint64_t result = Rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = Rotl(state_[3], 45);
    return result;
  }

  // Uniform in [0, 1) with 53 random bits.
  double Uniform01() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

  // Uniform integer in [0, n), n > 0 (from 53 bits; negligible bias for n far below 2^53).
  std::uint64_t UniformIndex(std::uint64_t n) {
    const auto i = static_cast<std::uint64_t>(Uniform01() * static_cast<double>(n));
    return i < n ? i : n - 1;
  }

  // Standard normal by Box-Muller (one value per call, the second is discarded).
  double Gaussian() {
    const double u1 = 1.0 - Uniform01();  // (0, 1]
    const double u2 = Uniform01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t state_[4];
};

}  // namespace dpslam
