// `dpslam info LOG [--json] [-o FILE]`: what a log holds (DESIGN.md sections 2 and 3).

#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/command_line.hpp"
#include "cli/exit_codes.hpp"
#include "cli/output_folder.hpp"
#include "cli/progress.hpp"
#include "cli/slam_config.hpp"
#include "cli/verbs.hpp"
#include "dpslam/io/atomic_file.hpp"
#include "dpslam/io/log_summary.hpp"

namespace dpslam::cli {
namespace {

struct InfoOptions {
  std::string log;
  std::string format = "auto";
  std::filesystem::path output;  // empty: stdout
  bool json = false;
  bool quiet = false;
  bool ignore_timestamps = false;
};

LogFormat ParseFormat(const std::string& name) {
  if (name == "carmen") return LogFormat::kCarmen;
  if (name == "native") return LogFormat::kNative;
  return LogFormat::kAuto;
}

std::string FormatMounting(const Pose2& mounting) {
  return fmt::format("x {:.3f} m, y {:.3f} m, yaw {:.2f} deg", mounting.x, mounting.y,
                     mounting.theta * 180.0 / 3.14159265358979323846);
}

// The laser mounting per source (log_io.hpp), one entry a source.
std::vector<std::string> MountingLines(const LogSummary& s) {
  std::vector<std::string> lines;
  for (const auto& [source, count] : s.scans_by_mounting) {
    if (source == MountingSource::kNativeDefault) {
      lines.push_back(
          fmt::format("{} ({} scans): the log states none; the filter's "
                      "laser.laser_x_m/_y_m/_yaw_rad apply (0.40 m ahead by default, "
                      "the Duke robot)",
                      MountingSourceName(source), count));
    } else {
      lines.push_back(fmt::format("{} ({} scans): {}", MountingSourceName(source), count,
                                  FormatMounting(s.first_mounting.at(source))));
    }
  }
  return lines;
}

// What is wrong with the time stamps, or "" when nothing is.
std::string StampProblems(const LogSummary& s) {
  std::string text;
  if (s.stats.zero_timestamps > 0) {
    text += fmt::format("{} stamped 0 (not stamped)", s.stats.zero_timestamps);
  }
  if (s.stats.backward_timestamps > 0) {
    if (!text.empty()) text += "; ";
    text +=
        fmt::format("{} go back by more than {:g} s within their stream (largest step {:g} s)",
                    s.stats.backward_timestamps, kLogTimeTolerance_s, s.stats.max_backward_step_s);
  }
  return text;
}

std::string Counts(const std::map<std::string, std::size_t>& counts) {
  if (counts.empty()) return "none";
  std::string text;
  for (const auto& [name, count] : counts) {
    if (!text.empty()) text += ", ";
    text += fmt::format("{} {}", name, count);
  }
  return text;
}

// The laser sigma a run with the default options uses on this log (ResolveLaserSigma).
ResolvedLaserSigma DefaultLaserSigma(const LogSummary& s) {
  return ResolveLaserSigma(LaserModelOptions{}, s.format == LogFormat::kNative
                                                    ? LaserMessageKind::kNative
                                                    : LaserMessageKind::kFlaser);
}

nlohmann::json ToJson(const LogSummary& s) {
  nlohmann::json beams = nlohmann::json::object();
  nlohmann::json used = nlohmann::json::array();
  const LaserModelOptions defaults;
  for (const auto& [n, count] : s.scans_by_beam_count) {
    beams[std::to_string(n)] = count;
    used.push_back(BeamSelectionToJson(SelectBeams(n, defaults), defaults));
  }
  nlohmann::json j = {
      {"path", s.path.string()},
      {"format", LogFormatName(s.format)},
      {"gzipped", s.gzipped},
      {"lines", s.stats.lines},
      {"comment_lines", s.stats.comment_lines},
      {"blank_lines", s.stats.blank_lines},
      {"message_counts", s.stats.message_counts},
      {"skipped_counts", s.stats.skipped_counts},
      {"scans", s.stats.scans},
      {"scans_by_beam_count", beams},
      {"beams_used_by_default", used},
      {"laser_sigma_by_default",
       {{"sigma_m", DefaultLaserSigma(s).sigma_m}, {"source", DefaultLaserSigma(s).source}}},
      {"scans_with_odometry", s.scans_with_odometry},
      {"true_poses", s.true_poses},
      {"readings", s.stats.readings},
      {"no_return_readings", s.stats.no_return_readings},
      {"no_return_share", s.no_return_share()},
      {"has_timestamps", s.has_timestamps},
      {"odometry_source", OdometrySourceName(s.odometry_source)},
      {"odometry_poses", s.odometry_poses},
      {"zero_timestamps", s.stats.zero_timestamps},
      {"backward_timestamps", s.stats.backward_timestamps},
      {"max_backward_step_s", s.stats.max_backward_step_s},
  };
  nlohmann::json mounting = nlohmann::json::object();
  for (const auto& [source, count] : s.scans_by_mounting) {
    const Pose2& m = s.first_mounting.at(source);
    mounting[MountingSourceName(source)] = {
        {"scans", count}, {"x_m", m.x}, {"y_m", m.y}, {"yaw_rad", m.theta}};
  }
  j["mounting"] = mounting;
  if (s.stats.scans > 0) {
    j["fov_deg"] = {{"min", s.min_fov_deg}, {"max", s.max_fov_deg}};
    j["max_range_m"] = {{"min", s.min_max_range_m},
                        {"max", s.max_max_range_m},
                        {"assumed", s.max_range_assumed()},
                        {"scans_assumed", s.scans_with_assumed_max_range}};
    j["likely_no_return"] = nullptr;
    if (s.likely_no_return) {
      j["likely_no_return"] = {{"range_m", s.likely_no_return->range_m},
                               {"readings", s.likely_no_return->readings}};
    }
  }
  if (s.has_timestamps) {
    j["first_timestamp_s"] = s.first_timestamp_s;
    j["last_timestamp_s"] = s.last_timestamp_s;
    j["duration_s"] = s.duration_s();
  }
  if (s.odometry_poses > 0) {
    j["odometry_path_m"] = s.odometry_path_m;
    j["odometry_bounding_box_m"] = {{"min_x", s.odometry_min_x_m},
                                    {"max_x", s.odometry_max_x_m},
                                    {"min_y", s.odometry_min_y_m},
                                    {"max_y", s.odometry_max_y_m}};
  }
  return j;
}

// How the max range was known: "" when every scan states it.
std::string MaxRangeSource(const LogSummary& s) {
  if (!s.max_range_assumed()) return "";
  if (s.format == LogFormat::kNative) return " (assumed: the DP-SLAM native format's convention)";
  const std::string scans =
      s.scans_with_assumed_max_range == s.stats.scans
          ? "every scan"
          : fmt::format("{} of {} scans", s.scans_with_assumed_max_range, s.stats.scans);
  return fmt::format(" (assumed for {}: no PARAM {} before them)", scans, kParamFrontLaserMaxRange);
}

std::string Range(double lo, double hi, const char* format) {
  const std::string a = fmt::format(fmt::runtime(format), lo);
  const std::string b = fmt::format(fmt::runtime(format), hi);
  return a == b ? a : a + " to " + b;
}

std::string FormatText(const LogSummary& s) {
  std::string text;
  const auto out = std::back_inserter(text);
  fmt::format_to(out, "log:             {}\n", s.path.string());
  fmt::format_to(out, "format:          {}{}\n", LogFormatName(s.format),
                 s.gzipped ? " (gzipped)" : "");
  fmt::format_to(out, "lines:           {} ({} comment, {} blank)\n", s.stats.lines,
                 s.stats.comment_lines, s.stats.blank_lines);
  fmt::format_to(out, "messages:        {}\n", Counts(s.stats.message_counts));
  fmt::format_to(out, "skipped:         {}\n", Counts(s.stats.skipped_counts));
  fmt::format_to(out, "scans:           {} ({} with odometry)\n", s.stats.scans,
                 s.scans_with_odometry);
  if (s.stats.scans > 0) {
    std::string beams;
    if (s.scans_by_beam_count.size() == 1) {
      beams = std::to_string(s.scans_by_beam_count.begin()->first);
    } else {
      for (const auto& [n, count] : s.scans_by_beam_count) {
        if (!beams.empty()) beams += ", ";
        beams += fmt::format("{} ({} scans)", n, count);
      }
    }
    fmt::format_to(out, "beams per scan:  {}\n", beams);
    const LaserModelOptions defaults;
    for (const auto& [n, count] : s.scans_by_beam_count) {
      fmt::format_to(out, "beams used:      {} (default laser options)\n",
                     DescribeBeamSelection(SelectBeams(n, defaults), defaults));
    }
    const ResolvedLaserSigma sigma = DefaultLaserSigma(s);
    fmt::format_to(out, "laser sigma:     {:.3f} m ({}; default laser options)\n", sigma.sigma_m,
                   sigma.source);
    fmt::format_to(out, "field of view:   {} deg (first to last beam)\n",
                   Range(s.min_fov_deg, s.max_fov_deg, "{:.2f}"));
    fmt::format_to(out, "max range:       {} m{}\n",
                   Range(s.min_max_range_m, s.max_max_range_m, "{:g}"), MaxRangeSource(s));
    fmt::format_to(out,
                   "readings:        {}, no return {} ({:.2f} %: NaN, inf, <= 0 or >= max range)\n",
                   s.stats.readings, s.stats.no_return_readings, 100.0 * s.no_return_share());
    if (s.likely_no_return) {
      const LogSummary::ReadingPile& pile = *s.likely_no_return;
      fmt::format_to(out,
                     "likely no return: {} readings at exactly {:.2f} m, at the top of the "
                     "ranges: most likely the laser's no-return value, counted here as returns "
                     "(a PARAM {} {:g} would make them no return)\n",
                     pile.readings, pile.range_m, kParamFrontLaserMaxRange, pile.range_m);
    }
  }
  for (const std::string& line : MountingLines(s)) {
    fmt::format_to(out, "laser mounting:  {}\n", line);
  }
  if (s.has_timestamps) {
    fmt::format_to(out, "duration:        {:.3f} s (ipc timestamps {:.6f} to {:.6f})\n",
                   s.duration_s(), s.first_timestamp_s, s.last_timestamp_s);
  } else {
    fmt::format_to(out, "duration:        no timestamps{}\n",
                   s.format == LogFormat::kCarmen ? " (ignored: records in file order, scans "
                                                    "stamped by their index)"
                                                  : "");
  }
  if (const std::string problems = StampProblems(s); !problems.empty()) {
    fmt::format_to(out, "time stamps:     {}\n", problems);
  }
  if (s.true_poses > 0) fmt::format_to(out, "true poses:      {}\n", s.true_poses);
  if (s.odometry_poses > 0) {
    fmt::format_to(out, "odometry path:   {:.2f} m (from the {}, {} poses)\n", s.odometry_path_m,
                   OdometrySourceName(s.odometry_source), s.odometry_poses);
    fmt::format_to(
        out, "odometry box:    x {:.2f} to {:.2f} m, y {:.2f} to {:.2f} m ({:.2f} m x {:.2f} m)\n",
        s.odometry_min_x_m, s.odometry_max_x_m, s.odometry_min_y_m, s.odometry_max_y_m,
        s.odometry_max_x_m - s.odometry_min_x_m, s.odometry_max_y_m - s.odometry_min_y_m);
  } else {
    fmt::format_to(out, "odometry:        none\n");
  }
  return text;
}

}  // namespace

VerbMain AddInfoVerb(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* command = AddVerb(
      app, "info", "Summarise a log: message counts, scans, beams, range, duration, odometry path",
      "dpslam info ../shared/data/dpslam/loop5.log --json -o loop5_info.json");
  command->add_option("LOG", options->log, "CARMEN (.clf/.log, maybe gzipped) or DP-SLAM log")
      ->required();
  command
      ->add_option("--format", options->format,
                   WithDefault("log format: auto, carmen or native", "auto, from the content"))
      ->type_name("FORMAT")
      ->check(CLI::IsMember({"auto", "carmen", "native"}).description(""));
  command->add_flag("--json", options->json, "print the summary as JSON");
  AddOutputFile(*command, options->output, "write the summary to this file", "stdout");
  AddQuiet(*command, options->quiet, "no progress line");
  command->add_flag("--ignore-timestamps", options->ignore_timestamps,
                    "read the records in file order and count what is wrong with their time "
                    "stamps instead of refusing them (zero, garbage or going backwards)");
  return [options] {
    RequireComplete(options->log);
    ProgressLine progress("info", "scans", 0, options->quiet);
    progress.SetTotalFromLog(options->log, 0);
    LogReadOptions read;
    read.format = ParseFormat(options->format);
    read.ignore_timestamps = options->ignore_timestamps;
    const LogSummary summary = SummarizeLog(
        options->log, read, [&progress](std::size_t scans) { progress.Update(scans); });
    progress.Finish();
    const std::string text = options->json ? ToJson(summary).dump(2) + "\n" : FormatText(summary);
    if (options->output.empty()) {
      fmt::print("{}", text);
    } else {
      WriteFileAtomically(options->output, text);
    }
    return kExitOk;
  };
}

}  // namespace dpslam::cli
