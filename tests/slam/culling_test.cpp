// Culling (paper section 7) on its own: the threshold rule, ties, the last survivor, the cheap
// prepass as a filter only, and the plans' beam order.

#include "dpslam/filter/culling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <vector>

namespace dpslam {
namespace {

constexpr double kCulled = -std::numeric_limits<double>::infinity();

auto Serial() {
  return [](std::size_t n, const auto& body) {
    for (std::size_t i = 0; i < n; ++i) body(i);
  };
}

TEST(CullBelowBestTest, AProposalExactlyAtTheThresholdSurvives) {
  std::vector<double> w = {-10.0, -23.0, -23.5, -10.0};
  EXPECT_EQ(CullBelowBest(w, 13.0), 3u);
  EXPECT_EQ(w[0], -10.0);
  EXPECT_EQ(w[1], -23.0);  // exactly 13 below the best: kept
  EXPECT_EQ(w[2], kCulled);
  EXPECT_EQ(w[3], -10.0);  // a tie with the best: kept
}

TEST(CullBelowBestTest, AlreadyCulledEntriesStayCulledAndDoNotCount) {
  std::vector<double> w = {kCulled, -1.0, kCulled};
  EXPECT_EQ(CullBelowBest(w, 0.5), 1u);
  EXPECT_EQ(w[0], kCulled);
  EXPECT_EQ(w[2], kCulled);
}

// score(i, beam, cheap) from a table: the log scores of proposal i per beam.
struct TableScore {
  std::vector<std::vector<double>> full_log;
  std::vector<std::vector<double>> cheap_log;
  mutable std::map<std::pair<std::size_t, bool>, int> calls;  // (proposal, cheap) -> count
  double operator()(std::size_t i, BeamRef ref, bool cheap) const {
    ++calls[{i, cheap}];
    return std::exp((cheap ? cheap_log : full_log)[i][ref.beam]);
  }
};

TEST(CullProposalsTest, AllCulledButOneKeepsTheBestAndStopsScoringTheOthers) {
  // Three beams, one per pass; proposal 1 is far ahead after the first beam.
  TableScore score;
  score.full_log = {{-20.0, 0.0, 0.0}, {-1.0, -1.0, -1.0}, {-30.0, 0.0, 0.0}};
  const CullingPlan plan = CullingPlan::Interleaved(3, 3, /*cheap_first=*/false);
  std::vector<double> w;
  const CullingStats stats = CullProposals(3, plan, 13.0, score, Serial(), w);
  EXPECT_EQ(stats.after_full, 1u);
  EXPECT_EQ(stats.after_cheap, 3u);  // no cheap prepass
  EXPECT_EQ(w[0], kCulled);
  EXPECT_EQ(w[2], kCulled);
  EXPECT_DOUBLE_EQ(w[1], -3.0);
  // A culled proposal is not scored again after its pass.
  EXPECT_EQ((score.calls[{0, false}]), 1);
  EXPECT_EQ((score.calls[{1, false}]), 3);
}

TEST(CullProposalsTest, TheCheapScoreFiltersButDoesNotEnterTheWeight) {
  TableScore score;
  // Cheap scores would rank 0 above 1; only the cheap prepass sees them. Proposal 2 fails the
  // cheap prepass and is never scored in full.
  score.cheap_log = {{0.0, 0.0}, {-5.0, -5.0}, {-20.0, -20.0}};
  score.full_log = {{-4.0, -4.0}, {-1.0, -1.0}, {0.0, 0.0}};
  const CullingPlan plan = CullingPlan::Interleaved(2, 2, /*cheap_first=*/true);
  std::vector<double> w;
  const CullingStats stats = CullProposals(3, plan, 13.0, score, Serial(), w);
  EXPECT_EQ(stats.after_cheap, 2u);
  EXPECT_EQ(stats.after_full, 2u);
  EXPECT_DOUBLE_EQ(w[0], -8.0);  // the full scores alone
  EXPECT_DOUBLE_EQ(w[1], -2.0);
  EXPECT_EQ(w[2], kCulled);
  EXPECT_EQ((score.calls[{2, false}]), 0);
}

// A score table in which NaN marks a beam with no evidence.
struct NoEvidenceTable {
  std::vector<std::vector<double>> log_scores;
  double operator()(std::size_t i, BeamRef ref, bool) const {
    const double v = log_scores[i][ref.scan * 4 + ref.beam];
    return std::isnan(v) ? kNoEvidence : std::exp(v);
  }
};

TEST(CullProposalsTest, ABeamWithNoEvidenceTakesTheMeanOfItsScansScoredBeams) {
  const double kNone = std::nan("");
  NoEvidenceTable score;
  // Two scans of four beams (one pass each). Proposal 0: scan 0 fully scored; scan 1 has two
  // beams without evidence. Proposal 1: scan 0 has none scored, scan 1 one scored.
  score.log_scores = {{-1.0, -2.0, -3.0, -2.0, -1.0, kNone, -3.0, kNone},
                      {kNone, kNone, kNone, kNone, kNone, -0.5, kNone, kNone}};
  const CullingPlan plan = CullingPlan::PerScan({4, 4});
  std::vector<double> w;
  CullProposals(2, plan, 100.0, score, Serial(), w, /*impute_no_evidence=*/true);
  EXPECT_DOUBLE_EQ(w[0], -8.0 + (-4.0 - 2.0 * 2.0));  // scan 1: mean -2 for the two missing
  EXPECT_DOUBLE_EQ(w[1], 0.0 + (-0.5 - 3.0 * 0.5));   // scan 0 adds nothing; scan 1 mean -0.5
  // So a proposal whose beams fall on unseen ground is neither favoured nor penalised for it:
  // the same fit over fewer scored beams gives the same weight.
  score.log_scores = {{-1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0},
                      {-1.0, kNone, kNone, kNone, -1.0, -1.0, kNone, -1.0}};
  CullProposals(2, plan, 100.0, score, Serial(), w, true);
  EXPECT_DOUBLE_EQ(w[0], w[1]);
}

TEST(CullProposalsTest, TheMeanForABeamWithNoEvidenceIsOverReadingsOnly) {
  const double kNone = std::nan("");
  NoEvidenceTable score;
  // One scan; beam 3 has no reading (a no-return beam scoring about 1 through free ground).
  score.log_scores = {{-2.0, -1.0, kNone, -0.01}};
  const auto has_reading = [](BeamRef ref) { return ref.beam != 3; };
  std::vector<double> w;
  CullProposals(1, CullingPlan::PerScan({4}), 100.0, score, Serial(), w, true, has_reading);
  EXPECT_DOUBLE_EQ(w[0], -3.01 + -1.5);  // the mean of the two readings, not of all three
}

TEST(CullProposalsTest, TiesAtTheBestAllSurvive) {
  TableScore score;
  score.full_log = {{-2.0}, {-2.0}, {-2.0}};
  std::vector<double> w;
  const CullingStats stats =
      CullProposals(3, CullingPlan::Interleaved(1, 9, false), 0.0, score, Serial(), w);
  EXPECT_EQ(stats.after_full, 3u);
}

TEST(CullingPlanTest, InterleavedSubsetsCoverEveryBeamOnceInOrder) {
  const CullingPlan plan = CullingPlan::Interleaved(20, 9, true);
  EXPECT_TRUE(plan.cheap_first);
  ASSERT_EQ(plan.passes.size(), 9u);
  std::vector<int> seen(20, 0);
  for (std::size_t p = 0; p < plan.passes.size(); ++p) {
    for (std::size_t k = 0; k < plan.passes[p].size(); ++k) {
      EXPECT_EQ(plan.passes[p][k].scan, 0u);
      EXPECT_EQ(plan.passes[p][k].beam, p + 9 * k);  // beam j is in subset j mod 9
      ++seen[plan.passes[p][k].beam];
    }
  }
  for (int s : seen) EXPECT_EQ(s, 1);
  // Fewer beams than subsets: no empty passes.
  EXPECT_EQ(CullingPlan::Interleaved(3, 9, false).passes.size(), 3u);
  EXPECT_TRUE(CullingPlan::Interleaved(0, 9, false).passes.empty());
}

TEST(CullingPlanTest, PerScanHasOnePassPerScan) {
  const CullingPlan plan = CullingPlan::PerScan({2, 0, 3});
  EXPECT_FALSE(plan.cheap_first);
  ASSERT_EQ(plan.passes.size(), 3u);
  EXPECT_EQ(plan.passes[0].size(), 2u);
  EXPECT_TRUE(plan.passes[1].empty());
  ASSERT_EQ(plan.passes[2].size(), 3u);
  EXPECT_EQ(plan.passes[2][1].scan, 2u);
  EXPECT_EQ(plan.passes[2][1].beam, 1u);
}

}  // namespace
}  // namespace dpslam
