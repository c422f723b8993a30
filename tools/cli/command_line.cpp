#include "cli/command_line.hpp"

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <system_error>
#include <utility>

#include "cli/exit_codes.hpp"

namespace dpslam::cli {
namespace {

CLI::Validator NonEmptyPath() {
  return CLI::Validator(
      [](std::string& text) { return text.empty() ? std::string("the path is empty") : ""; }, "");
}

}  // namespace

CLI::App* AddVerb(CLI::App& app, const std::string& name, const std::string& description,
                  const std::string& example) {
  CLI::App* verb = app.add_subcommand(name, description);
  verb->footer(fmt::format("Example:\n  {}\n\n{}", example, kExitCodesHelp));
  return verb;
}

std::string WithDefault(const std::string& description, const std::string& default_text) {
  return fmt::format("{} (default: {})", description, default_text);
}

CLI::Option* AddOutputFolder(CLI::App& verb, std::filesystem::path& dir, const std::string& what) {
  return verb.add_option("-o,--output", dir, what + " (created if needed)")
      ->required()
      ->type_name("DIR")
      ->check(NonEmptyPath());
}

CLI::Option* AddOutputFile(CLI::App& verb, std::filesystem::path& file, const std::string& what,
                           const std::string& default_text) {
  return verb.add_option("-o,--output", file, WithDefault(what, default_text))
      ->type_name("FILE")
      ->check(NonEmptyPath());
}

CLI::Option* AddQuiet(CLI::App& verb, bool& quiet, const std::string& what) {
  return verb.add_flag("-q,--quiet", quiet, what);
}

CLI::Option* AddSimSeed(CLI::App& verb, std::optional<std::uint64_t>& seed) {
  return verb
      .add_option("--sim-seed", seed,
                  WithDefault("the simulation's random seed", "the scenario's seed:"))
      ->type_name("N")
      ->check(CountIn(0, UINT64_MAX));
}

CLI::Option* AddFilterSeed(CLI::App& verb, std::optional<std::uint64_t>& seed,
                           const std::string& default_text) {
  return verb
      .add_option("--filter-seed", seed, WithDefault("the filter's random seed", default_text))
      ->type_name("N")
      ->check(CountIn(0, UINT64_MAX));
}

CLI::Option* AddNumber(CLI::App& verb, const std::string& name, double& value,
                       const std::string& description, const std::string& type_name,
                       CLI::Validator check, const std::string& default_note) {
  const std::string default_text =
      fmt::format("{:g}", value) + (default_note.empty() ? "" : ", " + default_note);
  return verb.add_option(name, value, WithDefault(description, default_text))
      ->type_name(type_name)
      ->check(std::move(check));
}

CLI::Validator CountIn(std::uint64_t min, std::uint64_t max) {
  return CLI::Validator(
      [min, max](std::string& text) -> std::string {
        const bool digits_only =
            !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        if (!digits_only) {
          if (!text.empty() && text[0] == '-') return fmt::format("'{}' is negative", text);
          return fmt::format("'{}' is not a whole number", text);
        }
        std::uint64_t value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (error == std::errc::result_out_of_range || value > max) {
          return fmt::format("{} is too large (at most {})", text, max);
        }
        if (error != std::errc() || end != text.data() + text.size()) {
          return fmt::format("'{}' is not a whole number", text);
        }
        if (value < min) return fmt::format("{} is too small (at least {})", text, min);
        return {};
      },
      "");
}

CLI::Validator NumberAbove(double min, bool inclusive) {
  return CLI::Validator(
      [min, inclusive](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size()) {
          return fmt::format("'{}' is not a number", text);
        }
        if (!std::isfinite(value)) return fmt::format("'{}' is not a finite number", text);
        if (inclusive ? value < min : value <= min) {
          return fmt::format("{} must be {} {:g}", text, inclusive ? "at least" : "greater than",
                             min);
        }
        return {};
      },
      "");
}

}  // namespace dpslam::cli
