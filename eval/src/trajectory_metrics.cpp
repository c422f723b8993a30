#include "dpeval/trajectory_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <numbers>
#include <unordered_map>

namespace dpeval {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

double Distance(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Mean and population standard deviation of `values` (non-empty).
void MeanAndStd(const std::vector<double>& values, double& mean, double& std_dev) {
  double sum = 0.0;
  for (double v : values) sum += v;
  mean = sum / static_cast<double>(values.size());
  double squares = 0.0;
  for (double v : values) squares += (v - mean) * (v - mean);
  std_dev = std::sqrt(squares / static_cast<double>(values.size()));
}

// The error of an estimated relative motion against the reference one: inv(ref) * est.
void RelativeError(const Pose2& estimated, const Pose2& reference, double& trans_m,
                   double& rot_deg) {
  const Pose2 error = reference.Inverse() * estimated;
  trans_m = std::hypot(error.x, error.y);
  rot_deg = std::abs(dpslam::AngleDifference(estimated.theta, reference.theta)) * kRadToDeg;
}

// The first sample at or after `timestamp_s`.
Trajectory::const_iterator FirstNotBefore(const Trajectory& trajectory, double timestamp_s) {
  return std::lower_bound(trajectory.begin(), trajectory.end(), timestamp_s,
                          [](const StampedPose& p, double t) { return p.timestamp_s < t; });
}

// The sample within `tolerance_s` of `timestamp_s`, or end().
Trajectory::const_iterator ExactSample(const Trajectory& trajectory, double timestamp_s,
                                       double tolerance_s) {
  const auto after = FirstNotBefore(trajectory, timestamp_s);
  if (after != trajectory.end() && std::abs(after->timestamp_s - timestamp_s) <= tolerance_s) {
    return after;
  }
  if (after != trajectory.begin() &&
      std::abs(std::prev(after)->timestamp_s - timestamp_s) <= tolerance_s) {
    return std::prev(after);
  }
  return trajectory.end();
}

}  // namespace

std::optional<Pose2> PoseAt(const Trajectory& trajectory, double timestamp_s, double tolerance_s) {
  if (trajectory.empty()) return std::nullopt;
  const auto exact = ExactSample(trajectory, timestamp_s, tolerance_s);
  if (exact != trajectory.end()) return exact->pose;
  const auto after = FirstNotBefore(trajectory, timestamp_s);
  if (after == trajectory.end() || after == trajectory.begin()) return std::nullopt;
  const StampedPose& a = *std::prev(after);
  const StampedPose& b = *after;
  const double span_s = b.timestamp_s - a.timestamp_s;
  const double f = span_s > 0.0 ? (timestamp_s - a.timestamp_s) / span_s : 0.0;
  return Pose2{
      a.pose.x + f * (b.pose.x - a.pose.x), a.pose.y + f * (b.pose.y - a.pose.y),
      dpslam::WrapAngle(a.pose.theta + f * dpslam::AngleDifference(b.pose.theta, a.pose.theta))};
}

Matching MatchByTimestamp(const Trajectory& estimate, const Trajectory& truth, double tolerance_s) {
  Matching matching;
  matching.pairs.reserve(truth.size());
  for (const StampedPose& t : truth) {
    const bool exact = ExactSample(estimate, t.timestamp_s, tolerance_s) != estimate.end();
    const std::optional<Pose2> pose = PoseAt(estimate, t.timestamp_s, tolerance_s);
    if (!pose) {
      ++matching.unmatched;
      continue;
    }
    ++(exact ? matching.exact : matching.interpolated);
    matching.pairs.push_back({t.timestamp_s, *pose, t.pose});
  }
  return matching;
}

Pose2 AlignSE2(const Matching& matching) {
  const std::size_t n = matching.pairs.size();
  if (n == 0) return {};
  double pe_x = 0.0, pe_y = 0.0, pt_x = 0.0, pt_y = 0.0;
  for (const MatchedPose& m : matching.pairs) {
    pe_x += m.estimate.x;
    pe_y += m.estimate.y;
    pt_x += m.truth.x;
    pt_y += m.truth.y;
  }
  const double inv_n = 1.0 / static_cast<double>(n);
  pe_x *= inv_n;
  pe_y *= inv_n;
  pt_x *= inv_n;
  pt_y *= inv_n;
  // Horn/Umeyama in 2D: the rotation angle is atan2 of the summed cross and dot products of the
  // centred point pairs.
  double dot = 0.0, cross = 0.0;
  for (const MatchedPose& m : matching.pairs) {
    const double ex = m.estimate.x - pe_x, ey = m.estimate.y - pe_y;
    const double tx = m.truth.x - pt_x, ty = m.truth.y - pt_y;
    dot += ex * tx + ey * ty;
    cross += ex * ty - ey * tx;
  }
  const double theta = (dot == 0.0 && cross == 0.0) ? 0.0 : std::atan2(cross, dot);
  const double c = std::cos(theta), s = std::sin(theta);
  return {pt_x - (c * pe_x - s * pe_y), pt_y - (s * pe_x + c * pe_y), theta};
}

AteResult ComputeAte(const Matching& matching) {
  AteResult result;
  result.count = matching.pairs.size();
  if (matching.pairs.empty()) return result;
  result.alignment = AlignSE2(matching);
  double sum_sq = 0.0, sum = 0.0, max_e = 0.0, sum_sq_aligned = 0.0, max_aligned = 0.0;
  double sum_sq_heading = 0.0;
  for (const MatchedPose& m : matching.pairs) {
    const double e = Distance(m.estimate, m.truth);
    sum_sq += e * e;
    sum += e;
    max_e = std::max(max_e, e);
    const Point2 aligned = result.alignment * Point2{m.estimate.x, m.estimate.y};
    const double ea = std::hypot(aligned.x - m.truth.x, aligned.y - m.truth.y);
    sum_sq_aligned += ea * ea;
    max_aligned = std::max(max_aligned, ea);
    const double h = dpslam::AngleDifference(m.estimate.theta, m.truth.theta);
    sum_sq_heading += h * h;
  }
  const double n = static_cast<double>(matching.pairs.size());
  result.rmse_m = std::sqrt(sum_sq / n);
  result.mean_m = sum / n;
  result.max_m = max_e;
  result.heading_rmse_deg = std::sqrt(sum_sq_heading / n) * kRadToDeg;
  result.aligned_rmse_m = std::sqrt(sum_sq_aligned / n);
  result.aligned_max_m = max_aligned;
  return result;
}

std::vector<PoseErrorSample> ErrorsOverTime(const Matching& matching) {
  std::vector<PoseErrorSample> samples;
  samples.reserve(matching.pairs.size());
  for (const MatchedPose& m : matching.pairs) {
    samples.push_back({m.timestamp_s, Distance(m.estimate, m.truth),
                       dpslam::AngleDifference(m.estimate.theta, m.truth.theta)});
  }
  return samples;
}

RelationsResult ComputeRelationsError(const Trajectory& estimate,
                                      const std::vector<Relation>& relations, double tolerance_s) {
  RelationsResult result;
  std::vector<double> trans, rot;
  for (const Relation& relation : relations) {
    const std::optional<Pose2> p1 = PoseAt(estimate, relation.t1_s, tolerance_s);
    const std::optional<Pose2> p2 = PoseAt(estimate, relation.t2_s, tolerance_s);
    if (!p1 || !p2) {
      ++result.skipped;
      continue;
    }
    double t_m = 0.0, r_deg = 0.0;
    RelativeError(dpslam::Between(*p1, *p2), relation.motion, t_m, r_deg);
    trans.push_back(t_m);
    rot.push_back(r_deg);
  }
  result.count = trans.size();
  if (trans.empty()) return result;
  double mean = 0.0, std_dev = 0.0;
  MeanAndStd(trans, mean, std_dev);
  result.trans_mean_m = mean;
  result.trans_std_m = std_dev;
  MeanAndStd(rot, mean, std_dev);
  result.rot_mean_deg = mean;
  result.rot_std_deg = std_dev;
  return result;
}

namespace {

// Distance travelled along the true path up to each matched pose.
std::vector<double> TravelledAlongTruth(const std::vector<MatchedPose>& pairs) {
  std::vector<double> travelled_m(pairs.size(), 0.0);
  for (std::size_t i = 1; i < pairs.size(); ++i) {
    travelled_m[i] = travelled_m[i - 1] + Distance(pairs[i].truth, pairs[i - 1].truth);
  }
  return travelled_m;
}

// For each pose, the nearest earlier pose within revisit_radius_m (true positions) that lies
// at least min_travel_m of travel behind it: its index (or pairs.size() when none) and distance.
struct RevisitPartners {
  std::vector<std::size_t> partner;
  std::vector<double> distance;
};

RevisitPartners FindRevisitPartners(const std::vector<MatchedPose>& pairs,
                                    const std::vector<double>& travelled_m,
                                    const LoopClosureOptions& options) {
  const std::size_t n = pairs.size();
  // A hash grid of cell size revisit_radius_m over the true positions of the poses that are at
  // least min_travel_m behind the current one; the 3x3 neighbourhood holds every candidate.
  const double cell_m = options.revisit_radius_m;
  auto key = [](std::int64_t cx, std::int64_t cy) {
    return (static_cast<std::uint64_t>(cx) << 32) ^ (static_cast<std::uint64_t>(cy) & 0xffffffffu);
  };
  auto cell_of = [cell_m](double v) { return static_cast<std::int64_t>(std::floor(v / cell_m)); };
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid;
  std::size_t inserted = 0;
  RevisitPartners found{std::vector<std::size_t>(n, n),
                        std::vector<double>(n, std::numeric_limits<double>::infinity())};
  for (std::size_t i = 0; i < n; ++i) {
    while (inserted < i && travelled_m[i] - travelled_m[inserted] >= options.min_travel_m) {
      grid[key(cell_of(pairs[inserted].truth.x), cell_of(pairs[inserted].truth.y))].push_back(
          inserted);
      ++inserted;
    }
    const std::int64_t cx = cell_of(pairs[i].truth.x);
    const std::int64_t cy = cell_of(pairs[i].truth.y);
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto it = grid.find(key(cx + dx, cy + dy));
        if (it == grid.end()) continue;
        for (std::size_t j : it->second) {
          const double d = Distance(pairs[i].truth, pairs[j].truth);
          if (d <= options.revisit_radius_m && d < found.distance[i]) {
            found.distance[i] = d;
            found.partner[i] = j;
          }
        }
      }
    }
  }
  return found;
}

// One event per pass piece (a run of consecutive poses with a partner, at most
// event_spacing_m long): the pose closest to its partner.
std::vector<LoopClosureEvent> LoopClosureEvents(const std::vector<MatchedPose>& pairs,
                                                const std::vector<double>& travelled_m,
                                                const RevisitPartners& partners,
                                                const LoopClosureOptions& options) {
  const std::size_t n = pairs.size();
  const std::vector<std::size_t>& partner = partners.partner;
  const std::vector<double>& partner_distance = partners.distance;
  std::vector<LoopClosureEvent> events;
  auto add_event = [&](std::size_t best) {
    const MatchedPose& earlier = pairs[partner[best]];
    const MatchedPose& later = pairs[best];
    LoopClosureEvent event;
    event.earlier = partner[best];
    event.later = best;
    event.true_distance_m = partner_distance[best];
    RelativeError(dpslam::Between(earlier.estimate, later.estimate),
                  dpslam::Between(earlier.truth, later.truth), event.trans_error_m,
                  event.rot_error_deg);
    events.push_back(event);
  };
  std::size_t i = 0;
  while (i < n) {
    if (partner[i] == n) {
      ++i;
      continue;
    }
    std::size_t piece_start = i;
    std::size_t best = i;
    while (i < n && partner[i] != n) {
      if (travelled_m[i] - travelled_m[piece_start] >= options.event_spacing_m) {
        add_event(best);
        piece_start = i;
        best = i;
      }
      if (partner_distance[i] < partner_distance[best]) best = i;
      ++i;
    }
    add_event(best);
  }
  return events;
}

}  // namespace

LoopClosureResult ComputeLoopClosureError(const Matching& matching,
                                          const LoopClosureOptions& options) {
  LoopClosureResult result;
  const std::vector<MatchedPose>& pairs = matching.pairs;
  if (pairs.size() < 2 || options.revisit_radius_m <= 0.0) return result;
  const std::vector<double> travelled_m = TravelledAlongTruth(pairs);
  const RevisitPartners partners = FindRevisitPartners(pairs, travelled_m, options);
  result.events = LoopClosureEvents(pairs, travelled_m, partners, options);
  if (result.events.empty()) return result;
  double trans_sum = 0.0, rot_sum = 0.0, trans_max = 0.0, rot_max = 0.0;
  for (const LoopClosureEvent& e : result.events) {
    trans_sum += e.trans_error_m;
    rot_sum += e.rot_error_deg;
    trans_max = std::max(trans_max, e.trans_error_m);
    rot_max = std::max(rot_max, e.rot_error_deg);
  }
  const double count = static_cast<double>(result.events.size());
  result.trans_mean_m = trans_sum / count;
  result.trans_max_m = trans_max;
  result.rot_mean_deg = rot_sum / count;
  result.rot_max_deg = rot_max;
  return result;
}

DriftResult ComputeDrift(const Matching& matching) {
  DriftResult result;
  const std::vector<MatchedPose>& pairs = matching.pairs;
  result.count = pairs.size();
  if (pairs.empty()) return result;
  double travelled_m = 0.0, sum_se = 0.0, sum_ss = 0.0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (i > 0) travelled_m += Distance(pairs[i].truth, pairs[i - 1].truth);
    const double e = Distance(pairs[i].estimate, pairs[i].truth);
    sum_se += travelled_m * e;
    sum_ss += travelled_m * travelled_m;
  }
  result.distance_travelled_m = travelled_m;
  result.final_error_m = Distance(pairs.back().estimate, pairs.back().truth);
  if (sum_ss > 0.0) result.per_100m = 100.0 * sum_se / sum_ss;
  return result;
}

}  // namespace dpeval
