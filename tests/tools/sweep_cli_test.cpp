// `dpslam sweep` on the command line (issue 14): the Slurm batch script of --dry-run, the
// shipped sweep files' plans, and the exit codes of bad usage and bad input.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "testing/run_dpslam.hpp"

namespace dpslam {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::RunDpslam;

fs::path FreshDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("dpslam_sweep_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

TEST(SweepCli, SlurmDryRunWritesTheBatchScript) {
  const fs::path dir = FreshDir("dry");
  const auto result = RunDpslam("sweep tests/data/sweep/tiny.yaml -o '" + dir.string() +
                                "' --engine slurm --dry-run --array-throttle 3");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("8 of 8 runs pending"), std::string::npos) << result.out;
  const std::string expected =
      "#!/bin/bash\n"
      "# dpslam sweep tiny: one array task per pending run of " +
      dir.string() +
      "/plan.json\n"
      "#SBATCH --job-name=dpslam-tiny\n"
      "#SBATCH --array=0-7%3\n"
      "#SBATCH --output=" +
      dir.string() +
      "/slurm/task-%a.out\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --cpus-per-task=1\n"
      "#SBATCH --time=00:05:00\n"
      "#SBATCH --mem=1G\n"
      "#SBATCH --nice=10\n"
      "exec '" +
      fs::canonical(DPSLAM_BINARY).string() + "' sweep --run-index \"$SLURM_ARRAY_TASK_ID\" '" +
      dir.string() + "' -q\n";
  EXPECT_EQ(ReadText(dir / "slurm" / "sweep.sbatch"), expected);
  EXPECT_TRUE(fs::is_regular_file(dir / "plan.json"));
  EXPECT_TRUE(fs::is_regular_file(dir / "runs/tiny_turn/p10/seed-2/input.yaml"));
  EXPECT_FALSE(fs::exists(dir / "runs/tiny_turn/p10/seed-2/metrics.json"));
  fs::remove_all(dir);
}

TEST(SweepCli, ShippedSweepFilesMakeTheirPlans) {
  struct Shipped {
    const char* file;
    const char* pending;
    const char* array;
  };
  for (const Shipped& s :
       {Shipped{"fast", "30 of 30", "0-29"}, Shipped{"fast_filter_seed2", "24 of 24", "0-23"},
        Shipped{"particles_30_vs_100", "100 of 100", "0-99"},
        Shipped{"flat_vs_hierarchical", "100 of 100", "0-99"}}) {
    const fs::path dir = FreshDir(s.file);
    const auto result = RunDpslam(std::string("sweep scenarios/sweeps/") + s.file + ".yaml -o '" +
                                  dir.string() + "' --engine slurm --dry-run");
    ASSERT_EQ(result.exit_code, 0) << s.file << ": " << result.err;
    EXPECT_NE(result.out.find(s.pending), std::string::npos) << result.out;
    EXPECT_NE(
        ReadText(dir / "slurm" / "sweep.sbatch").find(std::string("--array=") + s.array + "\n"),
        std::string::npos);
    fs::remove_all(dir);
  }
}

TEST(SweepCli, BadUsageAndBadInput) {
  const fs::path dir = FreshDir("bad");
  EXPECT_EQ(RunDpslam("sweep tests/data/sweep/tiny.yaml").exit_code, 2);
  EXPECT_EQ(RunDpslam("sweep tests/data/sweep/tiny.yaml -o '" + dir.string() + "' --engine pbs")
                .exit_code,
            2);
  const auto missing = RunDpslam("sweep tests/data/sweep/nothing.yaml -o '" + dir.string() + "'");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("nothing.yaml"), std::string::npos) << missing.err;
  const auto no_plan = RunDpslam("sweep --collect '" + dir.string() + "'");
  EXPECT_EQ(no_plan.exit_code, 1);
  EXPECT_NE(no_plan.err.find("plan.json"), std::string::npos) << no_plan.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dpslam
