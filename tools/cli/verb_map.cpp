#include "cli/verbs.hpp"

namespace dpslam::cli {

VerbMain AddMapVerb(CLI::App& app) {
  CLI::App* command = app.add_subcommand("map", "(not built yet)");
  command->allow_extras();
  return [] { return NotBuiltYet("map"); };
}

}  // namespace dpslam::cli
