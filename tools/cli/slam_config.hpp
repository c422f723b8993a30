#pragma once
// SLAM options from YAML (DESIGN.md section 2, `dpslam map --config`):
//
//   laser:  {cells_per_m: 35, sigma_m: 0.13, mounting_from_log: true, laser_x_m: 0.40, ...}
//   motion: {prior: auto, learn: {enabled: auto, every: 20, ...}, mean_d_d: 0.9577, ...}
//   filter: {particles: 50, samples: 500, culling_passes: 9, cull_threshold: 13, seed: 1, ...}
//
// Every key of dpslam::SlamOptions is accepted under its section with the member's name;
// unknown sections or keys, keys given twice, values of the wrong type and values outside the
// options' limits (slam_options.hpp) throw dpslam::InputError naming the file, the line of the
// key and the key. Counts may be written as 12, 1e3 or 2.0. Keys not given keep the value of
// `base`.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "dpsim/scenario.hpp"
#include "dpslam/filter/penetration_model.hpp"
#include "dpslam/filter/slam_options.hpp"

namespace dpslam::cli {

// Parses a node whose marks are lines of `source_name` over `base`, then validates the result.
SlamOptions ParseSlamConfigNode(const YAML::Node& root, const std::string& source_name,
                                SlamOptions base = {});

// Parses `yaml_text` (named `source_name` in errors) over `base`, then validates the result.
SlamOptions ParseSlamConfigYaml(const std::string& yaml_text, const std::string& source_name,
                                SlamOptions base = {});

// Reads and parses a YAML file (see ParseSlamConfigYaml; dpsim::LoadYamlFile's checks).
SlamOptions LoadSlamConfig(const std::filesystem::path& path, SlamOptions base = {});

// The options of a scenario's `slam:` block over `base`, with errors at the scenario file's
// own lines.
SlamOptions ScenarioSlamOptions(const dpsim::Scenario& scenario, SlamOptions base = {});

// The options as JSON, with the same section and key names as the YAML.
nlohmann::json SlamOptionsToJson(const SlamOptions& options);

// The model's numbers (means, deviations, floors) under their YAML keys.
nlohmann::json MotionNumbersToJson(const MotionModelOptions& model);

// Which beams of a scan the filter uses, and why (run.json, `dpslam info --json`):
// {scan_beams, used, first, stride, last, reason, why}.
nlohmann::json BeamSelectionToJson(const BeamSelection& selection,
                                   const LaserModelOptions& options);

// One line for people: "180 of 361 (stride 2, beams 0 to 358): more than max_beams 180, ...".
std::string DescribeBeamSelection(const BeamSelection& selection, const LaserModelOptions& options);

}  // namespace dpslam::cli
