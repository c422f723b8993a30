#include "cli/verbs.hpp"

namespace dpslam::cli {

VerbMain AddSimulateVerb(CLI::App& app) {
  CLI::App* command = app.add_subcommand("simulate", "(not built yet)");
  command->allow_extras();
  return [] { return NotBuiltYet("simulate"); };
}

}  // namespace dpslam::cli
