#include "dpslam/filter/scan_matcher.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace dpslam {

std::vector<Point2> ReturnPoints(const std::vector<Beam>& beams, const Pose2& robot_T_laser,
                                 double cells_per_m) {
  std::vector<Point2> points;
  points.reserve(beams.size());
  for (const Beam& beam : beams) {
    if (beam.no_return) continue;
    const double r = beam.range_cells / cells_per_m;
    points.push_back(robot_T_laser *
                     Point2{r * std::cos(beam.angle_rad), r * std::sin(beam.angle_rad)});
  }
  return points;
}

LikelihoodField::LikelihoodField(const std::vector<Point2>& all_reference) {
  std::vector<Point2> reference;
  for (const Point2& p : all_reference) {
    if (std::hypot(p.x, p.y) <= kMaxReach_m) reference.push_back(p);
  }
  if (reference.empty()) return;
  const double reach = 3.0 * kSigma_m;
  double min_x = reference[0].x, max_x = min_x, min_y = reference[0].y, max_y = min_y;
  for (const Point2& p : reference) {
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  }
  origin_x_ = min_x - reach - kResolution_m;
  origin_y_ = min_y - reach - kResolution_m;
  width_ = static_cast<int>(std::ceil((max_x - origin_x_ + reach) / kResolution_m)) + 2;
  height_ = static_cast<int>(std::ceil((max_y - origin_y_ + reach) / kResolution_m)) + 2;
  cells_.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_),
                static_cast<float>(kFloor));
  // Each return, and the segment to the next return where the two are close enough to lie on
  // one surface (kMaxGap_m): a 1-degree scan leaves 7 cm between returns on a wall 4 m away,
  // more than the field's sigma, and a field of the returns alone would score the points of
  // the other scan by where its beams happen to fall.
  const double inv_two_var = 1.0 / (2.0 * kSigma_m * kSigma_m);
  auto stamp = [&](const Point2& a, const Point2& b) {
    const double ux = b.x - a.x, uy = b.y - a.y;
    const double length2 = ux * ux + uy * uy;
    const int x0 = std::max(
        0, static_cast<int>(std::floor((std::min(a.x, b.x) - reach - origin_x_) / kResolution_m)));
    const int x1 = std::min(
        width_ - 1,
        static_cast<int>(std::floor((std::max(a.x, b.x) + reach - origin_x_) / kResolution_m)));
    const int y0 = std::max(
        0, static_cast<int>(std::floor((std::min(a.y, b.y) - reach - origin_y_) / kResolution_m)));
    const int y1 = std::min(
        height_ - 1,
        static_cast<int>(std::floor((std::max(a.y, b.y) + reach - origin_y_) / kResolution_m)));
    for (int y = y0; y <= y1; ++y) {
      const double py = origin_y_ + (y + 0.5) * kResolution_m;
      for (int x = x0; x <= x1; ++x) {
        const double px = origin_x_ + (x + 0.5) * kResolution_m;
        double t = length2 > 0.0 ? ((px - a.x) * ux + (py - a.y) * uy) / length2 : 0.0;
        t = std::clamp(t, 0.0, 1.0);
        const double dx = px - (a.x + t * ux), dy = py - (a.y + t * uy);
        const double value = std::max(kFloor, -(dx * dx + dy * dy) * inv_two_var);
        float& cell = cells_[static_cast<std::size_t>(y) * width_ + x];
        cell = std::max(cell, static_cast<float>(value));
      }
    }
  };
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const Point2& a = reference[i];
    const bool joined = i + 1 < reference.size() &&
                        std::hypot(reference[i + 1].x - a.x, reference[i + 1].y - a.y) <=
                            kMaxGap_m + kMaxGapPerRange * std::hypot(a.x, a.y);
    stamp(a, joined ? reference[i + 1] : a);
  }
}

namespace {

struct Candidate {
  Pose2 pose;
  double mean_log_likelihood = -std::numeric_limits<double>::infinity();
  double score = -std::numeric_limits<double>::infinity();
};

// The search grid: centre, half-widths and steps in x, y (metres) and theta (radians).
struct SearchGrid {
  Pose2 centre;
  double half_xy = 0.0;
  double half_theta = 0.0;
  double step_xy = 0.0;
  double step_theta = 0.0;
};

// The prior toward the odometry's motion, in units of the mean log-likelihood per return: weak
// enough that a pose the scans prefer by a few hundredths per return wins, strong enough to
// decide where the scans are flat (along a corridor's walls the field does not change).
constexpr double kPriorWeight = 0.1;

// The best pose of `grid` by mean log-likelihood minus the prior toward `guess`,
// kPriorWeight 0.5 ((dx / prior_xy)^2 + (dy / prior_xy)^2 + (dtheta / prior_theta)^2): the
// first of the best in the order heading, y, x. The headings are searched on `executor`'s
// threads, each for its own best, and the bests compared in heading order, so the result does
// not depend on the thread count.
Candidate Search(const LikelihoodField& field, const std::vector<Point2>& current,
                 const SearchGrid& grid, const Pose2& guess, double prior_xy, double prior_theta,
                 const ParallelExecutor* executor) {
  const int nxy = static_cast<int>(std::round(grid.half_xy / grid.step_xy));
  const int nth = static_cast<int>(std::round(grid.half_theta / grid.step_theta));
  const double inv_points = 1.0 / static_cast<double>(current.size());
  auto search_heading = [&](int k) {
    const double theta = grid.centre.theta + k * grid.step_theta;
    const double c = std::cos(theta);
    const double s = std::sin(theta);
    std::vector<Point2> rotated(current.size());
    for (std::size_t i = 0; i < current.size(); ++i) {
      rotated[i] = {c * current[i].x - s * current[i].y, s * current[i].x + c * current[i].y};
    }
    std::vector<std::ptrdiff_t> rows(current.size());  // each point's row at this y
    const double dtheta = AngleDifference(theta, guess.theta) / prior_theta;
    Candidate best;
    for (int iy = -nxy; iy <= nxy; ++iy) {
      const double y = grid.centre.y + iy * grid.step_xy;
      for (std::size_t i = 0; i < rotated.size(); ++i) rows[i] = field.RowStart(y + rotated[i].y);
      for (int ix = -nxy; ix <= nxy; ++ix) {
        const double x = grid.centre.x + ix * grid.step_xy;
        double sum = 0.0;
        for (std::size_t i = 0; i < rotated.size(); ++i) {
          sum += rows[i] < 0 ? LikelihoodField::kFloor : field.AtRow(rows[i], x + rotated[i].x);
        }
        const double mean = sum * inv_points;
        const double dx = (x - guess.x) / prior_xy;
        const double dy = (y - guess.y) / prior_xy;
        const double score = mean - kPriorWeight * 0.5 * (dx * dx + dy * dy + dtheta * dtheta);
        if (score > best.score) best = {{x, y, WrapAngle(theta)}, mean, score};
      }
    }
    return best;
  };
  const auto headings = static_cast<std::size_t>(2 * nth + 1);
  std::vector<Candidate> by_heading(headings);
  auto body = [&](std::size_t h) { by_heading[h] = search_heading(static_cast<int>(h) - nth); };
  if (executor != nullptr) {
    executor->For(headings, body);
  } else {
    for (std::size_t h = 0; h < headings; ++h) body(h);
  }
  Candidate best;
  for (const Candidate& candidate : by_heading) {
    if (candidate.score > best.score) best = candidate;
  }
  return best;
}

// The mean log-likelihood of `current` at `pose`.
double MeanLogLikelihood(const LikelihoodField& field, const std::vector<Point2>& current,
                         const Pose2& pose) {
  double sum = 0.0;
  for (const Point2& p : current) {
    const Point2 q = pose * p;
    sum += field.LogLikelihood(q.x, q.y);
  }
  return sum / static_cast<double>(current.size());
}

// Information that one return's match carries, per unit of the mean log-likelihood's
// curvature: the returns of one scan are not independent (neighbours see the same surface), so
// a scan counts kReturnsPerIndependent returns as one.
constexpr double kReturnsPerIndependent = 10.0;
// What the fusion trusts the odometry to: wide in translation, since the match is there for the
// steps where the odometry lies (a wheel spinning against an obstacle runs on by 0.1 m a scan);
// tighter in heading, which both wheels spinning alike do not corrupt.
constexpr double kOdometrySigma_m = 0.25;
constexpr double kOdometrySigma_rad = 0.05;

// The motion where the scans fix it, the odometry's `guess` where they do not: the Gaussian
// fusion of the two, the match's information being the curvature (Hessian by central
// differences) of minus the mean log-likelihood at `match`, times the independent returns.
// Along a corridor whose walls are straight and whose ends the laser cannot see the curvature
// is ~0 and the odometry's travel stays; across it, and wherever the scans see corners, the
// scans win.
Pose2 FuseWithOdometry(const LikelihoodField& field, const std::vector<Point2>& current,
                       const Pose2& match, const Pose2& guess) {
  const Eigen::Vector3d step(0.03, 0.03, 0.01);
  auto f = [&](const Eigen::Vector3d& d) {
    return -MeanLogLikelihood(field, current,
                              {match.x + d.x(), match.y + d.y(), match.theta + d.z()});
  };
  const double f0 = f(Eigen::Vector3d::Zero());
  Eigen::Matrix3d hessian;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d ei = Eigen::Vector3d::Unit(i) * step[i];
    hessian(i, i) = (f(ei) - 2.0 * f0 + f(-ei)) / (step[i] * step[i]);
    for (int j = 0; j < i; ++j) {
      const Eigen::Vector3d ej = Eigen::Vector3d::Unit(j) * step[j];
      hessian(i, j) = hessian(j, i) =
          (f(ei + ej) - f(ei - ej) - f(ej - ei) + f(-ei - ej)) / (4.0 * step[i] * step[j]);
    }
  }
  // Only the curvature that is there: negative eigenvalues (a saddle of the floored field) carry
  // no information.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(hessian);
  const Eigen::Vector3d curvature = eigen.eigenvalues().cwiseMax(0.0);
  const Eigen::Matrix3d match_information =
      eigen.eigenvectors() * curvature.asDiagonal() * eigen.eigenvectors().transpose() *
      (static_cast<double>(current.size()) / kReturnsPerIndependent);
  const Eigen::Matrix3d odometry_information =
      Eigen::Vector3d(1.0 / (kOdometrySigma_m * kOdometrySigma_m),
                      1.0 / (kOdometrySigma_m * kOdometrySigma_m),
                      1.0 / (kOdometrySigma_rad * kOdometrySigma_rad))
          .asDiagonal();
  const Eigen::Vector3d offset(match.x - guess.x, match.y - guess.y,
                               AngleDifference(match.theta, guess.theta));
  const Eigen::Vector3d fused =
      (match_information + odometry_information).ldlt().solve(match_information * offset);
  return {guess.x + fused.x(), guess.y + fused.y(), WrapAngle(guess.theta + fused.z())};
}

// A match that moves the robot away from the odometry must be what much of the scan says, not
// a few returns: a person walking toward the robot down a corridor is the only thing along it
// that changes between two scans, and a match on the person alone would have the robot run to
// meet them. The share of `current`'s returns that fit the reference clearly better at `match`
// than at `guess` (by more than kSupportMargin in log-likelihood) must be at least
// kMinSupportShare, unless the two poses are within 3 cm and a hundredth of a radian (then
// there is nothing to support).
constexpr double kSupportMargin = 0.5;
constexpr double kMinSupportShare = 0.25;
double SupportShare(const LikelihoodField& field, const std::vector<Point2>& current,
                    const Pose2& match, const Pose2& guess) {
  if (std::hypot(match.x - guess.x, match.y - guess.y) < 0.03 &&
      std::fabs(AngleDifference(match.theta, guess.theta)) < 0.01) {
    return 1.0;
  }
  std::size_t better = 0;
  for (const Point2& p : current) {
    const Point2 at_match = match * p;
    const Point2 at_guess = guess * p;
    if (field.LogLikelihood(at_match.x, at_match.y) >
        field.LogLikelihood(at_guess.x, at_guess.y) + kSupportMargin) {
      ++better;
    }
  }
  return static_cast<double>(better) / static_cast<double>(current.size());
}

}  // namespace

std::optional<ScanMatch> MatchScans(const LikelihoodField& reference,
                                    const std::vector<Point2>& all_current, const Pose2& guess,
                                    double max_range_m, const ParallelExecutor* executor) {
  // Window: 0.15 m and 0.1 rad, plus half the odometry's travel and turn (capped), so that a
  // wheel that spun or slipped by half the step is still inside.
  const double travel = std::hypot(guess.x, guess.y);
  const double half_xy = std::min(0.15 + 0.5 * travel, 1.5);
  const double half_theta = std::min(0.10 + 0.5 * std::fabs(guess.theta), 0.8);
  const double reach =
      std::min(max_range_m, LikelihoodField::kMaxReach_m) - (travel + half_xy + 0.5);
  std::vector<Point2> current;
  for (const Point2& p : all_current) {
    if (std::hypot(p.x, p.y) <= reach) current.push_back(p);
  }
  if (current.size() < kMinScanMatchReturns) return std::nullopt;
  // Coarse grid at the field's sigma, then finer ones (a fifth, a 25th of its steps) over one
  // step of the grid before around the best.
  constexpr double kCoarseXy = LikelihoodField::kSigma_m;
  constexpr double kCoarseTheta = 0.01;
  const Candidate coarse =
      Search(reference, current, {guess, half_xy, half_theta, kCoarseXy, kCoarseTheta}, guess,
             half_xy, half_theta, executor);
  const Candidate fine =
      Search(reference, current,
             {coarse.pose, kCoarseXy, kCoarseTheta, kCoarseXy / 5.0, kCoarseTheta / 5.0}, guess,
             half_xy, half_theta, executor);
  const Candidate finest = Search(
      reference, current,
      {fine.pose, kCoarseXy / 5.0, kCoarseTheta / 5.0, kCoarseXy / 25.0, kCoarseTheta / 25.0},
      guess, half_xy, half_theta, executor);
  const Candidate& best =
      finest.score >= fine.score ? finest : (fine.score >= coarse.score ? fine : coarse);
  if (best.mean_log_likelihood < -2.0) return std::nullopt;
  const Pose2 fused = FuseWithOdometry(reference, current, best.pose, guess);
  if (SupportShare(reference, current, fused, guess) < kMinSupportShare) return std::nullopt;
  return ScanMatch{fused, best.mean_log_likelihood};
}

std::optional<Pose2> ScanMatchTracker::Track(const std::vector<Beam>& beams,
                                             const Pose2& robot_T_laser,
                                             const LaserModelOptions& laser,
                                             const Pose2& odometry_motion,
                                             const ParallelExecutor* executor) {
  std::vector<Point2> current = ReturnPoints(beams, robot_T_laser, laser.cells_per_m);
  std::optional<ScanMatch> match;
  if (reference_ && reference_returns_ >= kMinScanMatchReturns) {
    match = MatchScans(*reference_, current, odometry_motion, laser.max_range_m, executor);
  }
  reference_.emplace(current);
  reference_returns_ = current.size();
  if (!match) return std::nullopt;
  return match->reference_T_current;
}

}  // namespace dpslam
