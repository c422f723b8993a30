// The filter's kernels in cell visits per second, beside the floor measured on the same machine
// (issue 12): a plain exact grid walk with the penetration likelihood over one dense array of
// statistics (no ancestry, no cache). Run:
//   build/release/bin/dpslam_kernel_bench [--particles=50] [--scans=60] [--repeats=5]
//       [--csv=FILE]
// The state is real: the flat filter (one thread) maps the first `scans` scans of loop5 with
// P particles; the kernels then run on the next scan at the P particles' poses:
//  - floor: FullBeamLikelihood over a dense grid holding the best particle's map;
//  - beam likelihood: FullBeamLikelihood through AncestryMap::View with every cache row built;
//  - cache row build: the same after BeginEpoch (every row built anew), minus the above, per row;
//  - map update: TraceBeamUpdate + AncestryMap::Observe for P new leaves, beam by beam across
//    the particles as the engine runs it (every visit creates its entry, rows built on the way);
//  - ancestry maintenance: half the new leaves deleted with their lineages, the rest merged
//    (DeleteLineage + MergeOnlyChildren), in entries handled per second.
// Times are the thread's CPU time; repeatable kernels report the minimum over `repeats` runs.

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <limits>
#include <vector>

#include "bench/bench_support.hpp"
#include "dpslam/filter/flat_filter.hpp"

namespace {

using dpslam::AncestryMap;
using dpslam::Beam;
using dpslam::BeamModel;
using dpslam::CellStats;
using dpslam::Pose2;

// CPU time of the calling thread, seconds: on a shared machine it is much steadier than the wall
// clock (it still includes the cache misses other processes cause).
double ThreadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
double Seconds(double since) { return ThreadSeconds() - since; }

// Laser origins (cells) and world beam directions of every (particle, beam).
struct BeamSet {
  std::vector<double> x, y, c, s;
  std::vector<const Beam*> beam;
  std::vector<std::size_t> particle;
};

BeamSet MakeBeamSet(const std::vector<Pose2>& poses, const std::vector<Beam>& beams,
                    const Pose2& mounting, double cpm) {
  BeamSet set;
  for (std::size_t p = 0; p < poses.size(); ++p) {
    const Pose2 laser = dpslam::LaserPose(poses[p], mounting);
    for (const Beam& beam : beams) {
      set.x.push_back(laser.x * cpm);
      set.y.push_back(laser.y * cpm);
      set.c.push_back(std::cos(laser.theta + beam.angle_rad));
      set.s.push_back(std::sin(laser.theta + beam.angle_rad));
      set.beam.push_back(&beam);
      set.particle.push_back(p);
    }
  }
  return set;
}

// Runs FullBeamLikelihood over the set with lookup(particle) -> (cx, cy) -> const CellStats*;
// returns the sum (kept so that the work is not optimised away).
template <class MakeLookup>
double Likelihoods(const BeamSet& set, const BeamModel& model, MakeLookup&& make_lookup) {
  double sum = 0.0;
  for (std::size_t i = 0; i < set.x.size(); ++i) {
    sum += dpslam::FullBeamLikelihood(make_lookup(set.particle[i]), model, set.x[i], set.y[i],
                                      set.c[i], set.s[i], *set.beam[i]);
  }
  return sum;
}

// The best particle's map as a dense array: the floor's plain grid.
struct DenseGrid {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  std::vector<CellStats> cells;  // distance 0: unseen
  const CellStats* At(int cx, int cy) const {
    const int x = cx - x0;
    const int y = cy - y0;
    if (x < 0 || y < 0 || x >= w || y >= h) return nullptr;
    const CellStats* stats = &cells[static_cast<std::size_t>(y) * w + x];
    return stats->distance == 0.0 ? nullptr : stats;
  }
};

struct KernelRow {
  const char* name;
  double visits = 0.0;
  double seconds = 0.0;
  const char* unit = "cell visits";
};

}  // namespace

int main(int argc, char** argv) {
  using dpslam::bench::FlagValue;
  const std::size_t particles = std::stoul(FlagValue(argc, argv, "particles", "50"));
  const std::size_t scans = std::stoul(FlagValue(argc, argv, "scans", "60"));
  const int repeats = std::stoi(FlagValue(argc, argv, "repeats", "5"));
  const std::string csv_path = FlagValue(argc, argv, "csv", "");

  dpslam::bench::BenchInput input = dpslam::bench::LoadBenchInput("loop5", scans + 1);
  dpslam::SlamOptions options = input.options;
  options.filter.max_memory_bytes = dpslam::bench::BenchMemoryBudget();
  options.filter.particles = particles;
  options.filter.samples = 10 * particles;
  options.filter.threads = 1;
  dpslam::FlatFilter filter(options);
  for (std::size_t i = 0; i < scans; ++i) filter.ProcessScan(input.scans[i]);
  AncestryMap& map = filter.Map();
  const BeamModel model(options.laser);
  const dpslam::LaserScan& next = input.scans[scans];
  const std::vector<Beam> beams = dpslam::PrepareBeams(next, options.laser);
  const BeamSet set = MakeBeamSet(filter.ParticlePoses(), beams,
                                  dpslam::LaserMounting(next, options.laser), model.cells_per_m);
  std::vector<AncestryMap::NodeId> leaves = filter.ParticleNodes();
  const std::size_t p_count = leaves.size();

  // Cell visits of the likelihood (one counting pass).
  double visits = 0.0;
  Likelihoods(set, model, [&](std::size_t p) {
    return [&, p](int cx, int cy) {
      visits += 1.0;
      return map.View(p, cx, cy);
    };
  });
  auto view_of = [&](std::size_t p) { return map.StopViewOf(p); };

  // Floor: the best particle's map in one dense array.
  DenseGrid grid;
  int x1 = 0, y1 = 0;
  map.CellBounds(grid.x0, grid.y0, x1, y1);
  grid.w = x1 - grid.x0;
  grid.h = y1 - grid.y0;
  grid.cells.assign(static_cast<std::size_t>(grid.w) * grid.h, CellStats{});
  map.ForEachCellOfLineage(leaves[filter.BestParticle()], [&](int cx, int cy, const CellStats& s) {
    grid.cells[static_cast<std::size_t>(cy - grid.y0) * grid.w + (cx - grid.x0)] = s;
  });
  double checksum = 0.0;
  double floor_s = std::numeric_limits<double>::infinity();
  double floor_visits = 0.0;
  Likelihoods(set, model, [&](std::size_t) {
    return [&](int cx, int cy) {
      floor_visits += 1.0;
      return grid.At(cx, cy);
    };
  });
  for (int r = 0; r < repeats; ++r) {
    const double start = ThreadSeconds();
    checksum += Likelihoods(set, model, [&](std::size_t) {
      return [&grid](int cx, int cy) { return grid.At(cx, cy); };
    });
    floor_s = std::min(floor_s, Seconds(start));
  }

  // Beam likelihood with rows built, and the row builds of a fresh epoch.
  double cached_s = std::numeric_limits<double>::infinity();
  for (int r = 0; r < repeats; ++r) {
    const double start = ThreadSeconds();
    checksum += Likelihoods(set, model, view_of);
    cached_s = std::min(cached_s, Seconds(start));
  }
  double fresh_s = std::numeric_limits<double>::infinity();
  std::size_t rows = 0;
  for (int r = 0; r < repeats; ++r) {
    map.BeginEpoch(leaves);
    const double start = ThreadSeconds();
    checksum += Likelihoods(set, model, view_of);
    fresh_s = std::min(fresh_s, Seconds(start));
    rows = map.CacheRows();
  }
  const double row_s = std::max(0.0, fresh_s - cached_s);
  const double nodes = static_cast<double>(map.NodeCount());

  // Map update for P new leaves.
  std::vector<AncestryMap::NodeId> children;
  for (AncestryMap::NodeId leaf : leaves) children.push_back(map.AddChild(leaf));
  map.BeginEpoch(children);
  double update_visits = 0.0;
  double start = ThreadSeconds();
  // Beam by beam across the particles, as FilterEngine::AddToMap does (the set is particle by
  // particle: element p * beams + b).
  for (std::size_t b = 0; b < beams.size(); ++b) {
    for (std::size_t p = 0; p < p_count; ++p) {
      const std::size_t i = p * beams.size() + b;
      dpslam::TraceBeamUpdate(model, set.x[i], set.y[i], set.c[i], set.s[i], *set.beam[i],
                              [&](int cx, int cy, double chord, bool hit) {
                                map.Observe(p, cx, cy, chord, hit);
                                update_visits += 1.0;
                              });
    }
  }
  const double update_s = Seconds(start);

  // Ancestry maintenance: odd new leaves die, the even ones merge into their parents.
  double handled = 0.0;
  std::vector<AncestryMap::NodeId> survivors;
  for (std::size_t j = 0; j < children.size(); ++j) {
    handled += static_cast<double>(map.EntriesOf(children[j]));
    if (j % 2 == 1) handled += static_cast<double>(map.EntriesOf(leaves[j]));
    if (j % 2 == 0 || children.size() == 1) survivors.push_back(children[j]);
  }
  start = ThreadSeconds();
  for (std::size_t j = 1; j < children.size(); j += 2) map.DeleteLineage(children[j]);
  map.MergeOnlyChildren(survivors);
  const double maintenance_s = Seconds(start);

  const std::vector<KernelRow> table = {
      {"floor: dense-grid beam likelihood", floor_visits, floor_s},
      {"beam likelihood (rows built)", visits, cached_s},
      {"cache row build", static_cast<double>(rows) * nodes, row_s, "node visits"},
      {"map update (new leaves)", update_visits, update_s},
      {"ancestry maintenance", handled, maintenance_s, "entries"},
  };
  std::printf("loop5, %zu scans mapped, P = %zu (%zu particles, %.0f ancestry nodes), %zu beams\n",
              scans, particles, p_count, nodes, beams.size());
  std::printf("%-36s %14s %12s %14s %10s\n", "kernel", "work", "seconds", "per second", "x floor");
  dpslam::bench::CsvTable csv({"kernel", "unit", "work", "seconds", "per_second", "floor_ratio"});
  const double floor_rate = floor_visits / floor_s;
  for (const KernelRow& row : table) {
    const double rate = row.visits / row.seconds;
    const bool comparable = row.unit == std::string("cell visits");
    std::printf("%-36s %14.0f %12.6f %14.4g %10s  (%s)\n", row.name, row.visits, row.seconds, rate,
                comparable ? dpslam::bench::Num(floor_rate / rate, 3).c_str() : "-", row.unit);
    csv.AddRow({row.name, row.unit, dpslam::bench::Num(row.visits, 10),
                dpslam::bench::Num(row.seconds, 6), dpslam::bench::Num(rate, 6),
                comparable ? dpslam::bench::Num(floor_rate / rate, 4) : ""});
  }
  std::printf("cache rows built per epoch: %zu (%.1f ns per row)\n", rows,
              1e9 * row_s / static_cast<double>(std::max<std::size_t>(rows, 1)));
  std::printf("(checksum %.6g)\n", checksum);
  csv.Write(csv_path);
  return 0;
}
