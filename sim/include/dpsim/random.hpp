#pragma once
// Reproducible random streams for the simulator (DESIGN.md section 4, "Deterministic").
//
// One scenario seed drives every stream; each random source (encoder noise, laser noise, each
// event kind, ...) gets its own stream, derived from (seed, stream id) by dpslam::Random::Stream,
// so that adding draws to one source never changes another. No standard library distribution
// is used: their output differs between library implementations.

#include <cstdint>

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

// The simulator's samplers on top of the library's engine, its Gaussian and its stream
// derivation (dpslam::Random: xoshiro256** seeded through splitmix64, streams keyed by purpose
// and index), so that one engine and one sampler of each kind serve the whole project.
class Rng {
 public:
  // A stream determined by (seed, stream): equal arguments give equal sequences.
  Rng(std::uint64_t seed, std::uint64_t stream)
      : engine_(dpslam::Random::Stream(seed, 0, 0, dpslam::StreamPurpose::kSimulation, stream)) {}
  Rng(std::uint64_t seed, RandomStream stream) : Rng(seed, static_cast<std::uint64_t>(stream)) {}

  // The next 64 random bits.
  std::uint64_t NextU64() { return engine_.NextU64(); }

  // Uniform in [0, 1), 53 random bits.
  double Uniform01() { return engine_.Uniform01(); }

  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }

  // True with probability p (p <= 0 never, p >= 1 always).
  bool Bernoulli(double p) { return Uniform01() < p; }

  // Normal with the given mean and standard deviation (dpslam::Random::Gaussian).
  double Normal(double mean, double sigma) { return mean + sigma * engine_.Gaussian(); }

 private:
  dpslam::Random engine_;
};

}  // namespace dpsim
