#pragma once
// The laser penetration model of DP-SLAM 2.0 (DESIGN.md section 5, "Map cells and the laser
// penetration model"): per-entry statistics, the exact grid ray walk, the map update of one
// beam, the full beam likelihood and the cheap window score.
//
// Units: everything in this header is in grid cells (positions, lengths, sigma), angles in
// radians. Cell (cx, cy) covers [cx, cx + 1) x [cy, cy + 1) in cell coordinates, which are
// world metres times cells_per_m. The model code is templated on a `lookup(cx, cy)` returning
// `const CellStats*` (nullptr = no ancestor of the particle has seen the cell), so that the
// ancestry-tree map and the reference filter of the tests run the very same arithmetic.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "dpslam/pose.hpp"
#include "dpslam/sensor_data.hpp"
#include "dpslam/filter/culling.hpp"
#include "dpslam/filter/slam_options.hpp"

namespace dpslam {

// Sufficient statistics of one observation entry: a trace that travels x cells inside the cell
// stops there with probability 1 - exp(-x * hits / distance).
struct CellStats {
  double distance = 0.0;  // total length of traces through the cell, cells (prior included)
  double hits = 0.0;      // traces that stopped in the cell
  bool operator==(const CellStats&) const = default;
};

// The model's constants in cells, derived once from LaserModelOptions.
struct BeamModel {
  double cells_per_m = 35.0;
  double variance_cells2 = 0.0;  // sigma^2 in cells^2
  double max_range_cells = 0.0;
  double prior_rate_per_cell = 0.0;  // stops per cell of travel through an unseen cell
  double prior_distance_cells = 4.0;
  double trace_past_cells = 20.0;
  double error_cutoff_cells = 20.0;
  double floor = 0.0;  // per-beam likelihood floor
  double cheap_before_cells = 3.5;
  double cheap_after_cells = 3.0;
  bool score_at_cell_exit = false;  // compare the reading with the exit, not the chord middle
  // Unseen cells are no evidence either way (TraceLikelihood): the levels above the scan level
  // (HierarchyBeamModel), where a segment's scans are all scored before any of them is added.
  bool unseen_is_unknown = false;

  explicit BeamModel(const LaserModelOptions& options);
};

// One beam of a scan as the filter uses it: angle in the laser frame, range in cells.
struct Beam {
  double angle_rad = 0.0;
  double range_cells = 0.0;  // capped at the model's max range
  bool no_return = false;    // no return (NaN, <= 0, or at/beyond max range): free space only
};

// Which beams of a scan the filter uses: indices first, first + stride, ... (count of them).
struct BeamSelection {
  enum class Reason {
    kAll,       // the scan has at most max_beams beams and beam_stride is 1: every beam
    kStride,    // beam_stride alone thins the scan
    kMaxBeams,  // more beams than max_beams: the stride chosen from the count, the one beam
                // past max_beams left out
  };
  std::size_t scan_beams = 0;
  std::size_t first = 0;
  std::size_t stride = 1;
  std::size_t count = 0;
  Reason reason = Reason::kAll;
  std::size_t last() const { return count == 0 ? 0 : first + (count - 1) * stride; }
  bool operator==(const BeamSelection&) const = default;
};

// The beams of a scan of `scan_beams` beams the filter uses: the whole field of view at an even
// stride from the first beam, the smallest stride >= beam_stride that leaves at most
// max_beams + 1 beams, of which at most max_beams are used. So the released code's rule, 180
// beams of a 181-beam scan (all but the last), carries over to every count: 361 beams (0.5
// degrees) give every second beam, 0 to 358, and 1081 every sixth, 0 to 1074. The unused end
// is always less than two strides (the last beam is used when the count fits, e.g. 180 beams).
BeamSelection SelectBeams(std::size_t scan_beams, const LaserModelOptions& options);

// The laser sigma a run uses (LaserModelOptions::sigma_source), for a log whose first scan is
// of `kind`, and why.
struct ResolvedLaserSigma {
  double sigma_m = 0.0;
  std::string source;  // "given", "duke (DP-SLAM native log)" or "laser noise 0.02 m + 1 cell"
};
ResolvedLaserSigma ResolveLaserSigma(const LaserModelOptions& options, LaserMessageKind kind);

// "all", "beam_stride" or "max_beams" (run.json and `dpslam info`).
const char* BeamSelectionReasonName(BeamSelection::Reason reason);

// The beams SelectBeams picks, with ranges in cells. "No return" readings
// (LaserScan::IsNoReturn, or >= max_range_m) become max-range beams.
std::vector<Beam> PrepareBeams(const LaserScan& scan, const LaserModelOptions& options);

// The laser mounting (robot_T_laser, metres and radians) the filter uses for `scan`: the log's
// own when it states one and options.mounting_from_log is set, else laser_x_m/_y_m/_yaw_rad.
inline Pose2 LaserMounting(const LaserScan& scan, const LaserModelOptions& options) {
  if (options.mounting_from_log && scan.StatesMounting()) return scan.robot_T_laser;
  return Pose2{options.laser_x_m, options.laser_y_m, options.laser_yaw_rad};
}

// The laser's pose for a robot (pivot) pose and a mounting robot_T_laser, metres and radians.
inline Pose2 LaserPose(const Pose2& world_T_robot, const Pose2& robot_T_laser) {
  return world_T_robot * robot_T_laser;
}

// Probability that a trace of `chord_cells` through a cell with statistics `stats` stops there;
// `stats == nullptr` uses the prior for unseen cells.
inline double StopProbability(const CellStats* stats, double chord_cells, double prior_rate) {
  if (stats == nullptr) return 1.0 - std::exp(-prior_rate * chord_cells);
  if (stats->hits <= 0.0) return 0.0;
  return 1.0 - std::exp(-chord_cells * stats->hits / stats->distance);
}

// Adds one trace to an entry: `chord_cells` of distance and, if `hit`, one stop.
inline void AddObservation(CellStats& stats, double chord_cells, bool hit) {
  stats.distance += chord_cells;
  if (hit) stats.hits += 1.0;
}

// The statistics a lineage's new entry for a cell starts from: a copy of what the particle sees
// there, or the prior distance (hits 0) when the cell is unseen (L_PRIOR_DIST).
inline CellStats StartingStats(const CellStats* visible, double prior_distance_cells) {
  return visible != nullptr ? *visible : CellStats{prior_distance_cells, 0.0};
}

// A lookup may say that a whole aligned block of kFreeBlockSize x kFreeBlockSize cells stops no
// trace (every cell in it has stop probability 0 for the lookup's particle) by having a member
// `bool StopsNothingInBlock(int cx, int cy) const` for the block of cell (cx, cy).
inline constexpr int kFreeBlockShift = 3;
inline constexpr int kFreeBlockSize = 1 << kFreeBlockShift;
template <class Lookup>
concept KnowsFreeBlocks = requires(const Lookup& lookup, int cx, int cy) {
  { lookup.StopsNothingInBlock(cx, cy) } -> std::same_as<bool>;
};

// WalkRay's predicate for a walk that visits every cell.
struct NoFreeBlocks {
  bool operator()(int, int) const { return false; }
};

// Exact grid crossing (Amanatides & Woo): visits the cells the segment from (x0, y0) along the
// unit direction (dir_x, dir_y) of length `length` cells passes, in order, as
// visit(cx, cy, t_enter, t_exit) with t along the ray in cells (t_exit <= length). The first
// visited cell is the start point's own cell (t_enter = 0). Stops early if visit returns false.
//
// Every cell is visited, except that when `skip_block(cx, cy)` is true for a cell after the
// first, the walk leaves out the cells of that cell's block (kFreeBlockSize cells square,
// aligned) and goes on from the first cell past it. The cells it does visit, and their t, are
// exactly those of the walk without skipping: the walk's state is (cx, cy) alone, since the
// distance to the next grid line is computed from the line itself each step (no accumulated
// error), and where the ray leaves the block is decided by the same comparisons.
template <class Visit, class SkipBlock = NoFreeBlocks>
void WalkRay(double x0, double y0, double dir_x, double dir_y, double length, Visit&& visit,
             SkipBlock&& skip_block = {}) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr bool kSkips = !std::is_same_v<std::decay_t<SkipBlock>, NoFreeBlocks>;
  int cx = static_cast<int>(std::floor(x0));
  int cy = static_cast<int>(std::floor(y0));
  const int step_x = dir_x > 0.0 ? 1 : (dir_x < 0.0 ? -1 : 0);
  const int step_y = dir_y > 0.0 ? 1 : (dir_y < 0.0 ? -1 : 0);
  const double inv_x = step_x != 0 ? 1.0 / dir_x : 0.0;
  const double inv_y = step_y != 0 ? 1.0 / dir_y : 0.0;
  // Distance along the ray to the vertical / horizontal grid line a cell of column x / row y
  // is left by.
  auto line_x = [&](int x) {
    return step_x == 0 ? kInf : ((x + (step_x > 0 ? 1 : 0)) - x0) * inv_x;
  };
  auto line_y = [&](int y) {
    return step_y == 0 ? kInf : ((y + (step_y > 0 ? 1 : 0)) - y0) * inv_y;
  };
  double t = 0.0;
  double t_max_x = line_x(cx);
  double t_max_y = line_y(cy);
  [[maybe_unused]] int asked_bx = std::numeric_limits<int>::min();  // the block last asked
  [[maybe_unused]] int asked_by = 0;
  [[maybe_unused]] bool first = true;
  while (true) {
    if constexpr (kSkips) {
      const int bx = cx >> kFreeBlockShift;
      const int by = cy >> kFreeBlockShift;
      if (!first && (bx != asked_bx || by != asked_by)) {
        asked_bx = bx;
        asked_by = by;
        if (skip_block(cx, cy)) {
          // The block's last column and row along the ray, and when the ray leaves them.
          const int last_x = step_x > 0 ? ((bx + 1) << kFreeBlockShift) - 1 : bx << kFreeBlockShift;
          const int last_y = step_y > 0 ? ((by + 1) << kFreeBlockShift) - 1 : by << kFreeBlockShift;
          const double out_x = line_x(last_x);
          const double out_y = line_y(last_y);
          if (std::min(out_x, out_y) >= length) return;
          // The walk steps in x when the next x line comes no later than the next y line (ties
          // go to x), and both lines' distances grow along the ray: so it leaves through the x
          // side exactly when out_x <= out_y, after the y lines closer than out_x.
          if (out_x <= out_y) {
            while (t_max_y < out_x) t_max_y = line_y(cy += step_y);
            t = out_x;
            cx = last_x + step_x;
            t_max_x = line_x(cx);
          } else {
            while (t_max_x <= out_y) t_max_x = line_x(cx += step_x);
            t = out_y;
            cy = last_y + step_y;
            t_max_y = line_y(cy);
          }
          continue;
        }
      }
      first = false;
    }
    const double t_next = std::min(t_max_x, t_max_y);
    const double t_exit = std::min(t_next, length);
    if (!visit(cx, cy, t, t_exit)) return;
    if (t_next >= length) return;
    t = t_next;
    if (t_max_x <= t_max_y) {
      cx += step_x;
      t_max_x = line_x(cx);
    } else {
      cy += step_y;
      t_max_y = line_y(cy);
    }
  }
}

// The penetration likelihood of a trace from (x0, y0) along (c, s) over `length` cells, for a
// reading `measured` cells from the start (DESIGN.md section 5, "Likelihood of one beam"):
// sum of T_i P_stop,i exp(-(s_i - r)^2 / 2 sigma^2), plus T_end for a max-range reading, else
// divided by (1 - T_end). s_i is the middle of the chord through cell i, or where the ray
// leaves it with model.score_at_cell_exit (the released code; LaserModelOptions says why the
// default differs). The start point's own cell is skipped. Not floored.
//
// With model.unseen_is_unknown an unseen cell stops nothing (no prior), and a reading that
// nothing seen stops but that crosses unseen ground within error_cutoff_cells of it scores
// kNoEvidence (culling.hpp): the map knows nothing there, and the beam takes the mean of the
// scan's other readings. A reading whose ground the map has seen empty still scores 0 (it
// contradicts the map). Why the levels above the scan level need this (hierarchical_filter.hpp,
// "Unseen ground"): the prior and the normalisation by 1 - T_end favour the poses under which
// fewer of a beam's cells are unseen, and a segment's 40 scans, scored before any is added,
// would each count the same unseen cells again.
namespace detail {
// TraceLikelihood with unseen_is_unknown fixed at compile time: the scan level's walk keeps
// the code it had without the flag.
template <bool kUnseenIsUnknown, class Lookup>
double TraceLikelihoodFor(const Lookup& lookup, const BeamModel& model, double x0, double y0,
                          double c, double s, double measured, double length, bool no_return) {
  double eval = 0.0;
  double through = 1.0;  // T: probability the trace got this far
  bool first = true;
  const double two_var = 2.0 * model.variance_cells2;
  [[maybe_unused]] bool unseen_near = false;
  // Always inlined into the walk (a call per cell otherwise; UnseenIsUnknownTraceLikelihood).
  auto visit = [&](int cx, int cy, double t_enter, double t_exit) __attribute__((always_inline)) {
    if (first) {
      first = false;
      return true;
    }
    const CellStats* stats = lookup(cx, cy);
    if constexpr (kUnseenIsUnknown) {
      if (stats == nullptr) {
        const double stop_at = model.score_at_cell_exit ? t_exit : 0.5 * (t_enter + t_exit);
        unseen_near = unseen_near || std::fabs(stop_at - measured) < model.error_cutoff_cells;
        return true;
      }
    }
    const double p = through * StopProbability(stats, t_exit - t_enter,
                                               model.prior_rate_per_cell);
    if (p > 0.0) {
      const double stop_at = model.score_at_cell_exit ? t_exit : 0.5 * (t_enter + t_exit);
      const double error = std::fabs(stop_at - measured);
      if (error < model.error_cutoff_cells) eval += p * std::exp(-(error * error) / two_var);
      through -= p;
    }
    return true;
  };
  // A cell that stops nothing adds nothing (p = 0 above), so its block may be skipped.
  if constexpr (KnowsFreeBlocks<Lookup>) {
    WalkRay(x0, y0, c, s, length, visit,
            [&lookup](int cx, int cy) { return lookup.StopsNothingInBlock(cx, cy); });
  } else {
    WalkRay(x0, y0, c, s, length, visit);
  }
  if (no_return) return eval + through;
  if (through == 1.0) {
    if constexpr (kUnseenIsUnknown) return unseen_near ? kNoEvidence : 0.0;
    return 0.0;
  }
  return eval / (1.0 - through);
}

// The levels above the scan level, out of line, so that the scan level's walk is inlined as
// it was before the flag existed. With both walks inline, and without the always_inline of the
// visitor and of ParticleLookup, callgrind counted 5-8 % more instructions on the first 15
// scans of loop5; with them, 1.5 % more (6.10e9 against 6.00e9).
template <class Lookup>
[[gnu::noinline]] double UnseenIsUnknownTraceLikelihood(const Lookup& lookup,
                                                        const BeamModel& model, double x0,
                                                        double y0, double c, double s,
                                                        double measured, double length,
                                                        bool no_return) {
  return TraceLikelihoodFor<true>(lookup, model, x0, y0, c, s, measured, length, no_return);
}
}  // namespace detail

template <class Lookup>
double TraceLikelihood(const Lookup& lookup, const BeamModel& model, double x0, double y0,
                       double c, double s, double measured, double length, bool no_return) {
  if (model.unseen_is_unknown) {
    return detail::UnseenIsUnknownTraceLikelihood(lookup, model, x0, y0, c, s, measured, length,
                                                  no_return);
  }
  return detail::TraceLikelihoodFor<false>(lookup, model, x0, y0, c, s, measured, length,
                                           no_return);
}

// The full score of one beam from a laser at (x0, y0) cells with world beam direction (c, s):
// trace to the reading plus trace_past_cells (capped at max range), floored (or kNoEvidence,
// TraceLikelihood).
template <class Lookup>
double FullBeamLikelihood(const Lookup& lookup, const BeamModel& model, double x0, double y0,
                          double c, double s, const Beam& beam) {
  const double length =
      beam.no_return ? model.max_range_cells
                     : std::min(beam.range_cells + model.trace_past_cells, model.max_range_cells);
  const double value =
      TraceLikelihood(lookup, model, x0, y0, c, s, beam.range_cells, length, beam.no_return);
  return value == kNoEvidence ? value : std::max(model.floor, value);
}

// The cheap culling score of one beam: only the window from cheap_before_cells before to
// cheap_after_cells past the reading; max-range beams score 1 (QuickScore in the Duke code).
template <class Lookup>
double CheapBeamScore(const Lookup& lookup, const BeamModel& model, double x0, double y0,
                      double c, double s, const Beam& beam) {
  if (beam.no_return) return 1.0;
  const double offset = std::max(0.0, beam.range_cells - model.cheap_before_cells);
  const double measured = beam.range_cells - offset;
  const double value = TraceLikelihood(lookup, model, x0 + c * offset, y0 + s * offset, c, s,
                                       measured, measured + model.cheap_after_cells, false);
  return value == kNoEvidence ? value : std::max(model.floor, value);
}

// The map update of one beam (DESIGN.md section 5, "Map update of one beam"): every crossed
// cell after the sensor's own gets observe(cx, cy, chord_cells, hit); a reading shorter than
// max range ends with a hit in the endpoint cell (with its partial chord).
template <class Observe>
void TraceBeamUpdate(const BeamModel& model, double x0, double y0, double c, double s,
                     const Beam& beam, Observe&& observe) {
  const double length = std::min(beam.range_cells, model.max_range_cells);
  bool first = true;
  WalkRay(x0, y0, c, s, length, [&](int cx, int cy, double t_enter, double t_exit) {
    if (first) {
      first = false;
      return true;
    }
    const bool last = t_exit >= length;
    observe(cx, cy, t_exit - t_enter, !beam.no_return && last);
    return true;
  });
}

// Occupancy for the map image (DESIGN.md section 5, penetration model): the probability that a
// beam crossing one cell length of the cell stops there, 1 - exp(-hits / observed), with the
// rate estimated from the lineage's own observations only: observed = distance minus the
// `prior_distance_cells` every lineage's first entry starts with (StartingStats). The prior is
// a pseudo-observation that keeps the filter's likelihood from trusting a wall seen once; in
// the image it would only make every wall fainter (1 hit -> 0.2, 5 hits -> 0.5), so it is left
// out. 0 for a cell never hit, 1 for a hit with no observed distance.
inline double OccupancyProbability(const CellStats& stats, double prior_distance_cells) {
  if (stats.hits <= 0.0) return 0.0;
  const double observed = stats.distance - prior_distance_cells;
  if (!(observed > 0.0)) return 1.0;
  return 1.0 - std::exp(-stats.hits / observed);
}

}  // namespace dpslam
