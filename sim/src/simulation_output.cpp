#include "dpsim/simulation_output.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "dpsim/simulator.hpp"
#include "dpslam/io/atomic_file.hpp"
#include "dpslam/io/log_io.hpp"
#include "dpslam/io/occupancy_image_io.hpp"
#include "format.hpp"

namespace dpsim {
namespace {

using internal::FormatNumber;

// Cell coordinates (OpenCV: x = column, y = row from the top) with 4 fractional bits.
constexpr int kShift = 4;
constexpr double kSubPixels = 1 << kShift;

struct Raster {
  cv::Mat image;
  double resolution_m;
  double origin_x_m;
  double origin_y_m;

  cv::Point ToPixel(Point2 p) const {
    const double col = (p.x - origin_x_m) / resolution_m;
    const double row = image.rows - (p.y - origin_y_m) / resolution_m;
    return {static_cast<int>(std::lround(col * kSubPixels - 0.5 * kSubPixels)),
            static_cast<int>(std::lround(row * kSubPixels - 0.5 * kSubPixels))};
  }
};

}  // namespace

dpslam::OccupancyImage RasteriseWorld(const World& world, double resolution_m, Point2 start) {
  const RasterGrid grid = WorldRasterGrid(world, resolution_m);
  Raster raster;
  raster.resolution_m = resolution_m;
  raster.origin_x_m = grid.origin_x_m;
  raster.origin_y_m = grid.origin_y_m;
  const int cols = static_cast<int>(grid.cols);
  const int rows = static_cast<int>(grid.rows);
  raster.image = cv::Mat(rows, cols, CV_8U, cv::Scalar(dpslam::OccupancyImage::kUnknown));
  const cv::Scalar occupied(dpslam::OccupancyImage::kOccupied);

  // Occupied pixels of an image layer, sampled at each raster cell's centre.
  if (world.image) {
    for (int row = 0; row < rows; ++row) {
      for (int col = 0; col < cols; ++col) {
        const Point2 centre{raster.origin_x_m + (col + 0.5) * resolution_m,
                            raster.origin_y_m + (rows - row - 0.5) * resolution_m};
        if (world.image->Occupied(centre)) raster.image.at<std::uint8_t>(row, col) = 0;
      }
    }
  }
  // Walls and closed doors as lines (image outlines are already drawn through the image's pixels).
  World lines_only;
  lines_only.walls = world.walls;
  lines_only.doors = world.doors;
  for (const Segment& seg : WallSegments(lines_only)) {
    cv::line(raster.image, raster.ToPixel(seg.a), raster.ToPixel(seg.b), occupied, 1, cv::LINE_8, kShift);
  }
  for (const BoxObstacle& box : world.boxes) {
    std::vector<cv::Point> corners;
    for (Point2 p : BoxCorners(box)) corners.push_back(raster.ToPixel(p));
    cv::fillConvexPoly(raster.image, corners, occupied, cv::LINE_8, kShift);
    cv::polylines(raster.image, std::vector<std::vector<cv::Point>>{corners}, true, occupied, 1, cv::LINE_8, kShift);
  }
  for (const CircleObstacle& circle : world.circles) {
    cv::circle(raster.image, raster.ToPixel(circle.center),
               static_cast<int>(std::lround(circle.radius_m / resolution_m * kSubPixels)), occupied,
               cv::FILLED, cv::LINE_8, kShift);
  }
  // The free space the robot can reach, 4-connected so that it never leaks through a wall line.
  const int start_col = static_cast<int>(std::floor((start.x - raster.origin_x_m) / resolution_m));
  const int start_row = rows - 1 - static_cast<int>(std::floor((start.y - raster.origin_y_m) / resolution_m));
  if (start_col >= 0 && start_row >= 0 && start_col < cols && start_row < rows &&
      raster.image.at<std::uint8_t>(start_row, start_col) == dpslam::OccupancyImage::kUnknown) {
    cv::floodFill(raster.image, cv::Point(start_col, start_row),
                  cv::Scalar(dpslam::OccupancyImage::kFree), nullptr, cv::Scalar(0), cv::Scalar(0), 4);
  }

  dpslam::OccupancyImage out;
  out.width = cols;
  out.height = rows;
  out.resolution_m = resolution_m;
  out.origin_x_m = raster.origin_x_m;
  out.origin_y_m = raster.origin_y_m;
  out.pixels.assign(raster.image.datastart, raster.image.dataend);
  return out;
}

std::vector<dpslam::Relation> TruthRelations(const dpslam::Trajectory& truth, double spacing_m,
                                             double revisit_radius_m, double revisit_min_travel_m) {
  std::vector<dpslam::Relation> relations;
  if (truth.empty()) return relations;
  // Anchors: the first scan after every spacing_m of travel; travel[i] = distance at anchor i.
  std::vector<std::size_t> anchors{0};
  std::vector<double> travel{0.0};
  double distance = 0.0;
  double since_anchor = 0.0;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const double step = std::hypot(truth[i].pose.x - truth[i - 1].pose.x, truth[i].pose.y - truth[i - 1].pose.y);
    distance += step;
    since_anchor += step;
    if (since_anchor >= spacing_m) {
      anchors.push_back(i);
      travel.push_back(distance);
      since_anchor = 0.0;
    }
  }
  auto relate = [&](std::size_t a, std::size_t b) {
    relations.push_back({truth[a].timestamp_s, truth[b].timestamp_s,
                         dpslam::Between(truth[a].pose, truth[b].pose)});
  };
  for (std::size_t k = 1; k < anchors.size(); ++k) relate(anchors[k - 1], anchors[k]);
  for (std::size_t k = 1; k < anchors.size(); ++k) {
    const dpslam::Pose2& here = truth[anchors[k]].pose;
    for (std::size_t j = 0; j < k; ++j) {
      if (travel[k] - travel[j] < revisit_min_travel_m) break;
      const dpslam::Pose2& there = truth[anchors[j]].pose;
      if (std::hypot(here.x - there.x, here.y - there.y) <= revisit_radius_m) {
        relate(anchors[j], anchors[k]);
        break;
      }
    }
  }
  return relations;
}

SimulationSummary WriteSimulation(const Scenario& scenario, std::uint64_t seed,
                                  const std::filesystem::path& out_dir,
                                  const SimulationProgress& progress) {
  std::filesystem::create_directories(out_dir);
  Simulator simulator(scenario, seed);
  SimulationSummary summary;
  dpslam::Trajectory truth;
  dpslam::Trajectory odometry;
  std::vector<SimEvent> events;

  dpslam::AtomicOutputFile log_file(out_dir / "log.clf");
  dpslam::CarmenWriter writer(log_file.stream());
  writer.WriteComment("dpsim simulation of scenario " + scenario.name + ", seed " + std::to_string(seed));
  for (const dpslam::ParamRecord& param : simulator.Params()) writer.Write(param);

  SimulationSink sink;
  sink.on_odometry = [&](const dpslam::OdometryReading& reading) {
    writer.Write(reading);
    ++summary.odometry_readings;
  };
  sink.on_scan = [&](const dpslam::LaserScan& scan, const dpslam::TruePoseReading& true_pose) {
    writer.Write(scan);
    writer.Write(true_pose);
    truth.push_back({scan.stamp.ipc_timestamp_s, true_pose.world_T_robot});
    odometry.push_back({scan.stamp.ipc_timestamp_s, scan.odom_T_robot});
    ++summary.scans;
  };
  sink.on_event = [&](const SimEvent& event) { events.push_back(event); };
  const double total_s = ExpectedDuration(scenario);
  std::size_t steps = 0;
  while (simulator.Step(sink)) {
    if (progress && ++steps % 1000 == 0) progress(simulator.time_s(), total_s);
  }
  if (progress) progress(simulator.time_s(), total_s);
  log_file.Commit();
  summary.simulated_s = simulator.time_s();
  summary.distance_m = simulator.distance_m();
  summary.route_completed = simulator.route_completed();

  auto write_text = [&](const char* name, auto&& fill) {
    std::ostringstream text;
    fill(text);
    dpslam::WriteFileAtomically(out_dir / name, text.str());
  };
  write_text("truth.tum", [&](std::ostream& out) { dpslam::WriteTum(out, truth); });
  write_text("odometry.tum", [&](std::ostream& out) { dpslam::WriteTum(out, odometry); });
  write_text("truth.relations",
             [&](std::ostream& out) { dpslam::WriteRelations(out, TruthRelations(truth)); });
  // A contact is reported when it ends, stamped with its start: order by time.
  std::stable_sort(events.begin(), events.end(),
                   [](const SimEvent& a, const SimEvent& b) { return a.time_s < b.time_s; });
  summary.events = events.size();
  write_text("events.csv", [&](std::ostream& out) {
    out << "time_s,kind,magnitude,random,detail\n";
    for (const SimEvent& event : events) {
      out << FormatNumber(event.time_s) << ',' << event.kind << ',' << FormatNumber(event.magnitude)
          << ',' << (event.random ? 1 : 0) << ',' << event.detail << '\n';
    }
  });
  const Pose2 start = StartPose(scenario);
  dpslam::WriteOccupancyImage(RasteriseWorld(scenario.world, scenario.map_resolution_m, {start.x, start.y}),
                              out_dir / "world.pgm", out_dir / "world.yaml");
  dpslam::WriteFileAtomically(out_dir / "scenario.yaml", ScenarioToYaml(scenario, seed));
  return summary;
}

}  // namespace dpsim
