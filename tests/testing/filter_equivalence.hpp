#pragma once
// Runs the library filter and the reference filter side by side and asserts (gtest) that they
// agree exactly after every scan: proposals, weights, resampling, poses, tree invariants and
// the statistics of every cell any particle touched (DESIGN.md section 5).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "dpslam/filter/flat_filter.hpp"
#include "testing/reference_filter.hpp"

namespace dpslam::testing {

// Sanitizer builds run the same tests on shorter logs (CI runs them under ASan + UBSan).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitizerBuild = true;
#else
inline constexpr bool kSanitizerBuild = false;
#endif


inline void ExpectSamePoses(const std::vector<Pose2>& a, const std::vector<Pose2>& b, const char* what,
                     std::size_t iteration) {
  ASSERT_EQ(a.size(), b.size()) << what << " at iteration " << iteration;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].x, b[i].x) << what << " " << i << " at iteration " << iteration;
    ASSERT_EQ(a[i].y, b[i].y) << what << " " << i << " at iteration " << iteration;
    ASSERT_EQ(a[i].theta, b[i].theta) << what << " " << i << " at iteration " << iteration;
  }
}

// Runs both filters over `scans` and compares them after every scan.
// `max_kept` (if given) receives the largest number of particles kept in any iteration;
// `recoveries` (if given) the number of iterations that drew recovery proposals.
inline void RunEquivalence(const std::vector<LaserScan>& scans, const SlamOptions& options,
                           std::size_t* max_kept = nullptr, std::size_t* recoveries = nullptr) {
  FlatFilter library(options);
  ReferenceFilter reference(options);
  std::size_t processed = 0;
  for (const LaserScan& scan : scans) {
    reference.Map().ClearTouched();
    const bool lib_processed = library.ProcessScan(scan).has_value();
    ASSERT_EQ(lib_processed, reference.ProcessScan(scan).has_value());
    if (!lib_processed) continue;
    ++processed;
    const IterationDetail& a = library.LastDetail();
    const IterationDetail& b = reference.LastDetail();
    const std::size_t it = a.iteration;
    ASSERT_EQ(a.iteration, b.iteration);
    ExpectSamePoses(a.proposal_poses, b.proposal_poses, "proposal", it);
    ASSERT_EQ(a.proposal_parents, b.proposal_parents) << "iteration " << it;
    ASSERT_EQ(a.log_weights.size(), b.log_weights.size());
    for (std::size_t i = 0; i < a.log_weights.size(); ++i) {
      ASSERT_EQ(a.log_weights[i], b.log_weights[i]) << "proposal " << i << " iteration " << it;
    }
    ASSERT_EQ(a.after_cheap, b.after_cheap);
    ASSERT_EQ(a.after_full, b.after_full);
    ASSERT_EQ(a.recovery_proposals, b.recovery_proposals) << "iteration " << it;
    if (recoveries != nullptr && a.recovery_proposals > 0) ++*recoveries;
    ASSERT_EQ(a.kept, b.kept) << "iteration " << it;
    ASSERT_EQ(a.draws, b.draws) << "iteration " << it;
    if (max_kept != nullptr) *max_kept = std::max(*max_kept, a.kept.size());
    ASSERT_EQ(library.BestParticle(), reference.BestParticle());

    const CopyMapBackend& copies = reference.Map();
    const auto& leaves = library.ParticleNodes();
    const std::size_t particles = reference.ParticleNodes().size();
    ASSERT_EQ(leaves.size(), particles);
    ExpectSamePoses(library.ParticlePoses(), reference.ParticlePoses(), "particle", it);
    ASSERT_EQ(library.Map().CheckInvariants(leaves), "") << "iteration " << it;

    // Every cell any particle read or changed: the cached view, the tree walk and the copy
    // agree for every particle.
    for (const std::uint64_t key : copies.TouchedCells()) {
      const int cx = KeyX(key), cy = KeyY(key);
      for (std::size_t p = 0; p < particles; ++p) {
        const auto found = copies.MapOf(p).find(key);
        const CellStats* cached = library.Map().View(p, cx, cy);
        const auto walked = library.Map().SlowView(leaves[p], cx, cy);
        if (found == copies.MapOf(p).end()) {
          ASSERT_EQ(cached, nullptr) << "cell " << cx << "," << cy << " particle " << p;
          ASSERT_FALSE(walked.has_value());
        } else {
          ASSERT_NE(cached, nullptr) << "cell " << cx << "," << cy << " particle " << p;
          ASSERT_EQ(cached->distance, found->second.distance) << "iteration " << it;
          ASSERT_EQ(cached->hits, found->second.hits) << "iteration " << it;
          ASSERT_EQ(*walked, found->second);
        }
      }
    }
  }
  ASSERT_GT(processed, 5u);
  ExpectSamePoses(library.EstimatedPoses(), reference.EstimatedPoses(), "trajectory", 0);
  ASSERT_EQ(library.EstimatedPoses().size(), scans.size());
  // The whole map of every particle, once at the end.
  for (std::size_t p = 0; p < reference.ParticleNodes().size(); ++p) {
    const CopyMapBackend::CellMap& copy = reference.Map().MapOf(p);
    std::size_t cells = 0;
    library.Map().ForEachCellOfLineage(
        library.ParticleNodes()[p], [&](int cx, int cy, const CellStats& stats) {
          ++cells;
          const auto found = copy.find(CellKey(cx, cy));
          ASSERT_NE(found, copy.end());
          ASSERT_EQ(stats, found->second);
        });
    ASSERT_EQ(cells, copy.size()) << "particle " << p;
  }
  // The map images agree too (the same OccupancyFromCells over either backend).
  const OccupancyImage a = library.BestMap(), b = reference.BestMap();
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.pixels, b.pixels);
}

inline SlamOptions EquivalenceOptions(std::size_t particles, std::size_t samples,
                                      std::uint64_t seed) {
  SlamOptions options;
  options.filter.particles = particles;
  options.filter.samples = samples;
  options.filter.seed = seed;
  options.filter.threads = 2;
  return options;
}

// A motion model as tight as a well-fitted one (the synthetic log's odometry is off by 3 % of
// each increment), so that a jump of the odometry is far outside the normal proposals.
inline MotionModelOptions TightMotionModel() {
  MotionModelOptions m;
  m.prior = MotionPrior::kGiven;
  m.mean_c_d = 0.0, m.mean_c_t = 0.0, m.mean_d_d = 1.0, m.mean_d_t = 0.0;
  m.mean_t_d = 0.0, m.mean_t_t = 1.0;
  m.sigma_c_d = 0.05, m.sigma_c_t = 0.0, m.sigma_d_d = 0.06, m.sigma_d_t = 0.0;
  m.sigma_t_d = 0.002, m.sigma_t_t = 0.06;
  m.min_sigma_c_cells = 0.2, m.min_sigma_d_cells = 0.2, m.min_sigma_t_rad = 0.005;
  return m;
}

struct EquivalenceCase {
  std::size_t particles;
  std::size_t samples;
  std::uint64_t seed;
};

// Readable test names: "P5_S50_seed1" (gtest output and the ctest names).
inline std::string CaseName(const EquivalenceCase& c) {
  return "P" + std::to_string(c.particles) + "_S" + std::to_string(c.samples) + "_seed" +
         std::to_string(c.seed);
}
inline void PrintTo(const EquivalenceCase& c, std::ostream* os) { *os << CaseName(c); }
// Name generator for INSTANTIATE_TEST_SUITE_P.
inline std::string CaseTestName(const ::testing::TestParamInfo<EquivalenceCase>& info) {
  return CaseName(info.param);
}

}  // namespace dpslam::testing
