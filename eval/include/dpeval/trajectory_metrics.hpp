#pragma once
// Trajectory metrics against ground truth (DESIGN.md section 6): absolute trajectory error, the
// relations metric of Kümmerle et al. 2009, loop-closure error and drift.
//
// Matching (used by every metric here): each truth pose is paired with the estimate at the same
// timestamp. An estimate pose within `tolerance_s` (1e-6 s) of the truth time is used as it is;
// otherwise, when the truth time lies inside the estimate's time range, the estimate is
// interpolated linearly between its two neighbours (position linearly, heading along the
// shorter arc, the planar analogue of SLERP). Truth poses outside the estimate's time range are
// skipped and counted. The filter writes one pose per scan with the scan's timestamp and the
// simulator one truth pose per scan, so exact matches are the normal case.

#include <cstddef>
#include <optional>
#include <vector>

#include "dpslam/pose.hpp"
#include "dpslam/io/trajectory_io.hpp"

namespace dpeval {

using dpslam::Point2;
using dpslam::Pose2;
using dpslam::Relation;
using dpslam::StampedPose;
using dpslam::Trajectory;

inline constexpr double kDefaultMatchTolerance_s = 1e-6;

// The pose of `trajectory` (sorted by time) at `timestamp_s`: an exact sample within
// `tolerance_s`, else the interpolation of its neighbours; nullopt outside its time range.
std::optional<Pose2> PoseAt(const Trajectory& trajectory, double timestamp_s,
                            double tolerance_s = kDefaultMatchTolerance_s);

// One truth pose and the estimate at the same time.
struct MatchedPose {
  double timestamp_s = 0.0;
  Pose2 estimate;
  Pose2 truth;
};

struct Matching {
  std::vector<MatchedPose> pairs;  // in truth order
  std::size_t exact = 0;           // pairs matched within the tolerance
  std::size_t interpolated = 0;    // pairs whose estimate was interpolated
  std::size_t unmatched = 0;       // truth poses outside the estimate's time range
};

// Pairs every truth pose with the estimate at its timestamp (see the file comment).
Matching MatchByTimestamp(const Trajectory& estimate, const Trajectory& truth,
                          double tolerance_s = kDefaultMatchTolerance_s);

// The rigid motion truth_T_estimate minimising sum |truth_i - T * estimate_i|^2 over the
// matched positions (closed-form least squares in 2D without scale, Umeyama/Horn). Identity
// for no pairs; a pure translation for one pair.
Pose2 AlignSE2(const Matching& matching);

struct AteResult {
  std::size_t count = 0;              // matched poses used
  std::optional<double> rmse_m;       // raw: the map frame is the world frame in simulation
  std::optional<double> max_m;
  std::optional<double> mean_m;
  std::optional<double> heading_rmse_deg;  // raw heading error, wrapped
  std::optional<double> aligned_rmse_m;    // after applying `alignment` to the estimate
  std::optional<double> aligned_max_m;
  Pose2 alignment;                    // truth_T_estimate from AlignSE2
};

// ATE (DESIGN.md section 6): RMSE, mean and maximum of position error at matched timestamps,
// raw and after the least-squares SE(2) alignment. Empty optionals when nothing matched.
AteResult ComputeAte(const Matching& matching);

// The error of one matched pose, for plots of error over time.
struct PoseErrorSample {
  double timestamp_s = 0.0;
  double position_error_m = 0.0;   // |estimate - truth| position
  double heading_error_rad = 0.0;  // wrapped estimate.theta - truth.theta
};

// The raw (unaligned) position and heading error of every matched pose, in time order.
std::vector<PoseErrorSample> ErrorsOverTime(const Matching& matching);

struct RelationsResult {
  std::size_t count = 0;    // relations scored
  std::size_t skipped = 0;  // relations with t1 or t2 outside the estimate's time range
  std::optional<double> trans_mean_m;
  std::optional<double> trans_std_m;
  std::optional<double> rot_mean_deg;
  std::optional<double> rot_std_deg;
};

// The relations metric of Kümmerle et al. 2009: for each relation, the error transform
// inv(reference) * estimated, with estimated = inv(T(t1)) * T(t2) of the estimate (poses
// interpolated at the relation times). Translational error = norm of the error transform's
// translation (in 2D equal to |t_est - t_ref|, since the rotation preserves length), rotational
// error = |wrapped yaw difference| in degrees. Mean and population standard deviation (1/N).
RelationsResult ComputeRelationsError(const Trajectory& estimate,
                                      const std::vector<Relation>& relations,
                                      double tolerance_s = kDefaultMatchTolerance_s);

struct LoopClosureOptions {
  double revisit_radius_m = 1.0;  // the true path comes back within this distance ...
  double min_travel_m = 10.0;     // ... of a place visited at least this much travel earlier
  double event_spacing_m = 10.0;  // a long pass (retracing an old path) gives one event per this
};

// One true revisit: matched pose `later` comes back near matched pose `earlier`.
struct LoopClosureEvent {
  std::size_t earlier = 0;  // indices into Matching::pairs
  std::size_t later = 0;
  double true_distance_m = 0.0;   // true distance between the two visits
  double trans_error_m = 0.0;     // |translation of inv(true rel) * estimated rel|
  double rot_error_deg = 0.0;     // |wrapped yaw difference| of the relative poses
};

struct LoopClosureResult {
  std::vector<LoopClosureEvent> events;
  std::optional<double> trans_mean_m;
  std::optional<double> trans_max_m;
  std::optional<double> rot_mean_deg;
  std::optional<double> rot_max_deg;
};

// Loop-closure error (DESIGN.md section 6). A matched pose is a revisit candidate when some
// earlier matched pose lies within revisit_radius_m (true positions) and at least min_travel_m
// of true path length earlier; its partner is the nearest such earlier pose. Consecutive
// candidates form one pass, cut into pieces of at most event_spacing_m of travel; each piece
// gives one event, at its candidate closest to its partner (so that driving past an old place
// counts once, and retracing an old route counts once per event_spacing_m). The error compares
// the estimated relative pose of the two visits, inv(est_earlier) * est_later, with the true
// one: translational = |translation of inv(true) * est|, rotational = |wrapped yaw difference|.
LoopClosureResult ComputeLoopClosureError(const Matching& matching,
                                          const LoopClosureOptions& options = {});

struct DriftResult {
  std::size_t count = 0;
  double distance_travelled_m = 0.0;    // along the truth path of the matched poses
  std::optional<double> per_100m;       // metres of position error per 100 m travelled
  std::optional<double> final_error_m;  // position error at the last matched pose
};

// Drift: position error e_i against true distance travelled s_i, slope by least squares
// through the origin (sum s e / sum s^2), times 100. Empty when nothing was travelled.
DriftResult ComputeDrift(const Matching& matching);

}  // namespace dpeval
