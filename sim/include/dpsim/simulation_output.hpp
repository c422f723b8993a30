#pragma once
// The output folder of `dpslam simulate` (DESIGN.md section 2): log.clf, truth.tum,
// odometry.tum, events.csv, world.pgm + world.yaml, truth.relations, scenario.yaml.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "dpsim/scenario.hpp"
#include "dpslam/occupancy_image.hpp"
#include "dpslam/io/trajectory_io.hpp"

namespace dpsim {

struct SimulationSummary {
  double simulated_s = 0.0;
  double distance_m = 0.0;  // true path length
  std::size_t scans = 0;
  std::size_t odometry_readings = 0;
  std::size_t events = 0;
  bool route_completed = true;  // false when the robot got stuck and the run was cut off
};

// Called now and then with simulated seconds done and expected in total (0 when unknown).
using SimulationProgress = std::function<void(double done_s, double total_s)>;

// Runs the scenario with `seed` and writes every output file into `out_dir` (created if needed),
// each atomically. events.csv has the header `time_s,kind,magnitude,random,detail`.
SimulationSummary WriteSimulation(const Scenario& scenario, std::uint64_t seed,
                                  const std::filesystem::path& out_dir,
                                  const SimulationProgress& progress = {});

// The static world rasterised at `resolution_m` (people excluded): walls, boxes, circles and
// occupied image pixels 0, the free space reachable from `start` 254, the rest 205. The image
// covers the world's bounds plus a 1 m margin.
dpslam::OccupancyImage RasteriseWorld(const World& world, double resolution_m, Point2 start);

// Ground-truth relations between scan times (Kümmerle et al. 2009): one between consecutive
// anchors, an anchor being the first scan after every `spacing_m` of true travel; and, for
// each anchor, one to the earliest anchor within `revisit_radius_m` that lies at least
// `revisit_min_travel_m` of travel earlier (a loop-closure relation).
std::vector<dpslam::Relation> TruthRelations(const dpslam::Trajectory& truth,
                                             double spacing_m = 1.0,
                                             double revisit_radius_m = 1.0,
                                             double revisit_min_travel_m = 10.0);

}  // namespace dpsim
