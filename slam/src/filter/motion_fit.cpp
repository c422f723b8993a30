#include "dpslam/filter/motion_fit.hpp"

#include "dpslam/filter/filter_steps.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

namespace dpslam {
namespace {

// sqrt(pi/2): sigma of a zero-mean Gaussian over the mean of its magnitude.
const double kSigmaPerMeanAbs = std::sqrt(std::numbers::pi / 2.0);

// Least squares y = X beta for up to 3 columns by the normal equations and Gaussian elimination
// with partial pivoting; nullopt when the columns are (numerically) dependent.
template <std::size_t K>
std::optional<std::array<double, K>> SolveLeastSquares(
    const std::vector<std::array<double, K>>& rows, const std::vector<double>& y) {
  std::array<std::array<double, K + 1>, K> a{};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t r = 0; r < K; ++r) {
      for (std::size_t c = 0; c < K; ++c) a[r][c] += rows[i][r] * rows[i][c];
      a[r][K] += rows[i][r] * y[i];
    }
  }
  double scale = 0.0;
  for (std::size_t r = 0; r < K; ++r) scale = std::max(scale, std::fabs(a[r][r]));
  if (scale == 0.0) return std::nullopt;
  for (std::size_t col = 0; col < K; ++col) {
    std::size_t pivot = col;
    for (std::size_t r = col + 1; r < K; ++r) {
      if (std::fabs(a[r][col]) > std::fabs(a[pivot][col])) pivot = r;
    }
    if (std::fabs(a[pivot][col]) <= 1e-12 * scale) return std::nullopt;
    std::swap(a[col], a[pivot]);
    for (std::size_t r = col + 1; r < K; ++r) {
      const double f = a[r][col] / a[col][col];
      for (std::size_t c = col; c <= K; ++c) a[r][c] -= f * a[col][c];
    }
  }
  std::array<double, K> beta{};
  for (std::size_t r = K; r-- > 0;) {
    double sum = a[r][K];
    for (std::size_t c = r + 1; c < K; ++c) sum -= a[r][c] * beta[c];
    beta[r] = sum / a[r][r];
  }
  return beta;
}

// y = a d + b t; a column without variation (no turns, say) gets coefficient 0.
std::array<double, 2> FitMean(const std::vector<MotionPair>& pairs,
                              double (*y_of)(const MotionPair&)) {
  std::vector<std::array<double, 2>> both;
  std::vector<std::array<double, 1>> d_only, t_only;
  std::vector<double> y;
  for (const MotionPair& p : pairs) {
    both.push_back({p.odometry.distance_cells, p.odometry.turn_rad});
    d_only.push_back({p.odometry.distance_cells});
    t_only.push_back({p.odometry.turn_rad});
    y.push_back(y_of(p));
  }
  if (const auto beta = SolveLeastSquares<2>(both, y)) return *beta;
  if (const auto beta = SolveLeastSquares<1>(d_only, y)) return {(*beta)[0], 0.0};
  if (const auto beta = SolveLeastSquares<1>(t_only, y)) return {0.0, (*beta)[0]};
  return {0.0, 0.0};
}

// Non-negative least squares |r| = alpha |d| + beta |t| + gamma by trying every subset of the
// three columns (the feasible subset with the smallest squared error is the NNLS solution).
std::array<double, 3> FitMagnitude(const std::vector<MotionPair>& pairs,
                                   const std::vector<double>& magnitude) {
  std::array<double, 3> best{0.0, 0.0, 0.0};
  double best_sse = 0.0;
  for (double m : magnitude) best_sse += m * m;
  for (unsigned mask = 1; mask < 8; ++mask) {
    std::vector<std::array<double, 3>> rows;
    for (const MotionPair& p : pairs) {
      const std::array<double, 3> full{std::fabs(p.odometry.distance_cells),
                                       std::fabs(p.odometry.turn_rad), 1.0};
      std::array<double, 3> row{};
      for (std::size_t c = 0; c < 3; ++c) row[c] = (mask >> c & 1u) ? full[c] : 0.0;
      rows.push_back(row);
    }
    // Unused columns are all zero; solve on the used ones only.
    std::vector<std::size_t> used;
    for (std::size_t c = 0; c < 3; ++c) {
      if (mask >> c & 1u) used.push_back(c);
    }
    std::optional<std::array<double, 3>> coefficients;
    auto solve = [&]<std::size_t K>() {
      std::vector<std::array<double, K>> sub;
      for (const auto& row : rows) {
        std::array<double, K> s{};
        for (std::size_t k = 0; k < K; ++k) s[k] = row[used[k]];
        sub.push_back(s);
      }
      if (const auto beta = SolveLeastSquares<K>(sub, magnitude)) {
        std::array<double, 3> c{0.0, 0.0, 0.0};
        for (std::size_t k = 0; k < K; ++k) c[used[k]] = (*beta)[k];
        coefficients = c;
      }
    };
    if (used.size() == 1) solve.template operator()<1>();
    if (used.size() == 2) solve.template operator()<2>();
    if (used.size() == 3) solve.template operator()<3>();
    if (!coefficients) continue;
    if (std::any_of(coefficients->begin(), coefficients->end(), [](double c) { return c < 0.0; })) {
      continue;
    }
    double sse = 0.0;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const double fit = (*coefficients)[0] * rows[i][0] + (*coefficients)[1] * rows[i][1] +
                         (*coefficients)[2] * rows[i][2];
      sse += (magnitude[i] - fit) * (magnitude[i] - fit);
    }
    if (sse < best_sse) {
      best_sse = sse;
      best = *coefficients;
    }
  }
  return best;
}

struct ComponentFit {
  double mean_d = 0.0, mean_t = 0.0;
  double sigma_d = 0.0, sigma_t = 0.0, floor = 0.0;
  double residual_rms = 0.0;
  double consistency = 0.0;
};

ComponentFit FitComponent(const std::vector<MotionPair>& pairs, double (*y_of)(const MotionPair&),
                          double min_floor, double sigma_scale) {
  ComponentFit fit;
  const std::array<double, 2> mean = FitMean(pairs, y_of);
  fit.mean_d = mean[0];
  fit.mean_t = mean[1];
  std::vector<double> residual, magnitude;
  double sum2 = 0.0;
  for (const MotionPair& p : pairs) {
    const double r =
        y_of(p) - (mean[0] * p.odometry.distance_cells + mean[1] * p.odometry.turn_rad);
    residual.push_back(r);
    magnitude.push_back(std::fabs(r));
    sum2 += r * r;
  }
  const double n = static_cast<double>(pairs.size());
  fit.residual_rms = std::sqrt(sum2 / n);
  const std::array<double, 3> m = FitMagnitude(pairs, magnitude);
  fit.sigma_d = m[0] * kSigmaPerMeanAbs;
  fit.sigma_t = m[1] * kSigmaPerMeanAbs;
  fit.floor = std::max(m[2] * kSigmaPerMeanAbs, min_floor);
  double z2 = 0.0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const double sigma = std::max(fit.sigma_d * std::fabs(pairs[i].odometry.distance_cells) +
                                      fit.sigma_t * std::fabs(pairs[i].odometry.turn_rad),
                                  fit.floor);
    z2 += (residual[i] / sigma) * (residual[i] / sigma);
  }
  fit.consistency = std::sqrt(z2 / n);
  const double scale = std::max(fit.consistency, 1.0) * sigma_scale;
  fit.sigma_d *= scale;
  fit.sigma_t *= scale;
  fit.floor *= scale;
  return fit;
}

}  // namespace

std::vector<MotionPair> GatedMotionPairs(const std::vector<Pose2>& odometry,
                                         const std::vector<Pose2>& truth, double gate_distance_m,
                                         double gate_angle_rad, double cells_per_m) {
  if (odometry.size() != truth.size()) {
    throw std::invalid_argument("GatedMotionPairs: odometry and truth differ in length");
  }
  std::vector<MotionPair> pairs;
  if (odometry.empty()) return pairs;
  std::size_t last = 0;
  for (std::size_t i = 1; i < odometry.size(); ++i) {
    if (!PastGate(odometry[last], odometry[i], gate_distance_m, gate_angle_rad)) continue;
    pairs.push_back({ComputeOdometryIncrement(odometry[last], odometry[i], cells_per_m),
                     MotionBetween(truth[last], truth[i], cells_per_m)});
    last = i;
  }
  return pairs;
}

MotionFitResult FitMotionModel(const std::vector<MotionPair>& pairs,
                               const MotionFitOptions& options) {
  if (pairs.size() < 3) {
    throw std::invalid_argument("FitMotionModel: needs at least 3 pairs, got " +
                                std::to_string(pairs.size()));
  }
  const ComponentFit c = FitComponent(
      pairs, [](const MotionPair& p) { return p.truth.c_cells; }, options.min_floor_c_cells,
      options.sigma_scale);
  const ComponentFit d = FitComponent(
      pairs, [](const MotionPair& p) { return p.truth.d_cells; }, options.min_floor_d_cells,
      options.sigma_scale);
  const ComponentFit t = FitComponent(
      pairs, [](const MotionPair& p) { return p.truth.t_rad; }, options.min_floor_t_rad,
      options.sigma_scale);
  MotionFitResult result;
  result.pairs = pairs.size();
  MotionModelOptions& m = result.model;
  m.mean_c_d = c.mean_d;
  m.mean_c_t = c.mean_t;
  m.mean_d_d = d.mean_d;
  m.mean_d_t = d.mean_t;
  m.mean_t_d = t.mean_d;
  m.mean_t_t = t.mean_t;
  m.sigma_c_d = c.sigma_d;
  m.sigma_c_t = c.sigma_t;
  m.sigma_d_d = d.sigma_d;
  m.sigma_d_t = d.sigma_t;
  m.sigma_t_d = t.sigma_d;
  m.sigma_t_t = t.sigma_t;
  m.min_sigma_c_cells = c.floor;
  m.min_sigma_d_cells = d.floor;
  m.min_sigma_t_rad = t.floor;
  result.residual_rms = {c.residual_rms, d.residual_rms, t.residual_rms};
  result.consistency = {c.consistency, d.consistency, t.consistency};
  return result;
}

}  // namespace dpslam
