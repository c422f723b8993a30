#pragma once
// Scan-to-scan matching for the scan-matched proposals (MotionModelOptions::scan_match_share,
// issue 11 item 5): the motion between the last processed scan and this one as the scans see
// it, whatever the odometry says. The filter draws a share of its proposals around this motion
// and the rest from the motion model around the odometry; the map likelihood then decides
// between them, so a wedged robot whose wheels keep turning (the odometry runs on, the scans
// stand still) keeps proposals near the truth, and a wrong match (a corrupted scan, a corridor
// whose end the laser cannot see) only wastes its share of proposals.
//
// The match is a correlative search (Olson, "Real-time correlative scan matching", 2009) over
// a window around the odometry's motion: the reference scan's surface (its returns, joined
// where neighbours are close) is spread into a likelihood field (a Gaussian of the distance to
// it, floored at 3 sigma), the current scan's returns are scored in it at every candidate pose
// of a coarse grid, then of two finer grids around the best. Where the scans do not fix the
// motion the odometry's stays: the match is fused with the odometry by the curvature of its
// score (along a featureless corridor it keeps the odometry's travel).

#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include "dpslam/filter/parallel.hpp"
#include "dpslam/filter/penetration_model.hpp"
#include "dpslam/pose.hpp"

namespace dpslam {

// The returns of a scan (no-return beams left out) in the robot frame, metres.
std::vector<Point2> ReturnPoints(const std::vector<Beam>& beams, const Pose2& robot_T_laser,
                                 double cells_per_m);

// The reference scan's likelihood field: log-likelihood of a point, -d^2 / (2 sigma^2) for the
// distance d to the reference surface, at least -4.5 (d >= 3 sigma, or outside the field). The
// surface is the returns, in beam order, joined where two neighbours are at most kMaxGap_m plus
// kMaxGapPerRange x range apart (a wall seen at a grazing angle 7 m away has its returns half
// a metre apart).
class LikelihoodField {
 public:
  static constexpr double kResolution_m = 0.02;
  static constexpr double kSigma_m = 0.05;
  static constexpr double kFloor = -4.5;
  static constexpr double kMaxGap_m = 0.3;
  static constexpr double kMaxGapPerRange = 0.1;  // ... plus this x the return's range
  // Returns farther than this from the robot are left out (of the field, and of the match):
  // it bounds the field at 2000 x 2000 cells whatever the laser's range.
  static constexpr double kMaxReach_m = 20.0;

  // `reference`: the returns in beam order (ReturnPoints).
  explicit LikelihoodField(const std::vector<Point2>& reference);
  double LogLikelihood(double x_m, double y_m) const {
    const std::ptrdiff_t row = RowStart(y_m);
    return row < 0 ? kFloor : AtRow(row, x_m);
  }
  // LogLikelihood split in two for points that share a y (the search's inner loop): the start
  // of y's row in the field, -1 outside it; then the value at x in that row. The same cells,
  // so the same values, as LogLikelihood.
  std::ptrdiff_t RowStart(double y_m) const {
    const double fy = FloorCells(y_m - origin_y_);
    if (!(fy >= 0.0 && fy < height_)) return -1;
    return static_cast<std::ptrdiff_t>(fy) * width_;
  }
  double AtRow(std::ptrdiff_t row_start, double x_m) const {
    const double fx = FloorCells(x_m - origin_x_);
    if (!(fx >= 0.0 && fx < width_)) return kFloor;
    return cells_[static_cast<std::size_t>(row_start) + static_cast<std::size_t>(fx)];
  }

 private:
  // floor(offset_m / kResolution_m), exactly, without the division where it can: the product
  // with the reciprocal is within a few units in the last place of the quotient (1e-12 cells
  // for any field up to 2000 cells wide), so the two have the same floor unless the product
  // lies within 1e-9 of a whole number, where the division decides. NaN stays NaN.
  static double FloorCells(double offset_m) {
    const double q = offset_m * kCellsPerM;
    const double f = std::floor(q);
    const double frac = q - f;
    if (frac > 1e-9 && frac < 1.0 - 1e-9) return f;
    return std::floor(offset_m / kResolution_m);
  }
  static constexpr double kCellsPerM = 1.0 / kResolution_m;

  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  int width_ = 0;
  int height_ = 0;
  std::vector<float> cells_;  // row-major, width_ x height_
};

struct ScanMatch {
  Pose2 reference_T_current;         // the current robot pose in the reference robot frame
  double mean_log_likelihood = 0.0;  // per current return, at the match
};

// The search window and the prior around the odometry's motion `guess` (reference_T_current by
// the odometry): the window grows with the guess's travel and turn, so large steps between
// scans (published corrected logs keep one scan a metre) are searched as far as they reach.
// Only the current returns nearer than the laser's max_range_m less the window's travel and
// 0.5 m are scored: a return farther out may lie where the reference scan could not see (beyond
// its range along a corridor), and scoring it would favour less motion than there was.
// The best pose of the search is fused with `guess` by the curvature of its score (where the
// scans do not fix the motion the odometry's stays). Returns nullopt when fewer than
// kMinScanMatchReturns returns are scored, when the best match leaves them on average farther
// than 2 sigma from the reference (mean log-likelihood < -2), or when fewer than a quarter of
// them fit clearly better at the match than at `guess` although the two differ (by 3 cm or
// 0.01 rad): a move away from the odometry on the word of a few returns (a walking person).
// The search runs on `executor`'s threads when one is given; the result is the same.
std::optional<ScanMatch> MatchScans(const LikelihoodField& reference,
                                    const std::vector<Point2>& current, const Pose2& guess,
                                    double max_range_m,
                                    const ParallelExecutor* executor = nullptr);

inline constexpr std::size_t kMinScanMatchReturns = 20;

// The scan-level filter's memory for the scan-matched proposals: the last processed scan's
// returns, and the match of each new scan against them.
class ScanMatchTracker {
 public:
  // The motion from the last processed scan to this one (robot frames) as the scans see it:
  // the scan's beams and mounting, and the odometry's `odometry_motion` between the two;
  // nullopt for the first scan and when the match fails (MatchScans, with the laser's
  // max_range_m, searching on `executor` if given). This scan becomes the reference for the
  // next call.
  std::optional<Pose2> Track(const std::vector<Beam>& beams, const Pose2& robot_T_laser,
                             const LaserModelOptions& laser, const Pose2& odometry_motion,
                             const ParallelExecutor* executor = nullptr);

 private:
  std::optional<LikelihoodField> reference_;
  std::size_t reference_returns_ = 0;
};

}  // namespace dpslam
