#include "cli/verbs.hpp"

namespace dpslam::cli {

VerbMain AddRunVerb(CLI::App& app) {
  CLI::App* command = app.add_subcommand("run", "(not built yet)");
  command->allow_extras();
  return [] { return NotBuiltYet("run"); };
}

}  // namespace dpslam::cli
