// WriteSlurmScripts (sim/sweep/slurm.h): the job-array, merge and submit scripts of the smoke
// sweep — files, owner-executable bits, the array range, bash quoting of the armsim path, the
// shard folders the merge names — and the bounds on --array.
#include "sim/sweep/slurm.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include "sim/io/errors.h"
#include "sim/sweep/sweep.h"
#include "test_util.h"

namespace armsim::sim {
namespace {
namespace fs = std::filesystem;

constexpr std::size_t kSmokeRuns = 8;  // scenarios/sweeps/smoke.yaml: 2 × 2 points × 2 repeats

/// A scratch folder per test, removed afterwards.
class SlurmTest : public testing::ScratchTest {
 protected:
  SlurmOptions Options(int array) const {
    SlurmOptions o;
    o.sweep_file = testing::SourcePath("scenarios/sweeps/smoke.yaml");
    o.out_dir = (dir_ / "out").string();
    o.armsim_path = "/opt/arm sim/bin/armsim";  // a space: must be quoted
    o.array = array;
    return o;
  }
  // the results folder as the scripts name it (absolute, normalised)
  std::string OutAbs() const { return fs::absolute(dir_ / "out").lexically_normal().string(); }
};

TEST_F(SlurmTest, WritesThreeOwnerExecutableScripts) {
  const SlurmScripts s = WriteSlurmScripts(Options(2));
  EXPECT_EQ(s.dir, (fs::path(OutAbs()) / "slurm").string());
  for (const char* f : {"shards.sbatch", "merge.sbatch", "submit.sh"}) {
    const fs::path p = fs::path(s.dir) / f;
    ASSERT_TRUE(fs::is_regular_file(p)) << p;
    EXPECT_NE(fs::status(p).permissions() & fs::perms::owner_exec, fs::perms::none) << p;
    EXPECT_EQ(Read(p).rfind("#!/bin/bash\n", 0), 0u) << p;
  }
  EXPECT_TRUE(fs::is_directory(fs::path(s.dir) / "logs"));
}

TEST_F(SlurmTest, RunsIsTheSweepsRunCount) {
  const SlurmScripts s = WriteSlurmScripts(Options(2));
  EXPECT_EQ(s.runs, kSmokeRuns);
  EXPECT_EQ(s.runs, LoadSweep(testing::SourcePath("scenarios/sweeps/smoke.yaml")).RunCount());
}

TEST_F(SlurmTest, ShardsScriptIsAnArrayRunningTheQuotedBinary) {
  const SlurmScripts s = WriteSlurmScripts(Options(2));
  const std::string shards = Read(fs::path(s.dir) / "shards.sbatch");
  EXPECT_NE(shards.find("#SBATCH --array=1-2\n"), std::string::npos) << shards;
  EXPECT_NE(shards.find("#SBATCH --job-name=armsim-smoke\n"), std::string::npos) << shards;
  EXPECT_NE(shards.find("#SBATCH --cpus-per-task=2\n"), std::string::npos) << shards;
  EXPECT_NE(shards.find("'/opt/arm sim/bin/armsim' sweep "), std::string::npos) << shards;
  EXPECT_NE(shards.find("--shard \"${i}/2\""), std::string::npos) << shards;
  EXPECT_NE(shards.find("'" + OutAbs() + "/shards/'"), std::string::npos) << shards;
  // empty options are left to the cluster
  EXPECT_EQ(shards.find("--partition"), std::string::npos);
  EXPECT_EQ(shards.find("--account"), std::string::npos);
  EXPECT_EQ(shards.find("--mem"), std::string::npos);
}

TEST_F(SlurmTest, MergeScriptNamesEveryShardFolder) {
  const SlurmScripts s = WriteSlurmScripts(Options(2));
  const std::string merge = Read(fs::path(s.dir) / "merge.sbatch");
  EXPECT_NE(merge.find("'/opt/arm sim/bin/armsim' sweep merge "), std::string::npos) << merge;
  EXPECT_NE(merge.find("'" + OutAbs() + "/shards/shard_1'"), std::string::npos) << merge;
  EXPECT_NE(merge.find("'" + OutAbs() + "/shards/shard_2'"), std::string::npos) << merge;
  EXPECT_EQ(merge.find("shard_3"), std::string::npos) << merge;
  EXPECT_NE(merge.find(" -o '" + OutAbs() + "'\n"), std::string::npos) << merge;
}

TEST_F(SlurmTest, SubmitScriptMakesTheMergeWaitForTheArray) {
  const SlurmScripts s = WriteSlurmScripts(Options(2));
  const std::string submit = Read(fs::path(s.dir) / "submit.sh");
  EXPECT_NE(submit.find("cd '" + s.dir + "'\n"), std::string::npos) << submit;
  EXPECT_NE(submit.find("--dependency=afterok:"), std::string::npos) << submit;
}

TEST_F(SlurmTest, ASingleQuoteInThePathIsQuotedForBash) {
  SlurmOptions o = Options(1);
  o.armsim_path = "/opt/o'brien/armsim";
  const SlurmScripts s = WriteSlurmScripts(o);
  // 'it'\''s': close the quote, an escaped quote, reopen
  EXPECT_NE(Read(fs::path(s.dir) / "shards.sbatch").find("'/opt/o'\\''brien/armsim' sweep "),
            std::string::npos);
}

// A newline in a value would be a command line of its own in the scripts, a blank would split an
// #SBATCH line: refused before anything is written.
TEST_F(SlurmTest, ControlCharactersAndBlanksInHeaderValuesAreRefused) {
  for (const auto& set : std::vector<std::function<void(SlurmOptions&)>>{
           [](SlurmOptions& o) { o.partition = "gpu\ntouch /tmp/pwned"; },
           [](SlurmOptions& o) { o.account = "a b"; },
           [](SlurmOptions& o) { o.time_limit = "01:00:00\r"; },
           [](SlurmOptions& o) { o.mem = "2G\n"; },
           [](SlurmOptions& o) { o.armsim_path = "/bin/armsim\nrm -rf ~"; },
           [this](SlurmOptions& o) { o.out_dir = (dir_ / "out\nx").string(); },
       }) {
    SlurmOptions o = Options(2);
    set(o);
    EXPECT_THROW(WriteSlurmScripts(o), ScenarioError);
    EXPECT_FALSE(fs::exists(dir_ / "out" / "slurm"));
  }
}

// submit.sh names the results folder single-quoted: a `$(...)` in it is text, not a command.
TEST_F(SlurmTest, SubmitScriptQuotesTheResultsFolder) {
  SlurmOptions o = Options(2);
  o.out_dir = (dir_ / "out$(touch pwned)").string();
  const SlurmScripts s = WriteSlurmScripts(o);
  const std::string submit = Read(fs::path(s.dir) / "submit.sh");
  const std::string out = fs::absolute(o.out_dir).lexically_normal().string();
  EXPECT_NE(submit.find("results in \"'" + out + "/' >&2\n"), std::string::npos) << submit;
}

TEST_F(SlurmTest, OptionalHeadersAppearWhenGiven) {
  SlurmOptions o = Options(2);
  o.partition = "short";
  o.account = "proj42";
  o.mem = "4G";
  o.cpus_per_task = 3;
  const std::string shards = Read(fs::path(WriteSlurmScripts(o).dir) / "shards.sbatch");
  EXPECT_NE(shards.find("#SBATCH --partition=short\n"), std::string::npos) << shards;
  EXPECT_NE(shards.find("#SBATCH --account=proj42\n"), std::string::npos) << shards;
  EXPECT_NE(shards.find("#SBATCH --mem=4G\n"), std::string::npos) << shards;
  EXPECT_NE(shards.find("#SBATCH --cpus-per-task=3\n"), std::string::npos) << shards;
  EXPECT_NE(shards.find("#SBATCH --time=01:00:00\n"), std::string::npos) << shards;
}

TEST_F(SlurmTest, ArrayMustBeWithinTheSweepsRuns) {
  EXPECT_THROW(WriteSlurmScripts(Options(0)), ScenarioError);
  EXPECT_THROW(WriteSlurmScripts(Options(-1)), ScenarioError);
  EXPECT_THROW(WriteSlurmScripts(Options(static_cast<int>(kSmokeRuns) + 1)), ScenarioError);
  EXPECT_FALSE(fs::exists(dir_ / "out"));  // refused before anything is written
  // the bounds themselves are allowed: one shard, or one run per shard
  EXPECT_NO_THROW(WriteSlurmScripts(Options(1)));
  EXPECT_NO_THROW(WriteSlurmScripts(Options(static_cast<int>(kSmokeRuns))));
}

TEST_F(SlurmTest, BadSweepFileIsAScenarioError) {
  SlurmOptions o = Options(2);
  o.sweep_file = (dir_ / "no_such_sweep.yaml").string();
  EXPECT_THROW(WriteSlurmScripts(o), ScenarioError);
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

}  // namespace
}  // namespace armsim::sim
