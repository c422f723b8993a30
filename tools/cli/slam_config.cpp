#include "cli/slam_config.hpp"

#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "dpsim/yaml_file.hpp"
#include "dpslam/error.hpp"

namespace dpslam::cli {
namespace {

// One option: where it lives in the YAML, how to read it and how to report it.
struct Field {
  std::string section;
  std::string key;
  std::function<void(SlamOptions&, const YAML::Node&)> parse;
  std::function<nlohmann::json(const SlamOptions&)> to_json;
};

// A count written as 12, 1e3 or 2.0; a fraction, a negative or a non-number is refused (the
// range is Validate's).
std::uint64_t ParseCount(const YAML::Node& node) {
  try {
    const auto value = node.as<long long>();
    if (value < 0) throw std::invalid_argument("must not be negative");
    return static_cast<std::uint64_t>(value);
  } catch (const YAML::Exception&) {
  }
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument("must be a whole number, not '" + node.Scalar() + "'");
  }
  if (!(value >= 0.0) || value != std::floor(value)) {
    throw std::invalid_argument("must be a whole number, not '" + node.Scalar() + "'");
  }
  if (value > 1e18)
    throw std::invalid_argument(node.Scalar() + " is far outside the allowed range");
  return static_cast<std::uint64_t>(value);
}

// Reads one value of type T from a scalar; std::invalid_argument says what is wrong with it
// (the range is Validate's).
template <class T>
T ParseValue(const YAML::Node& node) {
  if (!node.IsScalar()) throw std::invalid_argument("must be a single value, not a list or map");
  const std::string text = node.Scalar();
  if constexpr (std::is_same_v<T, FilterMode>) {
    if (text != "flat" && text != "hierarchical") {
      throw std::invalid_argument("must be flat or hierarchical, not '" + text + "'");
    }
    return text == "flat" ? FilterMode::kFlat : FilterMode::kHierarchical;
  } else if constexpr (std::is_same_v<T, MotionPrior>) {
    for (MotionPrior p : {MotionPrior::kByLogFormat, MotionPrior::kDuke, MotionPrior::kUnbiased,
                          MotionPrior::kGiven}) {
      if (text == MotionPriorName(p)) return p;
    }
    throw std::invalid_argument("must be auto, duke, unbiased or given, not '" + text + "'");
  } else if constexpr (std::is_same_v<T, LaserSigmaSource>) {
    for (LaserSigmaSource s : {LaserSigmaSource::kByLogFormat, LaserSigmaSource::kGiven}) {
      if (text == LaserSigmaSourceName(s)) return s;
    }
    throw std::invalid_argument("must be auto or given, not '" + text + "'");
  } else if constexpr (std::is_same_v<T, LearnMode>) {
    if (text == "auto") return LearnMode::kAuto;
    if (text == "true") return LearnMode::kOn;
    if (text == "false") return LearnMode::kOff;
    throw std::invalid_argument("must be true, false or auto, not '" + text + "'");
  } else if constexpr (std::is_same_v<T, std::size_t> || std::is_same_v<T, std::uint64_t>) {
    return static_cast<T>(ParseCount(node));
  } else if constexpr (std::is_same_v<T, bool>) {
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      throw std::invalid_argument("must be true or false, not '" + text + "'");
    }
  } else {
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      throw std::invalid_argument("must be a number, not '" + text + "'");
    }
  }
}

template <class T>
nlohmann::json ValueToJson(const T& value) {
  if constexpr (std::is_same_v<T, FilterMode>) {
    return FilterModeName(value);
  } else if constexpr (std::is_same_v<T, MotionPrior>) {
    return MotionPriorName(value);
  } else if constexpr (std::is_same_v<T, LaserSigmaSource>) {
    return LaserSigmaSourceName(value);
  } else if constexpr (std::is_same_v<T, LearnMode>) {
    return LearnModeName(value);
  } else {
    return value;
  }
}

// A field whose value `access` finds in the options.
template <class T, class Access>
Field MakeFieldAt(const char* section_name, const char* key, Access access) {
  Field field;
  field.section = section_name;
  field.key = key;
  field.parse = [access](SlamOptions& options, const YAML::Node& node) {
    access(options) = ParseValue<T>(node);
  };
  field.to_json = [access](const SlamOptions& options) { return ValueToJson<T>(access(options)); };
  return field;
}

template <class Section, class T>
Field MakeField(const char* section_name, const char* key, Section SlamOptions::*section,
                T Section::*member) {
  return MakeFieldAt<T>(
      section_name, key, [ section, member ](auto& o) -> auto& { return (o.*section).*member; });
}

template <class T>
Field MakeLearnField(const char* key, T MotionLearnOptions::*member) {
  return MakeFieldAt<T>(
      "motion.learn", key, [member](auto& o) -> auto& { return o.motion.learn.*member; });
}

const std::vector<Field>& Fields() {
  static const std::vector<Field> kFields = [] {
    using L = LaserModelOptions;
    using M = MotionModelOptions;
    using F = FilterOptions;
    using H = HierarchyOptions;
    const auto laser = &SlamOptions::laser;
    const auto motion = &SlamOptions::motion;
    const auto filter = &SlamOptions::filter;
    const auto hierarchy = &SlamOptions::hierarchy;
    return std::vector<Field>{
        MakeField("laser", "cells_per_m", laser, &L::cells_per_m),
        MakeField("laser", "sigma_m", laser, &L::sigma_m),
        MakeField("laser", "sigma_source", laser, &L::sigma_source),
        MakeField("laser", "max_range_m", laser, &L::max_range_m),
        MakeField("laser", "prior_stop_distance_m", laser, &L::prior_stop_distance_m),
        MakeField("laser", "prior_distance_cells", laser, &L::prior_distance_cells),
        MakeField("laser", "trace_past_cells", laser, &L::trace_past_cells),
        MakeField("laser", "error_cutoff_cells", laser, &L::error_cutoff_cells),
        MakeField("laser", "floor_exponent", laser, &L::floor_exponent),
        MakeField("laser", "cheap_before_cells", laser, &L::cheap_before_cells),
        MakeField("laser", "cheap_after_cells", laser, &L::cheap_after_cells),
        MakeField("laser", "score_at_cell_exit", laser, &L::score_at_cell_exit),
        MakeField("laser", "max_beams", laser, &L::max_beams),
        MakeField("laser", "beam_stride", laser, &L::beam_stride),
        MakeField("laser", "mounting_from_log", laser, &L::mounting_from_log),
        MakeField("laser", "laser_x_m", laser, &L::laser_x_m),
        MakeField("laser", "laser_y_m", laser, &L::laser_y_m),
        MakeField("laser", "laser_yaw_rad", laser, &L::laser_yaw_rad),
        MakeField("motion", "prior", motion, &M::prior),
        MakeField("motion", "mean_c_d", motion, &M::mean_c_d),
        MakeField("motion", "mean_c_t", motion, &M::mean_c_t),
        MakeField("motion", "mean_d_d", motion, &M::mean_d_d),
        MakeField("motion", "mean_d_t", motion, &M::mean_d_t),
        MakeField("motion", "mean_t_d", motion, &M::mean_t_d),
        MakeField("motion", "mean_t_t", motion, &M::mean_t_t),
        MakeField("motion", "sigma_c_d", motion, &M::sigma_c_d),
        MakeField("motion", "sigma_c_t", motion, &M::sigma_c_t),
        MakeField("motion", "sigma_d_d", motion, &M::sigma_d_d),
        MakeField("motion", "sigma_d_t", motion, &M::sigma_d_t),
        MakeField("motion", "sigma_t_d", motion, &M::sigma_t_d),
        MakeField("motion", "sigma_t_t", motion, &M::sigma_t_t),
        MakeField("motion", "min_sigma_c_cells", motion, &M::min_sigma_c_cells),
        MakeField("motion", "min_sigma_d_cells", motion, &M::min_sigma_d_cells),
        MakeField("motion", "min_sigma_t_rad", motion, &M::min_sigma_t_rad),
        MakeField("motion", "outlier_share", motion, &M::outlier_share),
        MakeField("motion", "outlier_sigma_c_cells", motion, &M::outlier_sigma_c_cells),
        MakeField("motion", "outlier_sigma_d_cells", motion, &M::outlier_sigma_d_cells),
        MakeField("motion", "outlier_sigma_t_rad", motion, &M::outlier_sigma_t_rad),
        MakeField("motion", "scan_match_share", motion, &M::scan_match_share),
        MakeField("motion", "scan_match_sigma_cells", motion, &M::scan_match_sigma_cells),
        MakeField("motion", "scan_match_sigma_rad", motion, &M::scan_match_sigma_rad),
        MakeField("motion", "scan_match_gate_sigmas", motion, &M::scan_match_gate_sigmas),
        MakeLearnField("enabled", &MotionLearnOptions::enabled),
        MakeLearnField("every", &MotionLearnOptions::every),
        MakeLearnField("window", &MotionLearnOptions::window),
        MakeLearnField("prior_weight", &MotionLearnOptions::prior_weight),
        MakeLearnField("inflate", &MotionLearnOptions::inflate),
        MakeLearnField("max_mean_change", &MotionLearnOptions::max_mean_change),
        MakeLearnField("min_sigma_share", &MotionLearnOptions::min_sigma_share),
        MakeLearnField("min_rate_share", &MotionLearnOptions::min_rate_share),
        MakeLearnField("max_sigma_factor", &MotionLearnOptions::max_sigma_factor),
        MakeLearnField("passes", &MotionLearnOptions::passes),
        MakeLearnField("min_turn_rad", &MotionLearnOptions::min_turn_rad),
        MakeLearnField("min_travel_m", &MotionLearnOptions::min_travel_m),
        MakeField("filter", "mode", filter, &F::mode),
        MakeField("filter", "particles", filter, &F::particles),
        MakeField("filter", "samples", filter, &F::samples),
        MakeField("filter", "culling_passes", filter, &F::culling_passes),
        MakeField("filter", "cull_threshold", filter, &F::cull_threshold),
        MakeField("filter", "cheap_score_first", filter, &F::cheap_score_first),
        MakeField("filter", "seed", filter, &F::seed),
        MakeField("filter", "threads", filter, &F::threads),
        MakeField("filter", "gate_distance_m", filter, &F::gate_distance_m),
        MakeField("filter", "gate_angle_rad", filter, &F::gate_angle_rad),
        MakeField("filter", "recovery_drop", filter, &F::recovery_drop),
        MakeField("filter", "recovery_window", filter, &F::recovery_window),
        MakeField("filter", "recovery_factor", filter, &F::recovery_factor),
        MakeField("hierarchy", "levels", hierarchy, &H::levels),
        MakeField("hierarchy", "segment_scans", hierarchy, &H::segment_scans),
        MakeField("hierarchy", "segments_per_step", hierarchy, &H::segments_per_step),
        MakeField("hierarchy", "particles", hierarchy, &H::particles),
        MakeField("hierarchy", "samples", hierarchy, &H::samples),
        MakeField("hierarchy", "sigma_m", hierarchy, &H::sigma_m),
        MakeField("hierarchy", "cull_threshold", hierarchy, &H::cull_threshold),
        MakeField("hierarchy", "drift_sigma_xy_cells", hierarchy, &H::drift_sigma_xy_cells),
        MakeField("hierarchy", "drift_sigma_theta_rad", hierarchy, &H::drift_sigma_theta_rad),
        MakeField("hierarchy", "unseen_prior", hierarchy, &H::unseen_prior),
    };
  }();
  return kFields;
}

// The model's own numbers: given without motion.prior, they make the prior `given`.
bool IsMotionNumber(const std::string& key) {
  return key.starts_with("mean_") || key.starts_with("sigma_") || key.starts_with("min_sigma_");
}

// Parses the map `node` of `section_name` ("motion", or "motion.learn" inside it), whose key
// is at `section_line`; records the line of every key given in `key_lines`.
void ParseSection(const std::string& section_name, int section_line, const YAML::Node& node,
                  const std::string& source_name, SlamOptions& options,
                  std::map<std::string, int>& key_lines) {
  if (!node.IsMap()) {
    throw InputError(source_name, section_line, section_name, "expected a map of keys");
  }
  int prior_line = -1;  // where motion.prior was given, if it was
  bool numbers_given = false;
  int sigma_source_line = -1;  // where laser.sigma_source was given, if it was
  bool sigma_given = false;
  for (const auto& entry : node) {
    const auto key = entry.first.as<std::string>();
    const std::string name = section_name + "." + key;
    const int line = dpsim::YamlLine(entry.first);
    const Field* field = nullptr;
    bool subsection = false;
    for (const Field& f : Fields()) {
      if (f.section == section_name && f.key == key) field = &f;
      subsection = subsection || f.section == name;
    }
    if (subsection) {
      ParseSection(name, line, entry.second, source_name, options, key_lines);
      continue;
    }
    if (field == nullptr) throw InputError(source_name, line, name, "unknown key");
    key_lines[name] = line;
    try {
      field->parse(options, entry.second);
    } catch (const std::invalid_argument& e) {
      throw InputError(source_name, line, name, e.what());
    }
    if (section_name == "motion" && key == "prior") prior_line = line;
    numbers_given = numbers_given || (section_name == "motion" && IsMotionNumber(key));
    if (section_name == "laser" && key == "sigma_source") sigma_source_line = line;
    sigma_given = sigma_given || (section_name == "laser" && key == "sigma_m");
  }
  // laser.sigma_m given without laser.sigma_source makes the source `given`.
  if (sigma_given && sigma_source_line < 0) {
    options.laser.sigma_source = LaserSigmaSource::kGiven;
  } else if (sigma_given && options.laser.sigma_source != LaserSigmaSource::kGiven) {
    throw InputError(source_name, sigma_source_line, "laser.sigma_source",
                     "laser.sigma_m is given: sigma_source must be given (or left out)");
  }
  if (!numbers_given) return;
  if (prior_line < 0) {
    options.motion.prior = MotionPrior::kGiven;
  } else if (options.motion.prior != MotionPrior::kGiven) {
    throw InputError(source_name, prior_line, "motion.prior",
                     "the model's numbers are given: prior must be given (or left out)");
  }
}

}  // namespace

SlamOptions ParseSlamConfigNode(const YAML::Node& root, const std::string& source_name,
                                SlamOptions base) {
  if (!root || root.IsNull()) return base;
  if (!root.IsMap()) {
    throw InputError(source_name, dpsim::YamlLine(root), "", "expected a map of sections");
  }
  std::map<std::string, int> key_lines;  // "laser.sigma_m" -> its line
  for (const auto& section : root) {
    const auto section_name = section.first.as<std::string>();
    bool known_section = false;
    for (const Field& f : Fields()) known_section = known_section || f.section == section_name;
    if (!known_section || section_name.find('.') != std::string::npos) {
      throw InputError(source_name, dpsim::YamlLine(section.first), section_name,
                       "unknown section (expected laser, motion, filter or hierarchy)");
    }
    ParseSection(section_name, dpsim::YamlLine(section.first), section.second, source_name, base,
                 key_lines);
  }
  try {
    base.Validate();
  } catch (const OptionError& e) {
    const auto line = key_lines.find(e.field());
    throw InputError(source_name, line == key_lines.end() ? 0 : line->second, e.field(),
                     e.message());
  }
  return base;
}

SlamOptions ParseSlamConfigYaml(const std::string& yaml_text, const std::string& source_name,
                                SlamOptions base) {
  return ParseSlamConfigNode(dpsim::ParseYaml(yaml_text, source_name), source_name,
                             std::move(base));
}

SlamOptions LoadSlamConfig(const std::filesystem::path& path, SlamOptions base) {
  return ParseSlamConfigNode(dpsim::LoadYamlFile(path), path.string(), std::move(base));
}

SlamOptions ScenarioSlamOptions(const dpsim::Scenario& scenario, SlamOptions base) {
  if (scenario.source.empty()) {
    return ParseSlamConfigYaml(scenario.slam_config_yaml, "the scenario's slam block",
                               std::move(base));
  }
  // Read again from the file, so that errors name the scenario file's own lines.
  return ParseSlamConfigNode(dpsim::LoadYamlFile(scenario.source)["slam"], scenario.source.string(),
                             std::move(base));
}

nlohmann::json SlamOptionsToJson(const SlamOptions& options) {
  nlohmann::json json = nlohmann::json::object();
  for (const Field& f : Fields()) {
    const std::size_t dot = f.section.find('.');
    nlohmann::json& section = dot == std::string::npos
                                  ? json[f.section]
                                  : json[f.section.substr(0, dot)][f.section.substr(dot + 1)];
    section[f.key] = f.to_json(options);
  }
  return json;
}

nlohmann::json MotionNumbersToJson(const MotionModelOptions& model) {
  SlamOptions options;
  options.motion = model;
  nlohmann::json json = nlohmann::json::object();
  for (const Field& f : Fields()) {
    if (f.section == "motion" && IsMotionNumber(f.key)) json[f.key] = f.to_json(options);
  }
  return json;
}

namespace {

std::string BeamSelectionWhy(const BeamSelection& s, const LaserModelOptions& options) {
  switch (s.reason) {
    case BeamSelection::Reason::kAll:
      return fmt::format("every beam: at most max_beams {}", options.max_beams);
    case BeamSelection::Reason::kStride:
      return fmt::format("laser.beam_stride {}", options.beam_stride);
    case BeamSelection::Reason::kMaxBeams:
      return fmt::format("more than max_beams {}: thinned evenly over the field of view",
                         options.max_beams);
  }
  return "";
}

}  // namespace

nlohmann::json BeamSelectionToJson(const BeamSelection& selection,
                                   const LaserModelOptions& options) {
  return {{"scan_beams", selection.scan_beams},
          {"used", selection.count},
          {"first", selection.first},
          {"stride", selection.stride},
          {"last", selection.last()},
          {"reason", BeamSelectionReasonName(selection.reason)},
          {"why", BeamSelectionWhy(selection, options)}};
}

std::string DescribeBeamSelection(const BeamSelection& s, const LaserModelOptions& options) {
  return fmt::format("{} of {} (stride {}, beams {} to {}): {}", s.count, s.scan_beams, s.stride,
                     s.first, s.last(), BeamSelectionWhy(s, options));
}

}  // namespace dpslam::cli
