#include "dpslam/filter/penetration_model.hpp"

#include <algorithm>

namespace dpslam {

BeamModel::BeamModel(const LaserModelOptions& options)
    : cells_per_m(options.cells_per_m),
      variance_cells2(options.sigma_m * options.cells_per_m * options.sigma_m *
                      options.cells_per_m),
      max_range_cells(options.max_range_m * options.cells_per_m),
      prior_rate_per_cell(1.0 / (options.prior_stop_distance_m * options.cells_per_m)),
      prior_distance_cells(options.prior_distance_cells),
      trace_past_cells(options.trace_past_cells),
      error_cutoff_cells(options.error_cutoff_cells),
      floor(std::exp(-options.floor_exponent / variance_cells2)),
      cheap_before_cells(options.cheap_before_cells),
      cheap_after_cells(options.cheap_after_cells),
      score_at_cell_exit(options.score_at_cell_exit) {}

ResolvedLaserSigma ResolveLaserSigma(const LaserModelOptions& options, LaserMessageKind kind) {
  if (options.sigma_source == LaserSigmaSource::kGiven) return {options.sigma_m, "given"};
  if (kind == LaserMessageKind::kNative) {
    return {LaserModelOptions{}.sigma_m, "duke (DP-SLAM native log)"};
  }
  static_assert(kOtherLogSigmaNoise_m == 0.02, "the source below names the noise");
  return {kOtherLogSigmaNoise_m + 1.0 / options.cells_per_m, "laser noise 0.02 m + 1 cell"};
}

BeamSelection SelectBeams(std::size_t scan_beams, const LaserModelOptions& options) {
  BeamSelection selection;
  selection.scan_beams = scan_beams;
  if (scan_beams == 0) return selection;
  // A stride s leaves floor((n - 1) / s) + 1 beams, at most max_beams + 1 exactly when
  // s > (n - 1) / (max_beams + 1); one beam past max_beams is left out at the end.
  const std::size_t span = scan_beams - 1;
  const std::size_t needed = span / (options.max_beams + 1) + 1;
  selection.stride = std::max<std::size_t>({options.beam_stride, needed, 1});
  const std::size_t at_stride = span / selection.stride + 1;
  selection.count = std::min(at_stride, options.max_beams);
  if (selection.count < at_stride || (needed > 1 && needed >= options.beam_stride)) {
    selection.reason = BeamSelection::Reason::kMaxBeams;
  } else if (options.beam_stride > 1) {
    selection.reason = BeamSelection::Reason::kStride;
  }
  return selection;
}

const char* BeamSelectionReasonName(BeamSelection::Reason reason) {
  switch (reason) {
    case BeamSelection::Reason::kAll:
      return "all";
    case BeamSelection::Reason::kStride:
      return "beam_stride";
    case BeamSelection::Reason::kMaxBeams:
      return "max_beams";
  }
  return "all";
}

std::vector<Beam> PrepareBeams(const LaserScan& scan, const LaserModelOptions& options) {
  const BeamSelection selection = SelectBeams(scan.size(), options);
  std::vector<Beam> beams;
  beams.reserve(selection.count);
  const double max_cells = options.max_range_m * options.cells_per_m;
  for (std::size_t k = 0; k < selection.count; ++k) {
    const std::size_t i = selection.first + k * selection.stride;
    Beam beam;
    beam.angle_rad = scan.BeamAngle(i);
    const double r = scan.ranges_m[i];
    if (scan.IsNoReturn(i) || r >= options.max_range_m) {
      beam.range_cells = max_cells;
      beam.no_return = true;
    } else {
      beam.range_cells = r * options.cells_per_m;
    }
    beams.push_back(beam);
  }
  return beams;
}

}  // namespace dpslam
