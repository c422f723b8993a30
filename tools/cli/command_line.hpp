#pragma once
// The command-line convention of every verb (README, "The dpslam program"). A verb registers
// its subcommand with AddVerb and its shared options with the Add* helpers below, so that the
// same idea has the same name, the same short name and the same checks everywhere:
//
//   -o,--output   where the verb writes: a folder (simulate, map, run; required) or a file
//                 (info, eval, fit-motion; default stdout or nothing)
//   -q,--quiet    no progress line and no summary (the results still go where they go)
//   --sim-seed    the simulation's seed (simulate, run)
//   --filter-seed the filter's seed (map, run)
//
// Every option that takes a value says its default in its description ("(default: ...)"),
// every verb's help ends with an example and the exit codes. Counts and numbers are checked
// while parsing: a negative, non-numeric, too large or out-of-range value is a usage error
// (exit 2) that names the option.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace dpslam::cli {

// Adds the subcommand `name` with its description; its help ends with `example` (a whole
// command line, "dpslam map ...") and the list of exit codes.
CLI::App* AddVerb(CLI::App& app, const std::string& name, const std::string& description,
                  const std::string& example);

// "DESCRIPTION (default: DEFAULT)", the form every option's help takes.
std::string WithDefault(const std::string& description, const std::string& default_text);

// -o,--output DIR, required: the folder the verb writes (created if needed).
CLI::Option* AddOutputFolder(CLI::App& verb, std::filesystem::path& dir, const std::string& what);
// -o,--output FILE, optional: the file the verb writes instead of `default_text`.
CLI::Option* AddOutputFile(CLI::App& verb, std::filesystem::path& file, const std::string& what,
                           const std::string& default_text);
// -q,--quiet: `what` says what it silences.
CLI::Option* AddQuiet(CLI::App& verb, bool& quiet, const std::string& what);
// --sim-seed N: the simulation's seed, over the scenario's `seed:`.
CLI::Option* AddSimSeed(CLI::App& verb, std::optional<std::uint64_t>& seed);
// --filter-seed N: the filter's seed, over `default_text` (the config's filter.seed).
CLI::Option* AddFilterSeed(CLI::App& verb, std::optional<std::uint64_t>& seed,
                           const std::string& default_text);

// NAME VALUE: a number option whose default is its current `value` (with `default_note`, e.g.
// the config key it mirrors, after it), checked by `check`.
CLI::Option* AddNumber(CLI::App& verb, const std::string& name, double& value,
                       const std::string& description, const std::string& type_name,
                       CLI::Validator check, const std::string& default_note = "");

// Validators, applied to the text before it is converted.
// A whole decimal number in [min, max] (no sign, no exponent, no hex).
CLI::Validator CountIn(std::uint64_t min, std::uint64_t max);
// A finite decimal number greater than `min` (or at least `min` when `inclusive`).
CLI::Validator NumberAbove(double min, bool inclusive);

}  // namespace dpslam::cli
