// dpslam_make_semireal: a semi-real log from a corrected CARMEN log (issue 11; dpsim/semireal.hpp).
//
//   dpslam_make_semireal ../shared/data/carmen/aces-corrected.log.gz -o out/aces_semireal
//       [--seed 1] [--scale-error 0.02] [--turn-error -0.02] [--drift-rad-per-m 0]
//       [--noise-m 0.005] [--noise-rad 0.005] [--period-s 1]
//
// writes log.clf, truth.tum, odometry.tum and truth.relations; `dpslam map OUT/log.clf` and
// `dpslam eval --truth OUT/truth.tum --odometry OUT/odometry.tum` score a run on it. Exit codes
// as dpslam's: 0 done, 1 bad input (file, line, field), 2 bad usage.

#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <filesystem>
#include <string>

#include "dpsim/semireal.hpp"
#include "dpslam/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Build a semi-real log: the real scans and corrected poses (as truth) of a CARMEN "
               "log, with seeded synthetic odometry (scale and heading bias, noise), restamped"};
  std::string input;
  std::string out_dir;
  dpsim::SemiRealOptions options;
  dpsim::SyntheticOdometryOptions& odometry = options.odometry;
  app.add_option("LOG", input, "Corrected CARMEN log (.clf/.log, maybe gzipped)")->required();
  app.add_option("-o,--out", out_dir, "Output folder (created if needed)")->required();
  app.add_option("--seed", odometry.seed, "Seed of the odometry noise")->capture_default_str();
  app.add_option("--scale-error", odometry.scale_error,
                 "Odometry distance is (1 + this) x the true distance")
      ->capture_default_str()
      ->check(CLI::Range(-0.5, 0.5));
  app.add_option("--turn-error", odometry.turn_error, "Odometry turn is (1 + this) x the true turn")
      ->capture_default_str()
      ->check(CLI::Range(-0.5, 0.5));
  app.add_option("--drift-rad-per-m", odometry.drift_rad_per_m, "Heading drift per metre")
      ->capture_default_str();
  app.add_option("--noise-m", odometry.noise_m, "Position noise, metres after 1 m")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--noise-rad", odometry.noise_rad, "Heading noise, radians after 1 rad or 1 m")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--period-s", options.period_s, "The k-th scan (from 1) is stamped k x this")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    const dpsim::SemiRealSummary summary = dpsim::WriteSemiRealLog(input, out_dir, options);
    fmt::print("semi-real log: {} scans, {:.1f} m of true path, odometry {:.2f} m off at the end "
               "-> {}\n",
               summary.scans, summary.truth_path_m, summary.odometry_end_error_m, out_dir);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
