#include "cli/output_folder.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <array>
#include <fstream>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "dpslam/error.hpp"
#include "dpslam/io/atomic_file.hpp"

namespace dpslam::cli {
namespace {

constexpr std::array<const char*, 3> kStageNames = {"simulation", "map", "evaluation"};

std::optional<int> StageFromName(std::string_view name) {
  for (std::size_t i = 0; i < kStageNames.size(); ++i) {
    if (name == kStageNames[i]) return static_cast<int>(i);
  }
  return std::nullopt;
}

// The first line of the marker ("dpslam map (pid 12) ...") and the stages of its "writing:"
// line.
struct Marker {
  std::string verb_line;
  std::vector<int> writing;
};

std::optional<Marker> ReadMarker(const std::filesystem::path& dir) {
  std::ifstream in(dir / kIncompleteMarker);
  if (!in) return std::nullopt;
  Marker marker;
  std::getline(in, marker.verb_line);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("writing:", 0) != 0) continue;
    std::istringstream words(line.substr(8));
    for (std::string word; words >> word;) {
      if (const std::optional<int> stage = StageFromName(word)) marker.writing.push_back(*stage);
    }
  }
  return marker;
}

}  // namespace

std::optional<OutputStage> StageOfOutput(const std::string& file_name) {
  static const std::array<std::pair<const char*, OutputStage>, 17> kNames = {{
      {"log.clf", OutputStage::kSimulation},
      {"truth.tum", OutputStage::kSimulation},
      {"odometry.tum", OutputStage::kSimulation},
      {"events.csv", OutputStage::kSimulation},
      {"world.pgm", OutputStage::kSimulation},
      {"world.yaml", OutputStage::kSimulation},
      {"truth.relations", OutputStage::kSimulation},
      {"scenario.yaml", OutputStage::kSimulation},
      {"map.pgm", OutputStage::kMap},
      {"map.yaml", OutputStage::kMap},
      {"map.png", OutputStage::kMap},
      {"trajectory.tum", OutputStage::kMap},
      {"trajectory.clf", OutputStage::kMap},
      {"run.json", OutputStage::kMap},
      {"metrics.json", OutputStage::kEvaluation},
      {"report.html", OutputStage::kEvaluation},
      {"track_health.json", OutputStage::kEvaluation},
  }};
  for (const auto& [name, stage] : kNames) {
    if (file_name == name) return stage;
  }
  const std::string extension = std::filesystem::path(file_name).extension().string();
  for (const char* picture : {".png", ".gif", ".webm", ".mp4"}) {
    if (extension == picture) return OutputStage::kEvaluation;
  }
  return std::nullopt;
}

OutputFolder::OutputFolder(std::filesystem::path dir, std::string verb, OutputStage first,
                           OutputStage last)
    : dir_(std::move(dir)),
      verb_(std::move(verb)),
      next_(static_cast<int>(first)),
      last_(static_cast<int>(last)) {
  std::error_code error;
  if (std::filesystem::exists(dir_, error) && !std::filesystem::is_directory(dir_, error)) {
    throw OutputError(dir_, "is not a directory");
  }
  std::filesystem::create_directories(dir_, error);
  if (error) throw OutputError(dir_, error.message());
  RemoveStaleTemporaries(dir_);
  WriteMarker();  // before anything is removed: a stop from here on leaves the folder marked
  for (const std::filesystem::directory_entry& entry :
       std::filesystem::directory_iterator(dir_, error)) {
    const std::optional<OutputStage> stage = StageOfOutput(entry.path().filename().string());
    if (stage && static_cast<int>(*stage) > last_ && entry.is_regular_file(error)) {
      std::filesystem::remove(entry.path(), error);
      if (error) throw OutputError(entry.path(), "cannot remove it: " + error.message());
    }
  }
}

void OutputFolder::WriteMarker() const {
  std::string writing;
  for (int stage = next_; stage <= last_; ++stage) {
    writing += std::string(" ") + kStageNames[static_cast<std::size_t>(stage)];
  }
  WriteFileAtomically(
      dir_ / kIncompleteMarker,
      fmt::format("dpslam {} (pid {}) is writing this folder, or failed or was stopped before it "
                  "finished.\nIts outputs are complete when this file is gone.\nwriting:{}\n",
                  verb_, ::getpid(), writing));
}

void OutputFolder::Done(OutputStage stage) {
  next_ = static_cast<int>(stage) + 1;
  if (next_ <= last_) {
    WriteMarker();
    return;
  }
  std::error_code error;
  std::filesystem::remove(dir_ / kIncompleteMarker, error);
  if (error) throw OutputError(dir_ / kIncompleteMarker, "cannot remove it: " + error.message());
}

void RequireComplete(const std::filesystem::path& input) {
  const std::filesystem::path dir =
      input.has_parent_path() ? input.parent_path() : std::filesystem::path(".");
  const std::optional<Marker> marker = ReadMarker(dir);
  if (!marker) return;
  const std::optional<OutputStage> stage = StageOfOutput(input.filename().string());
  if (stage) {
    const int index = static_cast<int>(*stage);
    bool pending = false;
    for (const int writing : marker->writing) pending = pending || writing == index;
    if (!pending) return;
  }
  throw InputError(input.string(), 0, "",
                   fmt::format("its folder is incomplete ({}: \"{}\"); rerun that verb or use "
                               "another folder",
                               (dir / kIncompleteMarker).string(), marker->verb_line));
}

}  // namespace dpslam::cli
