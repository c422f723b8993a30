#include "cli/slam_config.hpp"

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

template <class Section, class T>
Field MakeField(const char* section_name, const char* key, Section SlamOptions::*section,
                T Section::*member) {
  Field field;
  field.section = section_name;
  field.key = key;
  field.parse = [section, member](SlamOptions& options, const YAML::Node& node) {
    if (!node.IsScalar()) throw std::invalid_argument("must be a single value, not a list or map");
    if constexpr (std::is_same_v<T, FilterMode>) {
      const std::string text = node.Scalar();
      if (text != "flat" && text != "hierarchical") {
        throw std::invalid_argument("must be flat or hierarchical, not '" + text + "'");
      }
      (options.*section).*member = text == "flat" ? FilterMode::kFlat : FilterMode::kHierarchical;
    } else if constexpr (std::is_same_v<T, std::size_t> || std::is_same_v<T, std::uint64_t>) {
      (options.*section).*member = static_cast<T>(ParseCount(node));
    } else if constexpr (std::is_same_v<T, bool>) {
      try {
        (options.*section).*member = node.as<bool>();
      } catch (const YAML::Exception&) {
        throw std::invalid_argument("must be true or false, not '" + node.Scalar() + "'");
      }
    } else {
      try {
        (options.*section).*member = node.as<T>();
      } catch (const YAML::Exception&) {
        throw std::invalid_argument("must be a number, not '" + node.Scalar() + "'");
      }
    }
  };
  field.to_json = [section, member](const SlamOptions& options) {
    if constexpr (std::is_same_v<T, FilterMode>) {
      return nlohmann::json(FilterModeName((options.*section).*member));
    } else {
      return nlohmann::json((options.*section).*member);
    }
  };
  return field;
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
    };
  }();
  return kFields;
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
    if (!known_section) {
      throw InputError(source_name, dpsim::YamlLine(section.first), section_name,
                       "unknown section (expected laser, motion, filter or hierarchy)");
    }
    if (!section.second.IsMap()) {
      throw InputError(source_name, dpsim::YamlLine(section.first), section_name,
                       "expected a map of keys");
    }
    for (const auto& entry : section.second) {
      const auto key = entry.first.as<std::string>();
      const Field* field = nullptr;
      for (const Field& f : Fields()) {
        if (f.section == section_name && f.key == key) field = &f;
      }
      const std::string name = section_name + "." + key;
      const int line = dpsim::YamlLine(entry.first);
      if (field == nullptr) throw InputError(source_name, line, name, "unknown key");
      key_lines[name] = line;
      try {
        field->parse(base, entry.second);
      } catch (const std::invalid_argument& e) {
        throw InputError(source_name, line, name, e.what());
      }
    }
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
  for (const Field& f : Fields()) json[f.section][f.key] = f.to_json(options);
  return json;
}

}  // namespace dpslam::cli
