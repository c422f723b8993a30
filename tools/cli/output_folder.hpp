#pragma once
// The output folders of `simulate`, `map` and `run` (and `eval --report`): nothing stale,
// nothing half-written (README, "Output folders").
//
// - While a verb writes a folder, the folder holds the marker file `dpslam-incomplete`, written
//   before the first output and removed after the last. It names the verb and the stages still
//   to be written; a verb that fails or is stopped leaves it, so the folder says it is
//   incomplete. Every verb refuses an input file that lies in such a folder unless the input
//   belongs to a stage that was completed there (RequireComplete).
// - Outputs of an earlier run that this verb would not rewrite, and that were derived from what
//   it rewrites, are removed when the verb starts: `simulate` removes the old map, trajectory,
//   run.json, metrics and report; `map` removes the old metrics and report. Earlier stages stay
//   (they are this verb's inputs: `map DIR/log.clf -o DIR` keeps the log). Files dpslam does not
//   write are left alone.
// - Temporaries (`*.tmp.PID`) of processes that no longer exist are removed.

#include <filesystem>
#include <optional>
#include <string>

namespace dpslam::cli {

// The stages of the pipeline, each derived from the ones before it.
enum class OutputStage { kSimulation = 0, kMap = 1, kEvaluation = 2 };

// The stage whose verb writes a file of this name into an output folder; nullopt for names
// dpslam does not write. Simulation: log.clf, truth.tum, odometry.tum, events.csv, world.pgm,
// world.yaml, truth.relations, scenario.yaml. Map: map.pgm, map.yaml, map.png, trajectory.tum,
// trajectory.clf, run.json. Evaluation: metrics.json, report.html and the report's pictures
// (every .png other than map.png, and .gif, .webm, .mp4).
std::optional<OutputStage> StageOfOutput(const std::string& file_name);

// The marker's file name.
inline constexpr const char* kIncompleteMarker = "dpslam-incomplete";

class OutputFolder {
 public:
  // Prepares `dir` for `verb`, which writes the stages `first` to `last`: creates it, removes
  // dead temporaries and the outputs of stages after `last`, and writes the marker. Throws
  // dpslam::OutputError when `dir` is not a folder or cannot be created or written.
  OutputFolder(std::filesystem::path dir, std::string verb, OutputStage first, OutputStage last);
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  // Stage `stage` is complete: the marker lists only the stages still to come, and is removed
  // after the last.
  void Done(OutputStage stage);
  const std::filesystem::path& path() const { return dir_; }

 private:
  void WriteMarker() const;

  std::filesystem::path dir_;
  std::string verb_;
  int next_ = 0;  // the first stage not yet done
  int last_ = 0;
};

// Throws dpslam::InputError when `input` lies in a folder that holds the marker and its stage
// is not complete there (a name dpslam does not write counts as incomplete).
void RequireComplete(const std::filesystem::path& input);

}  // namespace dpslam::cli
