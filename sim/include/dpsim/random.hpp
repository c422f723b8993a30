#pragma once
// Reproducible random streams for the simulator (DESIGN.md section 4, "Deterministic").
//
// One scenario seed drives every stream; each random source (encoder noise, laser noise, each
// event kind, ...) gets its own stream, derived from (seed, stream id) with splitmix64, so that
// adding draws to one source never changes another. The samplers are written here on top of
// dpslam::Random (xoshiro256**) and never use the standard library's distributions, whose output differs between
// library implementations.

#include <cmath>
#include <cstdint>
#include <numbers>

#include "dpslam/random.hpp"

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

// The simulator's samplers on top of the library's engine (dpslam::Random: xoshiro256**
// seeded through splitmix64), so that one engine serves the whole project.
class Rng {
 public:
  // A stream determined by (seed, stream): equal arguments give equal sequences.
  Rng(std::uint64_t seed, std::uint64_t stream)
      : engine_(seed ^ (stream * 0xD1B54A32D192ED03ULL)) {}
  Rng(std::uint64_t seed, RandomStream stream) : Rng(seed, static_cast<std::uint64_t>(stream)) {}

  // The next 64 random bits.
  std::uint64_t NextU64() { return engine_.NextU64(); }

  // Uniform in [0, 1), 53 random bits.
  double Uniform01() { return engine_.Uniform01(); }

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
  dpslam::Random engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace dpsim
