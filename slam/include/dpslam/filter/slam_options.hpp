#pragma once
// Options of the DP-SLAM filter (DESIGN.md section 5). Defaults are the released Duke code's
// (DP-SLAM 0.1.1): 35 cells per metre, sigma 0.13 m, max range 7.95 m, 180 beams, the laser
// 0.40 m ahead of the pivot, 9 culling passes at 13 log units, 10 proposals per particle; the
// one exception, score_at_cell_exit, says why.
//
// Units: options are in metres and radians unless the name says cells. Internally the models
// work in grid cells (DESIGN.md section 5 states the motion model in cells).

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "dpslam/memory_budget.hpp"

namespace dpslam {

// What Validate throws: the option's dotted name ("laser.cells_per_m") and what is wrong;
// what() reads "laser.cells_per_m: ...".
class OptionError : public std::invalid_argument {
 public:
  OptionError(std::string field, const std::string& message)
      : std::invalid_argument(field + ": " + message), field_(std::move(field)), message_(message) {}
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

 private:
  std::string field_;
  std::string message_;
};

// Limits of the options (Validate; in the units of each name):
//   laser: cells_per_m [1, 1000]; sigma_m (0, 10]; max_range_m (0, 200]; prior_stop_distance_m
//   (0, 1e4]; prior_distance_cells (0, 1e4]; trace_past_cells [0, 1000]; error_cutoff_cells
//   (0, 1000]; floor_exponent (0, 1e4]; cheap_before_cells and cheap_after_cells [0, 1000];
//   max_beams and beam_stride [1, 100000]; laser_x_m, laser_y_m [-10, 10]; laser_yaw_rad
//   [-2 pi, 2 pi].
//   motion: means within +-1000; sigmas, min_sigma_*_cells and outlier_sigma_*_cells
//   [0, 1000]; min_sigma_t_rad and outlier_sigma_t_rad [0, 2 pi]; outlier_share [0, 1];
//   scan_match_share [0, 1]; scan_match_sigma_cells [0, 1000]; scan_match_sigma_rad [0, 2 pi];
//   scan_match_gate_sigmas [0, 1000].
//   motion.learn: every [1, 1e6]; window [3, 1e6]; prior_weight [0, 1e9]; inflate (0, 100];
//   max_mean_change [0, 1000]; min_sigma_share (0, 1]; min_rate_share (0, 1]; passes [1, 5];
//   max_sigma_factor [1, 1000];
//   min_turn_rad [0, 1e6]; min_travel_m [0, 1e6].
//   filter: particles [1, 100000]; samples 0 or [particles, 1000000]; culling_passes [1, 1000];
//   cull_threshold (0, 1e6]; threads [0, 1024]; gate_distance_m [0, 100]; gate_angle_rad
//   [0, 2 pi]; recovery_drop [0, 1e9]; recovery_window [1, 1e6]; recovery_factor [1, 100];
//   max_memory_bytes [1 MiB, 1 TiB] (the hierarchical filter's levels share it).
//   hierarchy (filter.mode hierarchical): levels [2, 4]; segment_scans and segments_per_step
//   [2, 100000]; particles [1, 100000]; samples 0 or [particles, 1000000]; sigma_m (0, 10];
//   cull_threshold (0, 1e6]; drift_sigma_xy_cells [0, 1e4]; drift_sigma_theta_rad [0, 2 pi];
//   unseen_prior true or false.

// Which laser sigma a run uses (ResolveLaserSigma, at the first scan).
enum class LaserSigmaSource {
  kByLogFormat,  // the released code's 0.13 m for DP-SLAM native logs (the Duke robot's SICK,
                 // the value its authors chose), else kOtherLogSigmaNoise_m plus one cell
                 // (sigma_m ignored)
  kGiven,        // sigma_m
};
// "auto" or "given", as in the `laser: {sigma_source: ...}` option.
const char* LaserSigmaSourceName(LaserSigmaSource source);

// The laser sigma of a log that is not DP-SLAM native, less the cell: a scanning laser's range
// noise (1-2 cm for the SICK and Hokuyo class). With the cell (quantisation) it is 0.049 m at
// 35 cells per metre, where it was measured against the release's 0.13 m: BENCHMARKS.md, "The
// laser sigma of a stranger's log" (three seeds each, mean ATE with the learned motion model
// and the Duke floors of the time: semi-real ACES 5.42 -> 1.17 m, loop_1lap without its slam:
// block 0.133 -> 0.046 m).
inline constexpr double kOtherLogSigmaNoise_m = 0.02;

// The laser penetration model and the grid (DESIGN.md section 5, "Map cells").
struct LaserModelOptions {
  double cells_per_m = 35.0;           // grid resolution (MAP_SCALE)
  // Std. deviation of a range reading (LOW_VARIANCE in the release), used as given when
  // sigma_source is kGiven; by default (kByLogFormat) the filter resolves it at the first scan.
  double sigma_m = 0.13;
  LaserSigmaSource sigma_source = LaserSigmaSource::kByLogFormat;
  double max_range_m = 7.95;           // readings at or beyond are "no return" (MAX_SENSE_RANGE)
  double prior_stop_distance_m = 8.0;  // unseen cells stop one trace per 8 m (L_PRIOR)
  double prior_distance_cells = 4.0;   // a lineage's first entry starts with 4 cells of distance
  double trace_past_cells = 20.0;      // full score traces this far past the reading
  double error_cutoff_cells = 20.0;    // terms 20 or more cells off the reading are skipped
  double floor_exponent = 24.0;        // per-beam floor exp(-floor_exponent / variance_cells2)
  double cheap_before_cells = 3.5;     // cheap score window starts this far before the reading
  double cheap_after_cells = 3.0;      // ... and ends this far past it
  // Where a stop in a crossed cell is taken to be when it is compared with the reading. The
  // released code uses the distance at which the ray leaves the cell (score_at_cell_exit); that
  // predicts every wall half a cell beyond its surface on average, the filter pulls each pose
  // half a cell toward the walls ahead and the map grows by it lap after lap (on loop_1lap,
  // seed 1: ATE 0.123 m at the exit, 0.018 m at the middle). Default: the middle of the
  // chord, which is unbiased for a surface anywhere in the cell.
  bool score_at_cell_exit = false;
  // Beams used per scan (SelectBeams): a scan with more beams than max_beams is thinned evenly
  // over its whole field of view (the released code's 180 of a 181-beam scan, all but the
  // last; a 0.5-degree scan of 361 beams every second beam).
  std::size_t max_beams = 180;
  std::size_t beam_stride = 1;  // use at least every beam_stride-th beam
  // Laser mounting (robot_T_laser). With mounting_from_log, a scan whose log states its
  // mounting (LaserScan::StatesMounting: a CARMEN log always does, log_io.hpp) uses the log's
  // robot_T_laser, and laser_x_m/_y_m/_yaw_rad are only the fallback for logs that state
  // nothing (e.g. the Duke loop5 log); set it false to force the three fields below.
  bool mounting_from_log = true;
  double laser_x_m = 0.40;     // laser position ahead of the pivot (TURN_RADIUS)
  double laser_y_m = 0.0;      // laser position left of the pivot
  double laser_yaw_rad = 0.0;  // laser heading relative to the robot

  // Throws OptionError naming the field when an option is outside its limits (above).
  void Validate() const;
};

// Which motion model a run starts from (MotionLearner, ResolveMotionModel).
enum class MotionPrior {
  kByLogFormat,  // the Duke ATRV Jr's for DP-SLAM native logs, else unbiased (numbers ignored)
  kDuke,         // DukeMotionModel()
  kUnbiased,     // MotionModelOptions{}'s numbers
  kGiven,        // the numbers of the options (a fitted model)
};
// "auto", "duke", "unbiased" or "given", as in the `motion: {prior: ...}` option.
const char* MotionPriorName(MotionPrior prior);

enum class LearnMode { kAuto, kOn, kOff };
// "auto", "true" or "false", as in the `motion: {learn: {enabled: ...}}` option.
const char* LearnModeName(LearnMode mode);

// Online learning of the motion model (motion_learner.hpp): every `every` processed scans the
// model is refitted to the motion the best lineage chose over the last `window` steps, blended
// with the model before (prior_weight steps), means bounded, deviations floored and capped.
struct MotionLearnOptions {
  LearnMode enabled = LearnMode::kAuto;  // auto: learn when the run starts unbiased
  std::size_t every = 20;                // processed scans between updates
  std::size_t window = 200;              // steps of the best lineage fitted at each update
  double prior_weight = 100.0;           // the model before an update counts as this many steps
  double inflate = 1.0;                  // fitted deviations x this (FitMotionModel sigma_scale)
  // Each mean stays within this of the starting model's: as a ratio for distance to distance
  // and turn to turn, in metres per radian for turn to distance, radians per metre the other way.
  double max_mean_change = 0.2;
  double min_sigma_share = 0.25;  // every floor (min_sigma_*) >= this x the starting model's
  // ... and every deviation that grows with the travel and the turn (sigma_*_d, sigma_*_t)
  // >= this x the starting model's. On long steps those terms are what the data fix; on short
  // steps the floors are (BENCHMARKS.md, "Large steps on semi-real ACES").
  double min_rate_share = 0.25;
  double max_sigma_factor = 4.0;  // ... and <= this x the starting model's (where it is > 0)
  // Passes over the log when learning: 1, the online learner alone; n > 1, each further pass
  // maps the log again with the model fitted (FitMotionModel, as `dpslam fit-motion` without
  // --truth) to the whole path of the pass before against the odometry, given and not learned
  // (BENCHMARKS.md, "Two passes"). The outputs are the last pass's.
  std::size_t passes = 2;
  // Excitation: the terms in the odometry turn (mean_*_t, sigma_*_t) are fitted only when the
  // window's running sum of odometry turns spans at least min_turn_rad, the terms in the
  // travel (mean_*_d, sigma_*_d) only when its running travel spans min_travel_m; otherwise they
  // keep their values. On straight steps the odometry's turn is noise, and a fit against noise
  // pulls a term toward 0 (measured: loop_1lap's turn mean fell to 0.83 in its first, straight,
  // 24 s). The floors (min_sigma_*) are always fitted.
  double min_turn_rad = 1.0;
  double min_travel_m = 1.0;

  void Validate() const;
};

// The motion model (DESIGN.md section 5): D along the mean heading, C across it, T the turn,
// means linear in the odometry distance d (cells, signed) and turn t (rad); deviations linear in
// |d| and |t| with floors. The numbers here are the unbiased model (identity means, the Duke
// robot's deviations, a quarter of its floors); DukeMotionModel() has the Duke ATRV Jr's. Which
// numbers a run uses is `prior`'s choice (by default the log format's), and `learn` adapts them
// online.
//
// The unbiased floors: the Duke floors (0.8 cells, 2.3 cm, for a 5 cm step; 0.10 rad) are its
// skid-steered robot's; in a corridor whose walls hardly fix the position along it, every step
// adds about a floor of random walk there, and learning needs about 16 s to bring them to a
// quarter (min_sigma_share). Starting at that quarter, measured on three simulated worlds (three
// seeds each, a robot nobody fitted): mean ATE on loop_1lap without its slam: block 0.046 ->
// 0.035 m, stranger_pivot 0.072 -> 0.027 m, stranger_offcentre 0.110 -> 0.081 m; on the
// semi-real ACES log, whose steps are 0.73 m, 1.17 -> 1.61 m (BENCHMARKS.md, "The unbiased
// model's floors").
struct MotionModelOptions {
  MotionPrior prior = MotionPrior::kByLogFormat;
  double mean_c_d = 0.0, mean_c_t = 0.0;          // C mean = mean_c_d d + mean_c_t t  (cells)
  double mean_d_d = 1.0, mean_d_t = 0.0;          // D mean (cells)
  double mean_t_d = 0.0, mean_t_t = 1.0;          // T mean (rad)
  double sigma_c_d = 0.0630, sigma_c_t = 2.2992;  // C sigma = |sigma_c_d d| + |sigma_c_t t|
  double sigma_d_d = 0.1560, sigma_d_t = 1.9924;
  double sigma_t_d = 0.0008, sigma_t_t = 0.1405;
  double min_sigma_c_cells = 0.2;
  double min_sigma_d_cells = 0.2;
  double min_sigma_t_rad = 0.025;
  double outlier_share = 0.0;
  double outlier_sigma_c_cells = 5.0;
  double outlier_sigma_d_cells = 5.0;
  double outlier_sigma_t_rad = 0.15;
  // Scan-matched proposals (scan_matcher.hpp, issue 11 item 5): with a share > 0, on a step
  // where the scan-to-scan match succeeded and disagrees with the odometry by more than
  // scan_match_gate_sigmas deviations in C, D or T (the model's and the match's below taken
  // together, as the deviation of their difference: the odometry lies, a wheel
  // spinning against an obstacle, a bump, a spike), each proposal is drawn with that
  // probability around the matched motion (C, D and T Gaussian with the deviations below)
  // instead of from the model around the odometry. Where the two agree the step is the model's
  // alone. Every proposal of such a step carries the importance factor model / mixture
  // (proposal.hpp), so the filter still weighs by the motion model: a scan-matched proposal the
  // model finds unlikely must match the map that much better. 0 turns them off (the released
  // code). Default 0.2, measured without the scenarios' fitted blocks over three seeds each
  // (BENCHMARKS.md, "Scan-matched proposals"): stress_bump and stress_encoder_spike go from lost
  // to every bound met, stress_wheel_slip from lost to 0.03-0.17 m, loop_1lap and stress_people
  // unchanged to the last digit.
  double scan_match_share = 0.2;
  double scan_match_sigma_cells = 0.5;   // C and D
  double scan_match_sigma_rad = 0.01;    // T
  double scan_match_gate_sigmas = 3.0;
  MotionLearnOptions learn;

  // Copies the means, deviations and floors of `numbers` (not prior, outliers or learn).
  void SetNumbers(const MotionModelOptions& numbers);
  void Validate() const;
};

// The Duke ATRV Jr's model (DESIGN.md section 5): the default of DP-SLAM native logs.
MotionModelOptions DukeMotionModel();

// Which filter maps the log: the flat filter alone (the default) or the hierarchical filter
// (paper section 5; the authors' release runs it by default). The default stays flat until the
// hierarchy beats it where it should: measured (README "Status and known limits"), it is no
// better on loop5 and worse on the simulated long_hall and loop_1lap, at about three times the
// CPU time.
enum class FilterMode { kHierarchical, kFlat };
// "hierarchical" or "flat", as in the `filter: {mode: ...}` option.
inline const char* FilterModeName(FilterMode mode) {
  return mode == FilterMode::kFlat ? "flat" : "hierarchical";
}

// Particles, culling, resampling, gating, threads of the scan level (DESIGN.md section 5).
struct FilterOptions {
  FilterMode mode = FilterMode::kFlat;
  std::size_t particles = 50;         // P, kept particles
  std::size_t samples = 0;            // S, proposals per iteration; 0 means 10 P
  std::size_t culling_passes = 9;     // k interleaved beam subsets
  double cull_threshold = 13.0;       // drop proposals this far (log units) below the best
  bool cheap_score_first = true;      // run the k passes with the cheap window score first
  std::uint64_t seed = 1;             // one seed drives every random stream
  std::size_t threads = 0;            // 0 means all cores; results do not depend on it
  double gate_distance_m = 0.05;      // process a scan after this much motion ...
  double gate_angle_rad = 0.03;       // ... or this much turn since the last processed scan
  // Recovery from rare motion errors (bumps): when the best proposal's log weight falls more
  // than recovery_drop below the median best of the last recovery_window iterations, the
  // iteration also draws recovery_factor x S proposals from the parents with every motion
  // variable at its outlier deviation (MotionModelOptions::outlier_sigma_*), scores them the
  // same way and resamples from all. 0 turns it off (the released code).
  double recovery_drop = 0.0;
  std::size_t recovery_window = 20;
  std::size_t recovery_factor = 4;
  // The memory the filter may take for its map (grid, cache, entries, tree: AncestryMap) and its
  // steps' proposals and traces (FilterEngine); past it, MemoryBudgetError.
  std::uint64_t max_memory_bytes = kDefaultMaxMemoryBytes;

  std::size_t Samples() const { return samples == 0 ? 10 * particles : samples; }
  void Validate() const;
};

// The levels above the scan level (DESIGN.md section 5, "Hierarchical SLAM"; the released
// code's HIGH_* constants): each segment of segment_scans processed scans becomes one step of the
// first level, whose proposals perturb the segment's start by the drift deviations and whose
// scans are scored with sigma_m. With levels = 3 (or more), every segments_per_step steps of a
// level become one step of the next, which uses the same options.
struct HierarchyOptions {
  std::size_t levels = 2;                // the scan level and one level above it
  std::size_t segment_scans = 40;        // processed scans per low-level segment (LOW_DURATION)
  std::size_t segments_per_step = 10;    // level >= 2 only: steps of the level below per step
  std::size_t particles = 50;            // P of each level above the scan level
  std::size_t samples = 0;               // S; 0 means 10 P
  double sigma_m = 0.41;                 // laser sigma at the high levels (HIGH_VARIANCE)
  double cull_threshold = 12.0;          // culling after each scan of a segment
  double drift_sigma_xy_cells = 0.8;     // drift of a segment's start, x and y
  double drift_sigma_theta_rad = 0.025;  // ... and heading
  // true: the levels above the scan level score unseen cells with the scan level's prior (one
  // stop per laser.prior_stop_distance_m), as the released code does; false: unseen ground is
  // no evidence there (BeamModel::unseen_is_unknown; hierarchical_filter.hpp says why).
  bool unseen_prior = false;

  std::size_t Samples() const { return samples == 0 ? 10 * particles : samples; }
  void Validate() const;
};

struct SlamOptions {
  LaserModelOptions laser;
  MotionModelOptions motion;
  FilterOptions filter;
  HierarchyOptions hierarchy;

  void Validate() const;
};

}  // namespace dpslam
