#include "report/run_stats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "dpslam/error.hpp"

namespace dpslam::report {
namespace {

using Json = nlohmann::json;

// Reads the fields of one level from a JSON object, naming the field path in errors.
class Fields {
 public:
  Fields(const std::string& source) : source_(source) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& message) const {
    throw InputError(source_, 0, field, message);
  }
  const Json& Get(const Json& object, const std::string& key, const std::string& path) const {
    if (!object.is_object()) Fail(path, "is not an object");
    const auto it = object.find(key);
    if (it == object.end()) Fail(path + key, "is missing");
    return *it;
  }
  std::size_t Count(const Json& object, const std::string& key, const std::string& path) const {
    const Json& v = Get(object, key, path);
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0)) {
      Fail(path + key, "is not a non-negative integer");
    }
    return v.get<std::size_t>();
  }
  double Number(const Json& object, const std::string& key, const std::string& path) const {
    const Json& v = Get(object, key, path);
    if (!v.is_number()) Fail(path + key, "is not a number");
    return v.get<double>();
  }
  // An object of numbers (the motion model's), every value a number.
  std::map<std::string, double> Numbers(const Json& object, const std::string& key,
                                        const std::string& path) const {
    const Json& v = Get(object, key, path);
    if (!v.is_object()) Fail(path + key, "is not an object");
    std::map<std::string, double> numbers;
    for (const auto& [name, value] : v.items()) numbers[name] = Number(v, name, path + key + ".");
    return numbers;
  }

 private:
  std::string source_;
};

std::vector<dpeval::FilterIteration> ParseIterations(const Json& array, const std::string& path,
                                                     const Fields& f) {
  if (!array.is_array()) f.Fail(path, "is not an array");
  std::vector<dpeval::FilterIteration> iterations;
  iterations.reserve(array.size());
  for (std::size_t i = 0; i < array.size(); ++i) {
    const Json& j = array[i];
    const std::string at = path + "[" + std::to_string(i) + "].";
    dpeval::FilterIteration it;
    it.iteration = f.Count(j, "iteration", at);
    // A high-level step names the scans it covers; a flat or low-level iteration one scan.
    if (j.is_object() && j.contains("last_scan")) {
      it.scan = f.Count(j, "last_scan", at);
      it.first_scan = f.Count(j, "first_scan", at);
    } else {
      it.scan = f.Count(j, "scan", at);
      it.first_scan = it.scan;
    }
    it.time_s = static_cast<double>(it.scan);
    it.proposals = f.Count(j, "proposals", at);
    it.recovery_proposals = f.Count(j, "recovery_proposals", at);
    it.after_cheap = f.Count(j, "after_cheap", at);
    it.after_full = f.Count(j, "after_full", at);
    it.kept_distinct = f.Count(j, "kept_distinct", at);
    it.ancestry_nodes = f.Count(j, "ancestry_nodes", at);
    it.grid_entries = f.Count(j, "grid_entries", at);
    it.cache_rows = f.Count(j, "cache_rows", at);
    it.best_log_weight = f.Number(j, "best_log_weight", at);
    it.ms = f.Number(j, "ms", at);
    iterations.push_back(it);
  }
  return iterations;
}

MotionModelRun ParseMotion(const Json& j, const Fields& f) {
  MotionModelRun motion;
  const Json& source = f.Get(j, "source", "motion.");
  if (!source.is_string()) f.Fail("motion.source", "is not a string");
  motion.source = source.get<std::string>();
  const Json& learn = f.Get(j, "learn", "motion.");
  if (!learn.is_boolean()) f.Fail("motion.learn", "is not true or false");
  motion.learn = learn.get<bool>();
  if (j.contains("passes")) motion.passes = f.Count(j, "passes", "motion.");
  motion.start = f.Numbers(j, "start", "motion.");
  motion.final = f.Numbers(j, "final", "motion.");
  const Json& updates = f.Get(j, "updates", "motion.");
  if (!updates.is_array()) f.Fail("motion.updates", "is not an array");
  for (std::size_t i = 0; i < updates.size(); ++i) {
    const std::string at = "motion.updates[" + std::to_string(i) + "].";
    MotionModelRun::Update update{f.Count(updates[i], "step", at), f.Count(updates[i], "pairs", at),
                                  f.Numbers(updates[i], "model", at)};
    if (updates[i].contains("kind")) {
      const Json& kind = updates[i]["kind"];
      if (!kind.is_string() || (kind != "online" && kind != "refit")) {
        f.Fail(at + "kind", "is not \"online\" or \"refit\"");
      }
      update.refit = kind == "refit";
    }
    motion.updates.push_back(std::move(update));
  }
  return motion;
}

}  // namespace

std::string MotionModelSummary(const MotionModelRun& motion) {
  if (!motion.learn) return motion.source + ", not learned";
  if (motion.updates.empty()) return motion.source + ", learning (no update yet)";
  auto moved = [&](const char* key, const char* name) {
    const auto from = motion.start.find(key);
    const auto to = motion.final.find(key);
    if (from == motion.start.end() || to == motion.final.end()) return std::string();
    return fmt::format(", {} {:.4f} -> {:.4f}", name, from->second, to->second);
  };
  const auto online = static_cast<std::size_t>(std::count_if(
      motion.updates.begin(), motion.updates.end(), [](const auto& u) { return !u.refit; }));
  const std::size_t refits = motion.updates.size() - online;
  const std::string last_online =
      online == 0 ? std::string()
                  : fmt::format(" (the last at processed scan {})",
                                std::find_if(motion.updates.rbegin(), motion.updates.rend(),
                                             [](const auto& u) { return !u.refit; })
                                    ->step);
  const std::string refitted =
      refits == 0 ? std::string()
                  : fmt::format(", then refitted to the whole path and mapped again ({} passes)",
                                motion.passes);
  return fmt::format("{}, learned: {} update{}{}{}{}{}{}", motion.source, online,
                     online == 1 ? "" : "s", last_online, refitted,
                     moved("mean_d_d", "travel mean"), moved("mean_t_t", "turn mean"),
                     moved("sigma_t_t", "turn sigma per rad"));
}

FilterRun ParseRunJson(const std::string& text, const std::string& source) {
  const Fields f(source);
  Json json;
  try {
    json = Json::parse(text);
  } catch (const Json::parse_error& e) {
    f.Fail("", std::string("is not JSON: ") + e.what());
  }
  if (!json.is_object()) f.Fail("", "is not a JSON object");
  FilterRun run;
  if (json.contains("mode")) {
    if (!json["mode"].is_string()) f.Fail("mode", "is not a string");
    run.mode = json["mode"].get<std::string>();
  }
  if (json.contains("motion") && !json["motion"].is_null()) {
    run.motion = ParseMotion(json["motion"], f);
  }
  if (json.contains("laser_sigma")) {
    const Json& sigma = json["laser_sigma"];
    if (!sigma.is_object()) f.Fail("laser_sigma", "is not an object");
    const Json& value = f.Get(sigma, "sigma_m", "laser_sigma.");
    if (!value.is_number()) f.Fail("laser_sigma.sigma_m", "is not a number");
    const Json& why = f.Get(sigma, "source", "laser_sigma.");
    if (!why.is_string()) f.Fail("laser_sigma.source", "is not a string");
    run.laser_sigma_m = value.get<double>();
    run.laser_sigma_source = why.get<std::string>();
  }
  if (json.contains("levels")) {
    const Json& levels = json["levels"];
    if (!levels.is_array()) f.Fail("levels", "is not an array");
    for (std::size_t l = 0; l < levels.size(); ++l) {
      const std::string at = "levels[" + std::to_string(l) + "].";
      const Json& j = levels[l];
      dpeval::FilterLevel level;
      const Json& name = f.Get(j, "name", at);
      if (!name.is_string()) f.Fail(at + "name", "is not a string");
      level.name = name.get<std::string>();
      level.particles = f.Count(j, "particles", at);
      level.samples = f.Count(j, "samples", at);
      level.iterations = ParseIterations(f.Get(j, "iterations", at), at + "iterations", f);
      run.levels.push_back(std::move(level));
    }
    return run;
  }
  dpeval::FilterLevel level;
  level.name = run.mode;
  const Json& filter = f.Get(f.Get(json, "config", ""), "filter", "config.");
  level.particles = f.Count(filter, "particles", "config.filter.");
  level.samples = f.Count(filter, "samples_resolved", "config.filter.");
  level.iterations = ParseIterations(f.Get(json, "iterations", ""), "iterations", f);
  run.levels.push_back(std::move(level));
  return run;
}

FilterRun ReadRunJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "", "cannot open");
  std::stringstream text;
  text << in.rdbuf();
  return ParseRunJson(text.str(), path.string());
}

void StampIterations(FilterRun& run, const Trajectory& trajectory) {
  for (dpeval::FilterLevel& level : run.levels) {
    for (dpeval::FilterIteration& it : level.iterations) {
      if (it.scan < trajectory.size()) it.time_s = trajectory[it.scan].timestamp_s;
    }
  }
}

dpeval::FilterLevel LevelFromStatistics(const std::vector<IterationStats>& statistics,
                                        const std::vector<double>& scan_times_s,
                                        std::size_t particles, std::size_t samples,
                                        std::string name) {
  dpeval::FilterLevel level;
  level.name = std::move(name);
  level.particles = particles;
  level.samples = samples;
  for (const IterationStats& s : statistics) {
    dpeval::FilterIteration it;
    it.iteration = s.iteration;
    it.first_scan = it.scan = s.scan_index;
    it.time_s = s.scan_index < scan_times_s.size() ? scan_times_s[s.scan_index]
                                                   : static_cast<double>(s.scan_index);
    it.proposals = s.proposals;
    it.recovery_proposals = s.recovery_proposals;
    it.after_cheap = s.after_cheap;
    it.after_full = s.after_full;
    it.kept_distinct = s.kept_distinct;
    it.ancestry_nodes = s.ancestry_nodes;
    it.grid_entries = s.grid_entries;
    it.cache_rows = s.cache_rows;
    it.best_log_weight = s.best_log_weight;
    it.ms = s.ms;
    level.iterations.push_back(it);
  }
  return level;
}

nlohmann::ordered_json TrackHealthToJson(const dpeval::TrackHealth& health,
                                         const std::vector<dpeval::FilterLevel>& levels) {
  nlohmann::ordered_json j;
  j["lost"] = health.lost;
  j["lost_at_s"] = health.lost_at_s ? nlohmann::ordered_json(*health.lost_at_s) : nullptr;
  j["truth_used"] = health.truth_used;
  j["cause_episode"] = health.cause ? nlohmann::ordered_json(*health.cause) : nullptr;
  if (health.error_jump) {
    const dpeval::ErrorJump& e = *health.error_jump;
    j["error_jump"] = {{"rise_start_s", e.rise_start_s},
                       {"time_s", e.time_s},
                       {"error_before_m", e.error_before_m},
                       {"error_after_m", e.error_after_m}};
  } else {
    j["error_jump"] = nullptr;
  }
  nlohmann::ordered_json episodes = nlohmann::ordered_json::array();
  for (const dpeval::CollapseEpisode& e : health.episodes) {
    episodes.push_back(
        {{"level", e.level < levels.size() ? levels[e.level].name : std::to_string(e.level)},
         {"start_s", e.start_time_s},
         {"end_s", e.end_time_s},
         {"first_scan", e.first_scan},
         {"iterations", e.last - e.first + 1},
         {"reference_log_weight", e.reference_log_weight},
         {"worst_log_weight", e.worst_log_weight},
         {"distinct_before", e.distinct_before},
         {"fewest_distinct", e.fewest_distinct},
         {"fewest_survivors", e.fewest_survivors},
         {"survivors_of", e.survivors_of},
         {"collapsed_iterations", e.collapsed_iterations},
         {"single_lineage_iterations", e.single_lineage_iterations},
         {"starved_iterations", e.starved_iterations},
         {"recovery_iterations", e.recovery_iterations},
         {"long_collapse", e.long_collapse}});
  }
  j["episodes"] = std::move(episodes);
  return j;
}

}  // namespace dpslam::report
