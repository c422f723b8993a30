#include "cli/verbs.hpp"

namespace dpslam::cli {

VerbMain AddInfoVerb(CLI::App& app) {
  CLI::App* command = app.add_subcommand("info", "(not built yet)");
  command->allow_extras();
  return [] { return NotBuiltYet("info"); };
}

}  // namespace dpslam::cli
