#include "cli/verbs.hpp"

namespace dpslam::cli {

VerbMain AddEvalVerb(CLI::App& app) {
  CLI::App* command = app.add_subcommand("eval", "(not built yet)");
  command->allow_extras();
  return [] { return NotBuiltYet("eval"); };
}

}  // namespace dpslam::cli
