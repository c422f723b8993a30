#pragma once
// Reproducible random streams for the simulator (DESIGN.md section 4, "Deterministic").
//
// One scenario seed drives every stream; each random source (encoder noise, laser noise, each
// event kind, ...) gets its own stream, derived from (seed, stream id) with splitmix64, so that
// adding draws to one source never changes another. The samplers are written here on top of
// xoshiro256** and never use the standard library's distributions, whose output differs between
// library implementations.

#include <cmath>
#include <cstdint>
#include <numbers>

namespace dpsim {

// The random sources of a simulation, one stream each.
enum class RandomStream : std::uint64_t {
  kEncoderLeft = 1,
  kEncoderRight = 2,
  kLaserNoise = 3,
  kLaserSpurious = 4,
  kLaserDropout = 5,
  kWheelSlip = 6,
  kBump = 7,
  kEncoderSpike = 8,
  kCorruptedScan = 9,
  kTest = 100,  // for tests that need a stream of their own
};

// splitmix64 step: advances `state` and returns the next output.
inline std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// xoshiro256** (Blackman & Vigna) with its own samplers.
class Rng {
 public:
  // A stream determined by (seed, stream): equal arguments give equal sequences.
  Rng(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t state = seed ^ (stream * 0xD1B54A32D192ED03ULL);
    for (auto& word : s_) word = SplitMix64(state);
  }
  Rng(std::uint64_t seed, RandomStream stream) : Rng(seed, static_cast<std::uint64_t>(stream)) {}

  // The next 64 random bits.
  std::uint64_t NextU64() {
    const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1), 53 random bits.
  double Uniform01() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }

  // True with probability p (p <= 0 never, p >= 1 always).
  bool Bernoulli(double p) { return Uniform01() < p; }

  // Normal with the given mean and standard deviation (Box-Muller, both values used in turn).
  double Normal(double mean, double sigma) {
    if (has_spare_) {
      has_spare_ = false;
      return mean + sigma * spare_;
    }
    double u1 = Uniform01();
    while (u1 <= 0.0) u1 = Uniform01();
    const double u2 = Uniform01();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * std::numbers::pi * u2;
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return mean + sigma * radius * std::cos(angle);
  }

 private:
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace dpsim
