// `dpslam fit-motion LOG [--truth TRUTH.tum | --config SLAM.yaml ...] [--gate-m M] [--gate-rad R]
// [--inflate K] [-o FILE]`: fits the DP-SLAM motion model (DESIGN.md section 5) to a log and the
// robot's path and prints a YAML `motion:` block for a scenario's `slam:` block or `dpslam map
// --config`. The path is the ground truth with --truth; without, the log is mapped first as
// `dpslam map` maps it (the config's filter; by default the learning motion model over two
// passes, MotionLearnOptions::passes) and the SLAM path is the truth.

#include <fmt/core.h>

#include <filesystem>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "cli/command_line.hpp"
#include "cli/exit_codes.hpp"
#include "cli/filter_overrides.hpp"
#include "cli/map_job.hpp"
#include "cli/output_folder.hpp"
#include "cli/progress.hpp"
#include "cli/slam_config.hpp"
#include "cli/verbs.hpp"
#include "dpeval/trajectory_metrics.hpp"
#include "dpslam/error.hpp"
#include "dpslam/filter/motion_fit.hpp"
#include "dpslam/filter/slam_filter.hpp"
#include "dpslam/filter/slam_options.hpp"
#include "dpslam/io/atomic_file.hpp"
#include "dpslam/io/log_io.hpp"
#include "dpslam/io/trajectory_io.hpp"

namespace dpslam::cli {
namespace {

struct FitMotionArgs {
  std::string log;
  std::string truth;   // empty: fit against the SLAM path
  std::string config;  // the SLAM options of that mapping
  FilterOverrides overrides;
  FilterOptions gate;  // gate_distance_m, gate_angle_rad: the filter's defaults
  double cells_per_m = LaserModelOptions{}.cells_per_m;
  double inflate = 1.0;
  std::filesystem::path output;  // empty: stdout
  bool quiet = false;
};

// The odometry and the path (truth, or SLAM's) at every scan that has both.
struct PosePairs {
  std::vector<Pose2> odometry, path;
  std::size_t scans = 0, skipped = 0;
};

PosePairs AgainstTruth(const FitMotionArgs& args) {
  const Trajectory truth = ReadTum(args.truth);
  std::unique_ptr<LogReader> reader = OpenLog(args.log);
  PosePairs poses;
  ProgressLine progress("fit-motion", "scans", 0, args.quiet);
  progress.SetTotalFromLog(args.log, 0);
  while (std::optional<LaserScan> scan = NextScan(*reader)) {
    progress.Update(++poses.scans);
    const std::optional<Pose2> true_pose =
        scan->has_odometry ? dpeval::PoseAt(truth, scan->stamp.ipc_timestamp_s) : std::nullopt;
    if (!true_pose) {
      ++poses.skipped;
      continue;
    }
    poses.odometry.push_back(scan->odom_T_robot);
    poses.path.push_back(*true_pose);
  }
  progress.Finish();
  return poses;
}

// Maps the log as `dpslam map` does (MapLog: every pass; FilterOverrides' --max-scans too) and
// pairs SLAM's pose of each scan with its odometry.
PosePairs AgainstSlam(const FitMotionArgs& args, const SlamOptions& slam) {
  MapJobOptions job;
  job.log_path = args.log;
  job.slam = slam;
  job.max_scans = args.overrides.max_scans.value_or(0);
  job.quiet = args.quiet;
  MapJobResult result;
  const MappedLog mapped = MapLog(job, slam, result);
  PosesWithOdometry poses = WithOdometry(mapped.scans, mapped.filter->EstimatedPoses());
  return {std::move(poses.odometry), std::move(poses.path), mapped.scans.size(),
          poses.without_odometry};
}

int RunFitMotion(const FitMotionArgs& args) {
  RequireComplete(args.log);
  if (!args.truth.empty()) RequireComplete(args.truth);
  SlamOptions slam;
  if (!args.config.empty()) slam = LoadSlamConfig(args.config);
  args.overrides.ApplyTo(slam);
  if (const std::string problem = args.overrides.UsageProblem(slam); !problem.empty()) {
    fmt::print(stderr, "dpslam fit-motion: {}\n", problem);
    return kExitBadUsage;
  }
  const PosePairs poses = args.truth.empty() ? AgainstSlam(args, slam) : AgainstTruth(args);
  const std::size_t scans = poses.scans, skipped = poses.skipped;
  const std::vector<MotionPair> pairs =
      dpslam::GatedMotionPairs(poses.odometry, poses.path, args.gate.gate_distance_m,
                               args.gate.gate_angle_rad, args.cells_per_m);
  if (pairs.size() < 3) {
    throw InputError(
        args.log, 0, "scans",
        fmt::format("only {} gated steps with odometry and a path; need 3", pairs.size()));
  }
  dpslam::MotionFitOptions options;
  options.sigma_scale = args.inflate;
  const dpslam::MotionFitResult fit = dpslam::FitMotionModel(pairs, options);
  const MotionModelOptions& m = fit.model;
  std::string text;
  const auto out = std::back_inserter(text);
  if (args.truth.empty()) {
    fmt::format_to(out, "# dpslam fit-motion {}: against the SLAM path ({} filter{})\n", args.log,
                   FilterModeName(slam.filter.mode),
                   args.config.empty() ? "" : ", config " + args.config);
  } else {
    fmt::format_to(out, "# dpslam fit-motion {} --truth {}\n", args.log, args.truth);
  }
  fmt::format_to(out,
                 "# {} steps from {} scans ({} without odometry or path), gate {} m / {} rad,\n"
                 "# {} cells per m, deviations and floors x {}\n",
                 fit.pairs, scans, skipped, args.gate.gate_distance_m, args.gate.gate_angle_rad,
                 args.cells_per_m, args.inflate);
  fmt::format_to(out,
                 "# residual RMS after the means: C {:.4g} cells, D {:.4g} cells, T {:.4g} rad;\n"
                 "# RMS of residual/sigma before scaling: C {:.3g}, D {:.3g}, T {:.3g}\n",
                 fit.residual_rms.c_cells, fit.residual_rms.d_cells, fit.residual_rms.t_rad,
                 fit.consistency.c_cells, fit.consistency.d_cells, fit.consistency.t_rad);
  fmt::format_to(out, "motion:\n");
  const std::pair<const char*, double> keys[] = {{"mean_c_d", m.mean_c_d},
                                                 {"mean_c_t", m.mean_c_t},
                                                 {"mean_d_d", m.mean_d_d},
                                                 {"mean_d_t", m.mean_d_t},
                                                 {"mean_t_d", m.mean_t_d},
                                                 {"mean_t_t", m.mean_t_t},
                                                 {"sigma_c_d", m.sigma_c_d},
                                                 {"sigma_c_t", m.sigma_c_t},
                                                 {"sigma_d_d", m.sigma_d_d},
                                                 {"sigma_d_t", m.sigma_d_t},
                                                 {"sigma_t_d", m.sigma_t_d},
                                                 {"sigma_t_t", m.sigma_t_t},
                                                 {"min_sigma_c_cells", m.min_sigma_c_cells},
                                                 {"min_sigma_d_cells", m.min_sigma_d_cells},
                                                 {"min_sigma_t_rad", m.min_sigma_t_rad}};
  for (const auto& [key, value] : keys) fmt::format_to(out, "  {}: {:.5g}\n", key, value);
  if (args.output.empty()) {
    fmt::print("{}", text);
  } else {
    WriteFileAtomically(args.output, text);
  }
  return kExitOk;
}

}  // namespace

VerbMain AddFitMotionVerb(CLI::App& app) {
  auto args = std::make_shared<FitMotionArgs>();
  CLI::App* command = AddVerb(
      app, "fit-motion",
      "Fit the motion model (means linear in d and t, deviations linear in |d| and |t| with "
      "floors) to a log and its ground truth, or without --truth to the path DP-SLAM maps from "
      "the log; prints a YAML motion: block",
      "dpslam fit-motion out/x/log.clf --truth out/x/truth.tum -o motion.yaml");
  command->add_option("log", args->log, "log (CARMEN or native, .gz allowed)")
      ->required()
      ->type_name("LOG");
  command
      ->add_option("--truth", args->truth,
                   WithDefault("ground-truth trajectory (TUM), e.g. truth.tum",
                               "none: map the log and fit against the SLAM path"))
      ->type_name("FILE");
  command
      ->add_option("--config", args->config,
                   WithDefault("SLAM options YAML of the mapping without --truth",
                               "none: the defaults of slam_options.hpp"))
      ->type_name("SLAM.yaml");
  args->overrides.AddTo(*command, "the config");
  AddNumber(*command, "--gate-m", args->gate.gate_distance_m,
            "process a scan after this much odometry motion, metres", "M", NumberAbove(0.0, true),
            "filter.gate_distance_m");
  AddNumber(*command, "--gate-rad", args->gate.gate_angle_rad,
            "... or this much odometry turn, radians", "RAD", NumberAbove(0.0, true),
            "filter.gate_angle_rad");
  AddNumber(*command, "--cells-per-m", args->cells_per_m, "grid resolution", "N",
            NumberAbove(0.0, false), "laser.cells_per_m");
  AddNumber(*command, "--inflate", args->inflate,
            "multiply the fitted deviations and floors by this", "K", NumberAbove(0.0, false));
  AddOutputFile(*command, args->output, "write the motion: block to this file", "stdout");
  AddQuiet(*command, args->quiet, "no progress line");
  return [args] { return RunFitMotion(*args); };
}

}  // namespace dpslam::cli
