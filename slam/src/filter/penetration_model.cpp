#include "dpslam/filter/penetration_model.hpp"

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

std::vector<Beam> PrepareBeams(const LaserScan& scan, const LaserModelOptions& options) {
  std::vector<Beam> beams;
  const double max_cells = options.max_range_m * options.cells_per_m;
  for (std::size_t i = 0; i < scan.size() && beams.size() < options.max_beams;
       i += options.beam_stride) {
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
