#pragma once
// The animation of a run (issue 15; `dpslam run --animate`, `dpslam map --animate`): the map
// growing, the particles, the estimated path against the truth, the current scan, the rare
// events and the loss, as an animated PNG (APNG) that browsers play in an <img>.
//
// The map that grows is re-rendered from the outputs, not taken from the filter: the scans are
// laid down in order at the final estimate's poses (hits and traversals counted per cell), so
// it shows where the final best lineage put each scan; the particles are the filter's own after
// each iteration (FlatFilter::ParticlePoses, recorded by the map job). No filter change is needed.
//
// The APNG is written here (PNG frames from OpenCV, re-chunked as acTL / fcTL / fdAT with
// zlib's CRC-32): OpenCV's VideoWriter on Debian writes no container a browser plays
// everywhere. Each frame after the first stores only the pixels that changed (the others
// transparent, blended over the previous frame), which keeps the file small.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "dpslam/pose.hpp"
#include "dpslam/sensor_data.hpp"
#include "report/plots.hpp"

namespace dpslam::report {

// The particles after one iteration.
struct ParticleFrame {
  std::size_t scan = 0;  // the scan the iteration processed
  std::vector<Pose2> poses;
};

struct AnimationInputs {
  std::vector<LaserScan> scans;       // every scan fed, in order
  std::vector<Pose2> estimate;        // the estimate's pose of each scan (map frame)
  std::vector<double> scan_times_s;   // the timestamp of each scan
  std::vector<Pose2> truth;           // the true pose of each scan; empty without truth
  std::vector<ParticleFrame> particles;  // in scan order; may be empty
  std::vector<EventMark> events;         // drawn where the truth was, from their time on
  std::optional<double> lost_at_s;       // the lost-track mark, from then on
  std::size_t max_frames = 120;
  int max_side_px = 640;
  int frame_ms = 100;
  int last_frame_ms = 2500;
  std::size_t beam_stride = 2;  // every n-th beam laid into the growing map
};

// One frame of an APNG: PNG bytes (8-bit RGBA, as OpenCV writes a 4-channel image) of a
// region of the canvas at (x, y), shown for delay_ms.
struct ApngFrame {
  std::vector<std::uint8_t> png;
  int x = 0;
  int y = 0;
  int delay_ms = 100;
};

// Encodes the frames as one APNG that loops. The first frame sets the canvas size and must sit
// at (0, 0); later frames are blended over the canvas (transparent pixels keep what was there).
// Throws std::invalid_argument for no frames, bytes that are not PNG, a colour type other than
// the first frame's, or a frame outside the canvas.
std::vector<std::uint8_t> AssembleApng(const std::vector<ApngFrame>& frames);

// The animation of the file comment as APNG bytes. Throws std::invalid_argument when the
// estimate and the scans differ in length or there are no scans.
std::vector<std::uint8_t> DrawAnimationApng(const AnimationInputs& inputs);

}  // namespace dpslam::report
