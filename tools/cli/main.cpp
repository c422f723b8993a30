// dpslam: DP-SLAM and its simulator testbed, one program with git-style verbs.

#include <fmt/core.h>
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cli/exit_codes.hpp"
#include "cli/verbs.hpp"
#include "dpslam/error.hpp"
#include "dpslam/io/atomic_file.hpp"

namespace dpslam::cli {

int NotBuiltYet(const char* verb) {
  fmt::print(stderr, "dpslam {}: not built yet\n", verb);
  return kExitBadUsage;
}

namespace {

// Options that were renamed; a command line that still uses one gets the new name.
struct RenamedOption {
  std::string_view old_name;
  std::string_view use_instead;
};
constexpr RenamedOption kRenamedOptions[] = {
    {"--seed", "--sim-seed (the simulation) or --filter-seed (the filter)"},
    {"--slam-seed", "--filter-seed"},
    {"--out", "-o/--output"},
};

// Levenshtein distance, for "did you mean".
std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string Lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// The usage error for a command line whose first argument is no verb: `problem` says what it is
// ("unknown verb 'mpa'"); near misses of a verb get a suggestion; then the list of verbs.
int NoVerb(const std::string& problem, const std::string& word,
           const std::vector<std::string>& verbs) {
  std::string list;
  std::string closest;
  std::size_t closest_distance = 3;  // suggest only near misses
  for (const std::string& verb : verbs) {
    list += (list.empty() ? "" : ", ") + verb;
    const std::size_t distance = EditDistance(Lowercase(word), verb);
    if (!word.empty() && distance < closest_distance) {
      closest_distance = distance;
      closest = verb;
    }
  }
  fmt::print(stderr, "dpslam: {}{}\nverbs: {} (dpslam VERB --help)\n", problem,
             closest.empty() ? "" : fmt::format(" (did you mean '{}'?)", closest), list);
  return kExitBadUsage;
}

// SIGINT, SIGTERM, SIGHUP: remove the temporaries of the outputs being written (the output
// folder keeps its incomplete marker) and exit 128 + the signal (130, 143, 129).
extern "C" void OnStopSignal(int signal) {
  dpslam::RemoveLiveTemporaries();
  constexpr char kMessage[] = "\ndpslam: stopped by a signal; temporary files removed\n";
  [[maybe_unused]] const ssize_t ignored = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
  ::_exit(kExitSignalBase + signal);
}

void InstallStopHandlers() {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
    sigaddset(&action.sa_mask, signal);  // one handler at a time
  }
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(signal, &action, nullptr);
}

}  // namespace
}  // namespace dpslam::cli

int main(int argc, char** argv) {
  using namespace dpslam::cli;
  InstallStopHandlers();
  CLI::App app{"dpslam: DP-SLAM (Eliazar & Parr) with a Box2D simulator-in-the-loop testbed",
               "dpslam"};
  app.set_version_flag("--version", std::string("dpslam ") + DPSLAM_VERSION);
  app.require_subcommand(1);
  app.footer(kExitCodesHelp);

  std::vector<std::pair<CLI::App*, VerbMain>> verbs;
  std::vector<std::string> verb_names;
  auto add = [&](VerbMain (*add_verb)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    VerbMain run = add_verb(app);
    CLI::App* command = app.get_subcommands({})[before];
    verbs.emplace_back(command, std::move(run));
    verb_names.push_back(command->get_name());
  };
  add(AddInfoVerb);
  add(AddSimulateVerb);
  add(AddMapVerb);
  add(AddEvalVerb);
  add(AddRunVerb);
  add(AddFitMotionVerb);
  add(AddSweepVerb);

  if (argc == 1) return NoVerb("no verb given", "", verb_names);
  const std::string first = argv[1];
  if (first[0] == '-') {
    if (first != "-h" && first != "--help" && first != "--version") {
      return NoVerb(fmt::format("unknown option '{}' before the verb", first), "", verb_names);
    }
  } else if (std::find(verb_names.begin(), verb_names.end(), first) == verb_names.end()) {
    return NoVerb(fmt::format("unknown verb '{}'", first), first, verb_names);
  }
  for (int i = 2; i < argc; ++i) {
    for (const RenamedOption& renamed : kRenamedOptions) {
      if (argv[i] == renamed.old_name) {
        fmt::print(stderr, "dpslam {}: {} was renamed: use {} (dpslam {} --help)\n", argv[1],
                   renamed.old_name, renamed.use_instead, argv[1]);
        return kExitBadUsage;
      }
    }
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const std::string verb = argc > 1 && argv[1][0] != '-' ? argv[1] : "";
    const std::string who = verb.empty() ? "dpslam" : "dpslam " + verb;
    fmt::print(stderr, "{}: {}\n({} --help shows the options)\n", who, e.what(), who);
    return kExitBadUsage;
  }

  try {
    for (auto& [command, run] : verbs) {
      if (command->parsed()) return run();
    }
  } catch (const dpslam::InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    // The budget (--max-memory) refuses what grows with the input before it is allocated; an
    // allocation refused below it means the machine or `ulimit -v` holds less than the budget.
    fmt::print(stderr,
               "error: out of memory: the system refused an allocation below the memory budget "
               "(--max-memory); give a smaller --max-memory, or fewer particles\n");
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitBadInput;
  }
  return kExitBadUsage;
}
