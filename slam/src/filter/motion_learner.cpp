#include "dpslam/filter/motion_learner.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace dpslam {
namespace {

// A mean term and the unit of its bound: distance to distance and turn to turn are bounded as
// they are, turn to distance in metres per radian, distance to turn in radians per metre.
enum class TermUnit { kRatio, kCellsPerRad, kRadPerCell };
// What a term multiplies: the odometry travel d, the odometry turn t, or nothing (a floor).
enum class Regressor { kTravel, kTurn, kNone };
struct MeanTerm {
  double MotionModelOptions::*member;
  TermUnit unit;
  Regressor regressor;
};
constexpr std::array<MeanTerm, 6> kMeanTerms{{
    {&MotionModelOptions::mean_c_d, TermUnit::kRatio, Regressor::kTravel},
    {&MotionModelOptions::mean_c_t, TermUnit::kCellsPerRad, Regressor::kTurn},
    {&MotionModelOptions::mean_d_d, TermUnit::kRatio, Regressor::kTravel},
    {&MotionModelOptions::mean_d_t, TermUnit::kCellsPerRad, Regressor::kTurn},
    {&MotionModelOptions::mean_t_d, TermUnit::kRadPerCell, Regressor::kTravel},
    {&MotionModelOptions::mean_t_t, TermUnit::kRatio, Regressor::kTurn},
}};
// The regressor of each of MotionModelDeviations(), in its order.
constexpr std::array<Regressor, 9> kDeviationRegressors{
    Regressor::kTravel, Regressor::kTurn, Regressor::kTravel, Regressor::kTurn, Regressor::kTravel,
    Regressor::kTurn,   Regressor::kNone, Regressor::kNone,   Regressor::kNone};

// The span (max - min) of the running sum of `value` over the pairs' odometry, from 0.
template <class Value>
double RunningSpan(const std::vector<MotionPair>& pairs, Value value) {
  double sum = 0.0, low = 0.0, high = 0.0;
  for (const MotionPair& p : pairs) {
    sum += value(p.odometry);
    low = std::min(low, sum);
    high = std::max(high, sum);
  }
  return high - low;
}

// The motion `model` predicts for `odometry`, as a pair with no residual.
MotionPair Predicted(const MotionModelOptions& model, const OdometryIncrement& odometry) {
  return {odometry, ComputeMotionDistribution(model, odometry).mean};
}

}  // namespace

MotionModelOptions LimitedLikeTheLearner(const MotionModelOptions& means,
                                         const MotionModelOptions& deviations,
                                         const MotionModelOptions& before,
                                         const MotionModelOptions& start,
                                         const std::vector<MotionPair>& pairs,
                                         const MotionLearnOptions& learn, double cells_per_m,
                                         double before_weight, DeviationLimits limits) {
  // Excitation (MotionLearnOptions::min_turn_rad, min_travel_m): a term whose regressor the
  // pairs hardly moved keeps its value.
  const double turn_span =
      RunningSpan(pairs, [](const OdometryIncrement& o) { return o.turn_rad; });
  const double travel_span_m =
      RunningSpan(pairs, [](const OdometryIncrement& o) { return o.distance_cells; }) /
      cells_per_m;
  auto excited = [&](Regressor r) {
    if (r == Regressor::kTurn) return turn_span >= learn.min_turn_rad;
    if (r == Regressor::kTravel) return travel_span_m >= learn.min_travel_m;
    return true;
  };

  MotionModelOptions next = before;
  for (const MeanTerm& term : kMeanTerms) {
    if (!excited(term.regressor)) continue;
    double bound = learn.max_mean_change;
    if (term.unit == TermUnit::kCellsPerRad) bound *= cells_per_m;
    if (term.unit == TermUnit::kRadPerCell) bound /= cells_per_m;
    const double centre = start.*term.member;
    next.*term.member = std::clamp(means.*term.member, centre - bound, centre + bound);
  }
  for (std::size_t k = 0; k < MotionModelDeviations().size(); ++k) {
    if (!excited(kDeviationRegressors[k])) continue;
    double MotionModelOptions::*sigma = MotionModelDeviations()[k];
    if (limits == DeviationLimits::kNone) {
      next.*sigma = deviations.*sigma;
      continue;
    }
    const double n = static_cast<double>(pairs.size());
    const double blended =
        (before_weight * (before.*sigma) + n * (deviations.*sigma)) / (before_weight + n);
    const double share = kDeviationRegressors[k] == Regressor::kNone ? learn.min_sigma_share
                                                                       : learn.min_rate_share;
    const double floor = share * (start.*sigma);
    const double ceiling = start.*sigma > 0.0 ? learn.max_sigma_factor * (start.*sigma) : blended;
    next.*sigma = std::clamp(blended, floor, std::max(floor, ceiling));
  }
  return next;
}

const std::array<double MotionModelOptions::*, 9>& MotionModelDeviations() {
  static constexpr std::array<double MotionModelOptions::*, 9> kDeviations{
      &MotionModelOptions::sigma_c_d,         &MotionModelOptions::sigma_c_t,
      &MotionModelOptions::sigma_d_d,         &MotionModelOptions::sigma_d_t,
      &MotionModelOptions::sigma_t_d,         &MotionModelOptions::sigma_t_t,
      &MotionModelOptions::min_sigma_c_cells, &MotionModelOptions::min_sigma_d_cells,
      &MotionModelOptions::min_sigma_t_rad,
  };
  return kDeviations;
}

ResolvedMotionModel ResolveMotionModel(const MotionModelOptions& options, LaserMessageKind kind) {
  ResolvedMotionModel resolved;
  resolved.model = options;
  switch (options.prior) {
    case MotionPrior::kByLogFormat:
      if (kind == LaserMessageKind::kNative) {
        resolved.model.SetNumbers(DukeMotionModel());
        resolved.source = "duke (DP-SLAM native log)";
      } else {
        resolved.model.SetNumbers(MotionModelOptions{});
        resolved.source = "unbiased";
      }
      break;
    case MotionPrior::kDuke:
      resolved.model.SetNumbers(DukeMotionModel());
      resolved.source = "duke";
      break;
    case MotionPrior::kUnbiased:
      resolved.model.SetNumbers(MotionModelOptions{});
      resolved.source = "unbiased";
      break;
    case MotionPrior::kGiven:
      resolved.source = "given";
      break;
  }
  switch (options.learn.enabled) {
    case LearnMode::kAuto:
      resolved.learn = resolved.source == "unbiased";
      break;
    case LearnMode::kOn:
      resolved.learn = true;
      break;
    case LearnMode::kOff:
      resolved.learn = false;
      break;
  }
  return resolved;
}

MotionLearner::MotionLearner(const SlamOptions& options, LaserMessageKind first_scan_kind)
    : learn_(options.motion.learn),
      cells_per_m_(options.laser.cells_per_m),
      typical_distance_cells_(std::max(options.filter.gate_distance_m, 0.05) *
                              options.laser.cells_per_m),
      typical_turn_rad_(std::max(options.filter.gate_angle_rad, 0.03)),
      start_(ResolveMotionModel(options.motion, first_scan_kind)),
      model_(start_.model) {}

void MotionLearner::AddStep(const OdometryIncrement& odometry) {
  open_.push_back(odometry);
  if (open_.size() > learn_.window) open_.pop_front();
  ++steps_;
  ++steps_since_update_;
}

bool MotionLearner::Due() const { return start_.learn && steps_since_update_ >= learn_.every; }

std::vector<MotionPair> MotionLearner::OpenPairs(const std::vector<Pose2>& best_path) const {
  std::vector<MotionPair> pairs;
  const std::size_t n = std::min(open_.size(), best_path.empty() ? 0 : best_path.size() - 1);
  const std::size_t first = best_path.size() - 1 - n;
  for (std::size_t i = 0; i < n; ++i) {
    pairs.push_back({open_[open_.size() - n + i],
                     MotionBetween(best_path[first + i], best_path[first + i + 1], cells_per_m_)});
  }
  return pairs;
}

void MotionLearner::TrimSettled() {
  while (settled_.size() > learn_.window) settled_.pop_front();
}

void MotionLearner::Settle(const std::vector<Pose2>& best_path) {
  for (const MotionPair& p : OpenPairs(best_path)) settled_.push_back(p);
  open_.clear();
  TrimSettled();
}

void MotionLearner::Learn(const std::vector<Pose2>& best_path) {
  steps_since_update_ = 0;
  std::vector<MotionPair> pairs(settled_.begin(), settled_.end());
  for (const MotionPair& p : OpenPairs(best_path)) pairs.push_back(p);
  if (pairs.size() > learn_.window) {
    pairs.erase(pairs.begin(), pairs.end() - static_cast<std::ptrdiff_t>(learn_.window));
  }
  if (pairs.size() < 3) return;
  const double w = learn_.prior_weight;

  // Means: the window plus the current model as pseudo-steps (a ridge toward it).
  std::vector<MotionPair> with_prior = pairs;
  const auto pseudo = static_cast<std::size_t>(std::lround(0.5 * w));
  for (std::size_t i = 0; i < pseudo; ++i) {
    with_prior.push_back(Predicted(model_, {typical_distance_cells_, 0.0}));
    with_prior.push_back(Predicted(model_, {0.0, typical_turn_rad_}));
  }
  MotionFitOptions fit_options;
  fit_options.sigma_scale = learn_.inflate;
  const MotionModelOptions means = FitMotionModel(with_prior, fit_options).model;
  // Deviations: the window's own residuals, averaged with the current model's.
  const MotionModelOptions deviations = FitMotionModel(pairs, fit_options).model;

  model_ = LimitedLikeTheLearner(means, deviations, model_, start_.model, pairs, learn_,
                                 cells_per_m_, w, DeviationLimits::kFloorsAndCeiling);
  updates_.push_back({steps_, pairs.size(), model_});
}

}  // namespace dpslam
