#include "cli/sweep_plan.hpp"

#include <fmt/core.h>
#include <glob.h>
#include <openssl/evp.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "cli/slam_config.hpp"
#include "dpsim/scenario.hpp"
#include "dpslam/error.hpp"
#include "dpslam/io/atomic_file.hpp"

namespace dpslam::cli {
namespace {

namespace fs = std::filesystem;

int LineOf(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "", "cannot open file");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string Sha256Hex(const std::string& bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256 failed");
  }
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) hex += fmt::format("{:02x}", digest[i]);
  return hex;
}

// The sweep file being read: its name for errors and its folder for relative paths.
struct SweepFile {
  std::string name;
  fs::path folder;

  [[noreturn]] void Fail(const YAML::Node& at, const std::string& field,
                         const std::string& message) const {
    throw InputError(name, LineOf(at), field, message);
  }
  // The line of `key` in the map `node` (of the map itself when absent).
  int KeyLine(const YAML::Node& node, const std::string& key) const {
    for (const auto& entry : node) {
      if (entry.first.as<std::string>() == key) return LineOf(entry.first);
    }
    return LineOf(node);
  }
};

void AllowOnly(const SweepFile& file, const YAML::Node& map, const std::string& prefix,
               const std::vector<std::string>& allowed) {
  for (const auto& entry : map) {
    const auto key = entry.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      file.Fail(entry.first, prefix + key, "unknown key (allowed: " + list + ")");
    }
  }
}

std::uint64_t ReadSeed(const SweepFile& file, const YAML::Node& node, const std::string& field) {
  try {
    const auto value = node.as<long long>();
    if (value >= 0) return static_cast<std::uint64_t>(value);
  } catch (const YAML::Exception&) {
  }
  file.Fail(node, field, "must be a non-negative integer");
}

// A name that can be a folder: letters, digits, '.', '_' and '-', not starting with '.'.
void CheckName(const SweepFile& file, const YAML::Node& at, const std::string& field,
               const std::string& name) {
  const bool ok =
      !name.empty() && name.front() != '.' && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
      });
  if (!ok) file.Fail(at, field, "'" + name + "' must be letters, digits, '.', '_' or '-'");
}

// The sweep's seeds: absolute, or offsets from each scenario's own seed.
struct SeedSpec {
  std::vector<std::uint64_t> seeds;
  std::vector<long long> offsets;
  bool relative = false;
  std::vector<std::uint64_t> For(std::uint64_t scenario_seed) const {
    if (!relative) return seeds;
    std::vector<std::uint64_t> out;
    for (long long offset : offsets) {
      out.push_back(static_cast<std::uint64_t>(static_cast<long long>(scenario_seed) + offset));
    }
    return out;
  }
};

SeedSpec ReadSeeds(const SweepFile& file, const YAML::Node& node) {
  SeedSpec spec;
  if (node.IsSequence()) {
    for (const YAML::Node& seed : node) spec.seeds.push_back(ReadSeed(file, seed, "seeds"));
  } else if (node.IsMap()) {
    AllowOnly(file, node, "seeds.", {"from", "to", "offsets"});
    if (node["offsets"]) {
      if (node["from"] || node["to"]) file.Fail(node, "seeds", "give from/to or offsets");
      if (!node["offsets"].IsSequence())
        file.Fail(node["offsets"], "seeds.offsets", "must be a list");
      spec.relative = true;
      for (const YAML::Node& offset : node["offsets"]) {
        try {
          spec.offsets.push_back(offset.as<long long>());
        } catch (const YAML::Exception&) {
          file.Fail(offset, "seeds.offsets", "must be integers");
        }
      }
    } else {
      if (!node["from"] || !node["to"]) file.Fail(node, "seeds", "a range needs from and to");
      const std::uint64_t from = ReadSeed(file, node["from"], "seeds.from");
      const std::uint64_t to = ReadSeed(file, node["to"], "seeds.to");
      if (to < from) file.Fail(node["to"], "seeds.to", "must not be below from");
      if (to - from >= 100000) file.Fail(node["to"], "seeds.to", "more than 100000 seeds");
      for (std::uint64_t s = from; s <= to; ++s) spec.seeds.push_back(s);
    }
  } else {
    file.Fail(node, "seeds", "must be a list, {from, to} or {offsets}");
  }
  if (spec.seeds.empty() && spec.offsets.empty()) file.Fail(node, "seeds", "names no seed");
  return spec;
}

std::vector<fs::path> ReadScenarioFiles(const SweepFile& file, const YAML::Node& node) {
  if (!node || !node.IsSequence() || node.size() == 0) {
    file.Fail(node ? node : YAML::Node(), "scenarios", "must be a non-empty list of files");
  }
  std::vector<fs::path> files;
  for (const YAML::Node& entry : node) {
    if (!entry.IsScalar()) file.Fail(entry, "scenarios", "must be file names or globs");
    const fs::path pattern = fs::path(entry.Scalar()).is_absolute() ? fs::path(entry.Scalar())
                                                                    : file.folder / entry.Scalar();
    glob_t found{};
    const int status = ::glob(pattern.c_str(), 0, nullptr, &found);
    if (status != 0 || found.gl_pathc == 0) {
      ::globfree(&found);
      file.Fail(entry, "scenarios", "'" + entry.Scalar() + "' matches no file");
    }
    for (std::size_t i = 0; i < found.gl_pathc; ++i) {
      files.push_back(fs::path(found.gl_pathv[i]).lexically_normal());
    }
    ::globfree(&found);
  }
  return files;
}

struct Variant {
  std::string name;
  YAML::Node overrides;  // a map (empty for none), ready to merge
  int line = 0;
  YAML::Node source;  // the overrides as written (a clone loses the line numbers)
};

// Rejects the keys the sweep sets itself and makes a relative world absolute (against the sweep
// file's folder).
YAML::Node PrepareOverrides(const SweepFile& file, const std::string& variant,
                            const YAML::Node& node) {
  const std::string prefix = "variants." + variant + ".";
  if (!node || node.IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!node.IsMap()) file.Fail(node, "variants." + variant, "must be a map of overrides");
  for (const char* key : {"seed", "name"}) {
    if (node[key]) {
      file.Fail(node[key], prefix + key, "is set by the sweep (seeds:), not by a variant");
    }
  }
  if (node["slam"] && node["slam"].IsMap() && node["slam"]["filter"] &&
      node["slam"]["filter"].IsMap() && node["slam"]["filter"]["seed"]) {
    file.Fail(node["slam"]["filter"]["seed"], prefix + "slam.filter.seed",
              "is set by the sweep (filter_seed:), not by a variant");
  }
  YAML::Node prepared = YAML::Clone(node);
  if (prepared["world"] && prepared["world"].IsScalar()) {
    const fs::path world = prepared["world"].Scalar();
    if (!world.is_absolute()) prepared["world"] = (file.folder / world).lexically_normal().string();
  }
  return prepared;
}

std::vector<Variant> ReadVariants(const SweepFile& file, const YAML::Node& node) {
  std::vector<Variant> variants;
  if (!node) {
    variants.push_back({"default", YAML::Node(YAML::NodeType::Map), 0, YAML::Node()});
    return variants;
  }
  if (!node.IsMap() || node.size() == 0)
    file.Fail(node, "variants", "must be a map name -> overrides");
  for (const auto& entry : node) {
    const auto name = entry.first.as<std::string>();
    CheckName(file, entry.first, "variants", name);
    variants.push_back(
        {name, PrepareOverrides(file, name, entry.second), LineOf(entry.first), entry.second});
  }
  return variants;
}

// Merges `overrides` into the map `base`: maps key by key, null removes, anything else replaces.
void Merge(YAML::Node base, const YAML::Node& overrides) {
  for (const auto& entry : overrides) {
    const auto key = entry.first.as<std::string>();
    const YAML::Node& value = entry.second;
    if (value.IsNull()) {
      base.remove(key);
    } else if (value.IsMap() && base[key] && base[key].IsMap()) {
      Merge(base[key], value);
    } else {
      base[key] = YAML::Clone(value);
    }
  }
}

// The line of the deepest key of `dotted` (a.b.c) present in `overrides`; 0 when even the first
// is absent.
int OverrideLine(const YAML::Node& overrides, const std::string& dotted) {
  YAML::Node node = overrides;
  int line = 0;
  std::stringstream parts(dotted);
  std::string part;
  while (std::getline(parts, part, '.')) {
    if (!node.IsMap()) break;
    bool found = false;
    for (const auto& entry : node) {
      if (entry.first.as<std::string>() == part) {
        line = LineOf(entry.first);
        node = entry.second;
        found = true;
        break;
      }
    }
    if (!found) break;
  }
  return line;
}

// Reports an error of a merged scenario at the override that caused it, or at the variant.
[[noreturn]] void FailMerged(const SweepFile& file, const Variant& variant,
                             const std::string& scenario_file, const std::string& field,
                             const InputError& error) {
  const int line = field.empty() ? 0 : OverrideLine(variant.source, field);
  if (line > 0) {
    throw InputError(file.name, line, "variants." + variant.name + "." + field,
                     error.message() + " (scenario " + scenario_file + ")");
  }
  throw InputError(file.name, variant.line, "variants." + variant.name,
                   "with scenario " + scenario_file + ": " + error.what());
}

std::string EmitYaml(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return std::string(out.c_str()) + "\n";
}

// One run's resolved scenario, checked: the scenario file with the overrides and the seeds.
struct ResolvedRun {
  std::string input_yaml;
  std::map<std::string, double> expect;
};

ResolvedRun Resolve(const SweepFile& file, const fs::path& scenario_file,
                    const YAML::Node& scenario_root, const std::string& scenario_name,
                    const Variant& variant, std::uint64_t seed, std::uint64_t filter_seed) {
  YAML::Node merged = YAML::Clone(scenario_root);
  const fs::path world = merged["world"].Scalar();
  if (!world.is_absolute()) {
    merged["world"] = fs::absolute(scenario_file.parent_path() / world).lexically_normal().string();
  }
  Merge(merged, variant.overrides);
  merged["name"] = scenario_name;
  merged["seed"] = seed;
  if (!merged["slam"] || !merged["slam"].IsMap()) merged["slam"] = YAML::Node(YAML::NodeType::Map);
  if (!merged["slam"]["filter"] || !merged["slam"]["filter"].IsMap()) {
    merged["slam"]["filter"] = YAML::Node(YAML::NodeType::Map);
  }
  merged["slam"]["filter"]["seed"] = filter_seed;

  ResolvedRun resolved;
  resolved.input_yaml =
      fmt::format(
          "# dpslam sweep: scenario {}, variant {}, seed {}, filter seed {} (the input of dpslam "
          "run)\n",
          scenario_name, variant.name, seed, filter_seed) +
      EmitYaml(merged);
  dpsim::Scenario scenario;
  try {
    scenario = dpsim::ParseScenario(resolved.input_yaml, scenario_file);
  } catch (const InputError& e) {
    FailMerged(file, variant, scenario_file.string(), e.field(), e);
  }
  try {
    ParseSlamConfigYaml(scenario.slam_config_yaml, scenario_file.string() + " slam:");
  } catch (const InputError& e) {
    FailMerged(file, variant, scenario_file.string(), e.field().empty() ? "" : "slam." + e.field(),
               e);
  }
  resolved.expect = scenario.expect;
  return resolved;
}

std::vector<std::pair<std::string, std::string>> ReadComparisons(
    const SweepFile& file, const YAML::Node& node, const std::vector<Variant>& variants) {
  std::vector<std::pair<std::string, std::string>> pairs;
  auto known = [&](const YAML::Node& name) {
    const std::string n = name.IsScalar() ? name.Scalar() : "";
    for (const Variant& v : variants) {
      if (v.name == n) return n;
    }
    file.Fail(name, "compare", "'" + n + "' is not a variant");
  };
  if (!node) {
    for (std::size_t i = 1; i < variants.size(); ++i) {
      pairs.emplace_back(variants[0].name, variants[i].name);
    }
    return pairs;
  }
  if (!node.IsSequence() || node.size() == 0)
    file.Fail(node, "compare", "must be [A, B] or a list of them");
  const bool single = node[0].IsScalar();
  for (std::size_t i = 0; i < (single ? 1 : node.size()); ++i) {
    const YAML::Node pair = single ? node : node[i];
    if (!pair.IsSequence() || pair.size() != 2) file.Fail(pair, "compare", "must be [A, B]");
    pairs.emplace_back(known(pair[0]), known(pair[1]));
    if (pairs.back().first == pairs.back().second)
      file.Fail(pair, "compare", "compares a variant with itself");
  }
  return pairs;
}

SlurmResources ReadSlurm(const SweepFile& file, const YAML::Node& node) {
  SlurmResources slurm;
  if (!node) return slurm;
  if (!node.IsMap()) file.Fail(node, "slurm", "must be a map");
  AllowOnly(file, node, "slurm.", {"partition", "time", "mem", "account", "qos", "extra"});
  auto text = [&](const char* key, std::string& out) {
    if (!node[key]) return;
    if (!node[key].IsScalar()) file.Fail(node[key], std::string("slurm.") + key, "must be text");
    out = node[key].Scalar();
  };
  text("partition", slurm.partition);
  text("time", slurm.time);
  text("mem", slurm.mem);
  text("account", slurm.account);
  text("qos", slurm.qos);
  if (node["extra"]) {
    if (!node["extra"].IsSequence()) file.Fail(node["extra"], "slurm.extra", "must be a list");
    for (const YAML::Node& option : node["extra"]) {
      if (!option.IsScalar() || option.Scalar().rfind("--", 0) != 0) {
        file.Fail(option, "slurm.extra", "must be sbatch options starting with --");
      }
      slurm.extra.push_back(option.Scalar());
    }
  }
  return slurm;
}

YAML::Node LoadYaml(const fs::path& path) {
  if (!fs::is_regular_file(path)) throw InputError(path.string(), 0, "", "cannot open file");
  try {
    return YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    throw InputError(path.string(), e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                     "YAML syntax error: " + e.msg);
  }
}

}  // namespace

std::string InputHash(const std::string& version, const std::string& input_yaml,
                      const std::filesystem::path& as_path) {
  const dpsim::Scenario scenario = dpsim::ParseScenario(input_yaml, as_path);
  std::string bytes =
      "dpslam " + version + '\0' + input_yaml + '\0' + ReadBytes(scenario.world_path);
  if (scenario.world.image) bytes += '\0' + ReadBytes(scenario.world.image->file);
  return Sha256Hex(bytes);
}

SweepPlan MakePlan(const std::filesystem::path& sweep_file, const std::string& version) {
  const YAML::Node root = LoadYaml(sweep_file);
  const SweepFile file{sweep_file.string(), fs::absolute(sweep_file).parent_path()};
  if (!root.IsMap()) file.Fail(root, "(top level)", "must be a map of keys");
  AllowOnly(file, root, "",
            {"name", "scenarios", "seeds", "filter_seed", "variants", "compare", "threads_per_run",
             "slurm"});
  SweepPlan plan;
  plan.sweep_file = fs::absolute(sweep_file).lexically_normal().string();
  plan.version = version;
  plan.name = root["name"] ? root["name"].as<std::string>() : sweep_file.stem().string();
  const std::vector<fs::path> scenario_files = ReadScenarioFiles(file, root["scenarios"]);
  if (!root["seeds"]) file.Fail(root, "seeds", "is required");
  const SeedSpec seeds = ReadSeeds(file, root["seeds"]);
  std::optional<std::uint64_t> fixed_filter_seed;
  if (root["filter_seed"] &&
      !(root["filter_seed"].IsScalar() && root["filter_seed"].Scalar() == "same")) {
    fixed_filter_seed = ReadSeed(file, root["filter_seed"], "filter_seed");
  }
  const std::vector<Variant> variants = ReadVariants(file, root["variants"]);
  for (const Variant& v : variants) plan.variants.push_back(v.name);
  plan.comparisons = ReadComparisons(file, root["compare"], variants);
  if (root["threads_per_run"]) {
    const YAML::Node threads = root["threads_per_run"];
    const std::uint64_t value = ReadSeed(file, threads, "threads_per_run");
    if (value == 0 || value > 1024) file.Fail(threads, "threads_per_run", "must be in 1..1024");
    plan.threads_per_run = static_cast<std::size_t>(value);
  }
  plan.slurm = ReadSlurm(file, root["slurm"]);

  std::set<std::string> names;
  for (const fs::path& scenario_file : scenario_files) {
    const dpsim::Scenario base = dpsim::LoadScenario(scenario_file);  // the file's own errors
    const YAML::Node scenario_root = LoadYaml(scenario_file);
    if (!names.insert(base.name).second) {
      file.Fail(root["scenarios"], "scenarios", "two scenario files are named '" + base.name + "'");
    }
    CheckName(file, root["scenarios"], "scenarios", base.name);
    plan.scenarios.push_back(base.name);
    for (const Variant& variant : variants) {
      for (const std::uint64_t seed : seeds.For(base.seed)) {
        PlannedRun run;
        run.index = plan.runs.size();
        run.scenario = base.name;
        run.scenario_file = scenario_file.string();
        run.variant = variant.name;
        run.seed = seed;
        run.filter_seed = fixed_filter_seed.value_or(seed);
        run.dir = fmt::format("runs/{}/{}/seed-{}", base.name, variant.name, seed);
        for (const PlannedRun& other : plan.runs) {
          if (other.dir == run.dir)
            file.Fail(root["seeds"], "seeds", "seed " + std::to_string(seed) + " appears twice");
        }
        const ResolvedRun resolved =
            Resolve(file, scenario_file, scenario_root, base.name, variant, seed, run.filter_seed);
        run.input_yaml = resolved.input_yaml;
        run.expect = resolved.expect;
        run.input_hash = InputHash(version, run.input_yaml, scenario_file);
        plan.runs.push_back(std::move(run));
      }
    }
  }
  return plan;
}

void WritePlan(const SweepPlan& plan, const std::filesystem::path& dir) {
  nlohmann::ordered_json json;
  json["format"] = 1;
  json["name"] = plan.name;
  json["sweep_file"] = plan.sweep_file;
  json["version"] = plan.version;
  json["threads_per_run"] = plan.threads_per_run;
  json["scenarios"] = plan.scenarios;
  json["variants"] = plan.variants;
  json["comparisons"] = nlohmann::ordered_json::array();
  for (const auto& [a, b] : plan.comparisons) json["comparisons"].push_back({a, b});
  json["slurm"] = {
      {"partition", plan.slurm.partition}, {"time", plan.slurm.time}, {"mem", plan.slurm.mem},
      {"account", plan.slurm.account},     {"qos", plan.slurm.qos},   {"extra", plan.slurm.extra}};
  json["runs"] = nlohmann::ordered_json::array();
  for (const PlannedRun& run : plan.runs) {
    const fs::path input = dir / run.dir / kRunInputFile;
    fs::create_directories(input.parent_path());
    std::error_code ignored;
    if (!fs::exists(input, ignored) || ReadBytes(input) != run.input_yaml) {
      WriteFileAtomically(input, run.input_yaml);
    }
    nlohmann::ordered_json expect = nlohmann::ordered_json::object();
    for (const auto& [key, bound] : run.expect) expect[key] = bound;
    json["runs"].push_back({{"index", run.index},
                            {"scenario", run.scenario},
                            {"scenario_file", run.scenario_file},
                            {"variant", run.variant},
                            {"seed", run.seed},
                            {"filter_seed", run.filter_seed},
                            {"dir", run.dir},
                            {"input_hash", run.input_hash},
                            {"expect", expect}});
  }
  WriteFileAtomically(dir / "plan.json", json.dump(2) + "\n");
}

SweepPlan ReadPlan(const std::filesystem::path& dir) {
  const fs::path path = dir / "plan.json";
  if (!fs::is_regular_file(path)) {
    throw InputError(path.string(), 0, "", "no plan here: is this a sweep folder?");
  }
  SweepPlan plan;
  try {
    const nlohmann::json json = nlohmann::json::parse(ReadBytes(path));
    if (json.at("format").get<int>() != 1) throw std::runtime_error("unknown format");
    plan.name = json.at("name").get<std::string>();
    plan.sweep_file = json.at("sweep_file").get<std::string>();
    plan.version = json.at("version").get<std::string>();
    plan.threads_per_run = json.at("threads_per_run").get<std::size_t>();
    plan.scenarios = json.at("scenarios").get<std::vector<std::string>>();
    plan.variants = json.at("variants").get<std::vector<std::string>>();
    for (const auto& pair : json.at("comparisons")) {
      plan.comparisons.emplace_back(pair.at(0).get<std::string>(), pair.at(1).get<std::string>());
    }
    const auto& slurm = json.at("slurm");
    plan.slurm.partition = slurm.at("partition").get<std::string>();
    plan.slurm.time = slurm.at("time").get<std::string>();
    plan.slurm.mem = slurm.at("mem").get<std::string>();
    plan.slurm.account = slurm.at("account").get<std::string>();
    plan.slurm.qos = slurm.at("qos").get<std::string>();
    plan.slurm.extra = slurm.at("extra").get<std::vector<std::string>>();
    for (const auto& r : json.at("runs")) {
      PlannedRun run;
      run.index = r.at("index").get<std::size_t>();
      run.scenario = r.at("scenario").get<std::string>();
      run.scenario_file = r.at("scenario_file").get<std::string>();
      run.variant = r.at("variant").get<std::string>();
      run.seed = r.at("seed").get<std::uint64_t>();
      run.filter_seed = r.at("filter_seed").get<std::uint64_t>();
      run.dir = r.at("dir").get<std::string>();
      run.input_hash = r.at("input_hash").get<std::string>();
      run.expect = r.at("expect").get<std::map<std::string, double>>();
      if (run.index != plan.runs.size()) throw std::runtime_error("run indices out of order");
      plan.runs.push_back(std::move(run));
    }
  } catch (const std::exception& e) {
    throw InputError(path.string(), 0, "", std::string("malformed plan: ") + e.what());
  }
  return plan;
}

}  // namespace dpslam::cli
