// RunSweepRuns and WriteMergedPlan (sim/sweep/sweep_runner.h) on the smoke sweep (8 short runs):
// the plan and per-run callbacks, the folder's journal and plan, refusing a used folder unless
// resumed, a resume with nothing left, a stop before the first run, a shard's share, and merged
// plans (shard 1/1; folders of different sweeps refused).
#include "sim/sweep/sweep_runner.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sim/io/errors.h"
#include "sim/sweep/sweep.h"
#include "sim/sweep/sweep_results.h"
#include "test_util.h"

namespace armsim::sim {
namespace {
namespace fs = std::filesystem;

constexpr std::size_t kSmokeRuns = 8;  // scenarios/sweeps/smoke.yaml: 2 × 2 points × 2 repeats

/// What the callbacks saw.
struct Calls {
  int plans = 0, done = 0, failed = 0, meanwhile = 0;
  std::size_t todo = 0, in_shard = 0;
  int jobs = 0;
};

/// A scratch folder per test, removed afterwards.
class SweepRunnerTest : public testing::ScratchTest {
 protected:
  static SweepSpec Smoke() { return LoadSweep(testing::SourcePath("scenarios/sweeps/smoke.yaml")); }
  /// Options for `sub` under the scratch folder, every callback counted into `calls`.
  SweepRunOptions Options(const std::string& sub, Calls& calls) const {
    SweepRunOptions o;
    o.dir = (dir_ / sub).string();
    o.jobs = 2;
    o.on_plan = [&calls](std::size_t todo, std::size_t in_shard, int jobs) {
      ++calls.plans;
      calls.todo = todo;
      calls.in_shard = in_shard;
      calls.jobs = jobs;
    };
    o.on_run_done = [&calls](bool failed) {
      ++calls.done;
      calls.failed += failed;
    };
    o.meanwhile = [&calls] { ++calls.meanwhile; };
    return o;
  }
  /// A sweep of its own (another name, base file, axis and seed): another fingerprint.
  std::string WriteOtherSweep() const {
    const fs::path p = dir_ / "other.yaml";
    std::ofstream out(p);
    out << "name: other\nbase: " << testing::SourcePath("scenarios/paper_square.yaml")
        << "\naxes: [{key: motion.laps, values: [1]}]\n";
    return p.string();  // flushed as `out` closes
  }
  static std::size_t Lines(const std::string& text) {
    return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  }
};

TEST_F(SweepRunnerTest, RunsEverySmokeRunThenRefusesTheFolderUnlessResumed) {
  const SweepSpec spec = Smoke();
  ASSERT_EQ(spec.RunCount(), kSmokeRuns);

  Calls calls;
  const SweepRunOptions o = Options("full", calls);
  const SweepRunSummary s = RunSweepRuns(spec, o);
  EXPECT_EQ(calls.plans, 1);
  EXPECT_EQ(calls.todo, kSmokeRuns);
  EXPECT_EQ(calls.in_shard, kSmokeRuns);
  EXPECT_EQ(calls.jobs, 2);
  EXPECT_EQ(calls.done, 8);
  EXPECT_EQ(calls.failed, 0);     // every smoke combination is a valid scenario
  EXPECT_EQ(calls.meanwhile, 1);  // once, while the workers run
  EXPECT_EQ(s.todo, kSmokeRuns);
  EXPECT_EQ(s.journalled, kSmokeRuns);
  EXPECT_EQ(s.jobs, 2);
  EXPECT_FALSE(s.interrupted);
  const fs::path dir = o.dir;
  ASSERT_TRUE(fs::is_regular_file(dir / "journal.jsonl"));
  ASSERT_TRUE(fs::is_regular_file(dir / "sweep.json"));
  EXPECT_EQ(Lines(Read(dir / "journal.jsonl")), kSmokeRuns);  // one line per run

  // the same folder again, without resume: refused, and the journal is left as it was
  const std::string journal = Read(dir / "journal.jsonl");
  EXPECT_THROW(RunSweepRuns(spec, o), ScenarioError);
  EXPECT_EQ(Read(dir / "journal.jsonl"), journal);

  // resumed: nothing left to do
  Calls again;
  SweepRunOptions r = Options("full", again);
  r.resume = true;
  const SweepRunSummary rs = RunSweepRuns(spec, r);
  EXPECT_EQ(again.plans, 1);
  EXPECT_EQ(again.todo, 0u);
  EXPECT_EQ(again.in_shard, kSmokeRuns);
  EXPECT_EQ(again.done, 0);
  EXPECT_EQ(rs.todo, 0u);
  EXPECT_EQ(rs.journalled, kSmokeRuns);
  EXPECT_FALSE(rs.interrupted);
  EXPECT_EQ(Read(dir / "journal.jsonl"), journal);
}

TEST_F(SweepRunnerTest, ACorruptJournalIsBadInputNotAFailedRun) {
  Calls calls;
  SweepRunOptions o = Options("corrupt", calls);
  RunSweepRuns(Smoke(), o);
  const fs::path journal = fs::path(o.dir) / "journal.jsonl";
  const std::string good = Read(journal);
  o.resume = true;
  // a line without its status, one with an unknown status, one that is not JSON
  for (const char* line : {"{\"run\": 0, \"variants\": []}", "{\"run\": 0, \"status\": \"maybe\"}",
                           "{\"run\": 0, \"status\": \"ok\"}", "not json"}) {
    SCOPED_TRACE(line);
    std::ofstream(journal, std::ios::app) << line << "\n";
    try {
      RunSweepRuns(Smoke(), o);
      FAIL() << "a corrupt line was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(
          std::string(e.what()).find("corrupt journal line at byte " + std::to_string(good.size())),
          std::string::npos)
          << e.what();
    }
    std::ofstream(journal, std::ios::trunc) << good;
  }
}

TEST_F(SweepRunnerTest, StopRequestedFromTheStartRunsNothing) {
  Calls calls;
  SweepRunOptions o = Options("stopped", calls);
  o.stop_requested = [] { return true; };
  const SweepRunSummary s = RunSweepRuns(Smoke(), o);
  EXPECT_TRUE(s.interrupted);
  EXPECT_EQ(s.journalled, 0u);
  EXPECT_EQ(s.todo, kSmokeRuns);  // the plan was made; none of it was done
  EXPECT_EQ(calls.done, 0);
  EXPECT_EQ(Lines(Read(fs::path(o.dir) / "journal.jsonl")), 0u);
}

TEST_F(SweepRunnerTest, ShardRunsItsShareAndMergesIntoAWholeSweepsPlan) {
  // shard 1 of 4 holds runs 0 and 4 (k mod 4 = 0)
  const SweepSpec spec = Smoke();
  Calls calls;
  SweepRunOptions o = Options("shard_1", calls);
  o.shard = Shard{1, 4};
  const SweepRunSummary s = RunSweepRuns(spec, o);
  EXPECT_EQ(calls.todo, 2u);
  EXPECT_EQ(calls.in_shard, 2u);
  EXPECT_EQ(calls.done, 2);
  EXPECT_EQ(s.journalled, 2u);
  const nlohmann::json plan = nlohmann::json::parse(Read(fs::path(o.dir) / "sweep.json"));
  EXPECT_EQ(plan["shard"].get<std::string>(), "1/4");

  const fs::path out = dir_ / "merged";
  const SweepSpec merged = WriteMergedPlan({o.dir}, out.string());
  EXPECT_EQ(merged.name, "smoke");
  EXPECT_EQ(merged.RunCount(), kSmokeRuns);
  ASSERT_TRUE(fs::is_regular_file(out / "sweep.json"));
  const nlohmann::json j = nlohmann::json::parse(Read(out / "sweep.json"));
  EXPECT_EQ(j["sweep"].get<std::string>(), "smoke");
  EXPECT_EQ(j["shard"].get<std::string>(), "1/1");
  EXPECT_EQ(j["runs"].get<std::size_t>(), kSmokeRuns);
  EXPECT_EQ(j["runs_in_shard"].get<std::size_t>(), kSmokeRuns);
  EXPECT_EQ(j["fingerprint"], plan["fingerprint"]);  // the very same sweep
  // merging again into the same folder checks it and keeps it
  const std::string text = Read(out / "sweep.json");
  EXPECT_NO_THROW(WriteMergedPlan({o.dir}, out.string()));
  EXPECT_EQ(Read(out / "sweep.json"), text);
}

TEST_F(SweepRunnerTest, FoldersOfDifferentSweepsAreNotMerged) {
  // plans alone (WriteOrCheckPlan): merging reads nothing but the folders' sweep.json
  const std::string other_file = WriteOtherSweep();
  const std::string a = (dir_ / "a").string(), b = (dir_ / "b").string();
  fs::create_directories(a);
  fs::create_directories(b);
  WriteOrCheckPlan(Smoke(), a, Shard{});
  WriteOrCheckPlan(LoadSweep(other_file), b, Shard{});
  const fs::path out = dir_ / "merged";
  EXPECT_THROW(WriteMergedPlan({a, b}, out.string()), ScenarioError);
  EXPECT_FALSE(fs::exists(out));  // refused before the folder is made
  // and a folder without a plan is not a sweep folder
  EXPECT_THROW(WriteMergedPlan({a, (dir_ / "empty").string()}, out.string()), ScenarioError);
  EXPECT_THROW(WriteMergedPlan({}, out.string()), ScenarioError);
}

TEST_F(SweepRunnerTest, MergedFolderOfAnotherSweepIsRefused) {
  const std::string other_file = WriteOtherSweep();
  const std::string a = (dir_ / "a").string(), out = (dir_ / "merged").string();
  fs::create_directories(a);
  fs::create_directories(out);
  WriteOrCheckPlan(Smoke(), a, Shard{});
  WriteOrCheckPlan(LoadSweep(other_file), out, Shard{});  // out already holds another sweep
  EXPECT_THROW(WriteMergedPlan({a}, out), ScenarioError);
}

}  // namespace
}  // namespace armsim::sim
