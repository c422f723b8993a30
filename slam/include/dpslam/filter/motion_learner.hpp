#pragma once
// Online learning of the motion model (DESIGN.md section 5, "Motion model"; issue 11): a robot
// nobody fitted starts from an unbiased model and learns its means and deviations from the log.
//
// An EM step every `learn.every` processed scans: the E step is the filter's own (the best
// particle's lineage is the path most consistent with the scans under the current model); the M
// step pairs the motion that lineage chose between consecutive processed scans, over the last
// `learn.window` steps, with the odometry increments of those steps and fits them with
// FitMotionModel (the fit `dpslam fit-motion` makes against ground truth). The fit is blended
// with the model before the update: for the means, the model enters the least squares as
// `learn.prior_weight` pseudo-steps (half a gate of pure travel, half a gate of pure turn, each
// moved exactly as the model predicts); the deviations are averaged with weights prior_weight
// and the window's steps. A term in the odometry turn is updated only when the window turned
// (its running odometry turn spans learn.min_turn_rad), a term in the travel only when it
// travelled learn.min_travel_m: straight steps carry turn noise only, and a fit against noise
// pulls a term toward 0, so a window without turns leaves the turn terms where they were. Then
// every mean is bounded to within learn.max_mean_change of the starting model's (per metre of
// travel or per radian of turn, whichever the term maps), and every deviation is kept between
// learn.min_sigma_share (the floors; learn.min_rate_share the deviations that grow with travel
// and turn) and learn.max_sigma_factor times the starting model's, so that the model can
// neither collapse nor run away. The outlier mixture is not learned.
//
// Which model a run starts from (MotionModelOptions::prior): the Duke ATRV Jr's for DP-SLAM
// native logs (the robot those logs come from) and unbiased for every other log, unless the
// configuration gives the numbers. Learning (learn.enabled auto) is on when the start is the
// unbiased model: a given or Duke model is a fitted model already.
//
// Deterministic: the learner reads the best lineage's path only, which is the same for any
// thread count (FilterEngine's contract).

#include <array>
#include <cstddef>
#include <deque>
#include <string>
#include <vector>

#include "dpslam/filter/motion_fit.hpp"
#include "dpslam/filter/motion_model.hpp"
#include "dpslam/filter/slam_options.hpp"
#include "dpslam/pose.hpp"
#include "dpslam/sensor_data.hpp"

namespace dpslam {

// The model a run starts from, and why.
struct ResolvedMotionModel {
  MotionModelOptions model;
  std::string source;  // "duke (DP-SLAM native log)", "unbiased", "duke", "given"
  bool learn = false;
};
// MotionModelOptions::prior and learn.enabled resolved for a log whose first scan is of `kind`.
ResolvedMotionModel ResolveMotionModel(const MotionModelOptions& options, LaserMessageKind kind);

// The model's deviations and floors (the nine numbers the learner floors and caps).
const std::array<double MotionModelOptions::*, 9>& MotionModelDeviations();

// The limits of the learner's update (the header comment), on a fit to `pairs`: `means` and
// `deviations` fitted, `before` the model they update, `start` the model the run started from.
// A term whose regressor the pairs hardly moved keeps `before`'s value; each mean is kept within
// learn.max_mean_change of `start`'s. With kFloorsAndCeiling each deviation is the average of
// `before`'s (weight before_weight) and the fit's (weight: the pairs), kept between
// learn.min_sigma_share (min_rate_share) and learn.max_sigma_factor times `start`'s (the online
// learner); with kNone it is the fit's (the refit of a whole pass, tools/cli/map_job.hpp).
enum class DeviationLimits { kFloorsAndCeiling, kNone };
MotionModelOptions LimitedLikeTheLearner(const MotionModelOptions& means,
                                         const MotionModelOptions& deviations,
                                         const MotionModelOptions& before,
                                         const MotionModelOptions& start,
                                         const std::vector<MotionPair>& pairs,
                                         const MotionLearnOptions& learn, double cells_per_m,
                                         double before_weight, DeviationLimits limits);

// One update of the learned model.
struct MotionModelUpdate {
  std::size_t step = 0;   // processed scans (steps of the scan level) before the update
  std::size_t pairs = 0;  // steps of the best lineage fitted
  MotionModelOptions model;
};

class MotionLearner {
 public:
  // `options` are the run's; the start model is ResolveMotionModel(options.motion, kind).
  MotionLearner(const SlamOptions& options, LaserMessageKind first_scan_kind);

  // The model the next step uses.
  const MotionModelOptions& model() const { return model_; }
  const ResolvedMotionModel& start() const { return start_; }
  const std::vector<MotionModelUpdate>& updates() const { return updates_; }

  // A step of the current scan-level engine was taken over this odometry increment.
  void AddStep(const OdometryIncrement& odometry);
  // True when learning and `every` steps were added since the last update.
  bool Due() const;
  // The M step (see the header comment). `best_path` is the current engine's best lineage, its
  // last pose the step added last; the poses before cover at least the steps added since the
  // engine started (or since Settle).
  void Learn(const std::vector<Pose2>& best_path);
  // The current engine ends (a segment of the hierarchical filter) with this best lineage: its
  // chosen motions stay in the window for the updates to come, under the next engine.
  void Settle(const std::vector<Pose2>& best_path);

 private:
  // The current engine's steps paired with the motions `best_path` chose.
  std::vector<MotionPair> OpenPairs(const std::vector<Pose2>& best_path) const;
  void TrimSettled();

  MotionLearnOptions learn_;
  double cells_per_m_ = 35.0;
  double typical_distance_cells_ = 1.75;  // the pseudo-steps of the prior (a gate's worth)
  double typical_turn_rad_ = 0.03;
  ResolvedMotionModel start_;
  MotionModelOptions model_;
  std::deque<MotionPair> settled_;      // motions of engines that ended, oldest first
  std::deque<OdometryIncrement> open_;  // the current engine's last (up to window) steps
  std::size_t steps_ = 0;
  std::size_t steps_since_update_ = 0;
  std::vector<MotionModelUpdate> updates_;
};

}  // namespace dpslam
