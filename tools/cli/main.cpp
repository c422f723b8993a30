// dpslam: DP-SLAM and its simulator testbed, one program with git-style verbs.

#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <utility>
#include <vector>

#include "dpslam/error.hpp"
#include "cli/exit_codes.hpp"
#include "cli/verbs.hpp"

namespace dpslam::cli {

int NotBuiltYet(const char* verb) {
  fmt::print(stderr, "dpslam {}: not built yet\n", verb);
  return kExitBadUsage;
}

}  // namespace dpslam::cli

int main(int argc, char** argv) {
  using namespace dpslam::cli;
  CLI::App app{"dpslam: DP-SLAM (Eliazar & Parr) with a Box2D simulator-in-the-loop testbed"};
  app.set_version_flag("--version", std::string("dpslam ") + DPSLAM_VERSION);
  app.require_subcommand(1);

  std::vector<std::pair<CLI::App*, VerbMain>> verbs;
  auto add = [&](VerbMain (*add_verb)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    VerbMain run = add_verb(app);
    verbs.emplace_back(app.get_subcommands({})[before], std::move(run));
  };
  add(AddInfoVerb);
  add(AddSimulateVerb);
  add(AddMapVerb);
  add(AddEvalVerb);
  add(AddRunVerb);
  add(AddFitMotionVerb);
  add(AddSweepVerb);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadUsage;
  }

  try {
    for (auto& [command, run] : verbs) {
      if (command->parsed()) return run();
    }
  } catch (const dpslam::InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitBadInput;
  }
  return kExitBadUsage;
}
