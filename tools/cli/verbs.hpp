#pragma once
// Each verb registers its subcommand and returns the function that runs it after parsing.
// A verb returns an exit code (exit_codes.hpp) and reports bad input by throwing
// dpslam::InputError, which main() prints and turns into exit code 1.

#include <CLI/CLI.hpp>
#include <functional>

namespace dpslam::cli {

using VerbMain = std::function<int()>;

VerbMain AddInfoVerb(CLI::App& app);
VerbMain AddSimulateVerb(CLI::App& app);
VerbMain AddMapVerb(CLI::App& app);
VerbMain AddEvalVerb(CLI::App& app);
VerbMain AddRunVerb(CLI::App& app);
VerbMain AddFitMotionVerb(CLI::App& app);
VerbMain AddSweepVerb(CLI::App& app);

// Tells that a verb is not built yet and returns kExitBadUsage.
int NotBuiltYet(const char* verb);

}  // namespace dpslam::cli
