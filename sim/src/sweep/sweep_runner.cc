#include "sim/sweep/sweep_runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include "sim/io/atomic_file.h"
#include "sim/io/errors.h"
#include "sim/io/json.h"
#include "sim/io/output_folder.h"
#include "sim/model/mujoco_model.h"
#include "sim/run/run.h"

namespace armsim::sim {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

}  // namespace

SweepRunSummary RunSweepRuns(const SweepSpec& spec, const SweepRunOptions& opt) {
  const std::string& dir = opt.dir;
  const Shard& shard = opt.shard;
  const fs::path journal_path = fs::path(dir) / "journal.jsonl";
  if (!opt.resume && (fs::exists(journal_path) || fs::exists(fs::path(dir) / "sweep.json")))
    throw ScenarioError(dir +
                        ": already holds a sweep; --resume continues it, or choose another folder");
  // the base model, compiled once and shared read-only by the workers — loaded before anything is
  // written, so that a model that does not compile leaves no folder behind (each run copies it to
  // place its IMU sites: sim/run/run.h, RunOptions::model)
  ModelPtr shared;
  std::string shared_path;
  try {
    const Scenario sc0 = LoadScenario(spec.base, spec.set);
    shared = LoadModel(sc0.model);
    shared_path = sc0.model;
  } catch (const std::runtime_error& e) {
    throw ScenarioError(spec.base + ": model: " + e.what());
  }

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir + ": cannot create output folder: " + ec.message());
  const FolderLock lock(dir);  // one sweep at a time writes a folder's journal and plan
  WriteOrCheckPlan(spec, dir, shard);
  std::unique_ptr<SweepJournal> journal;
  try {
    journal = std::make_unique<SweepJournal>(dir);
  } catch (const InputError&) {
    throw;  // a corrupt journal: bad input (exit 2)
  } catch (const std::runtime_error& e) {
    throw OutputError(e.what());
  }
  std::vector<std::size_t> todo;
  for (std::size_t k = 0; k < spec.RunCount(); ++k)
    if (shard.Holds(k) && !journal->done().count(k)) todo.push_back(k);
  SweepRunSummary summary;
  summary.todo = todo.size();
  const int jobs = static_cast<int>(std::min<std::size_t>(
      static_cast<std::size_t>(std::max(1, opt.jobs)), std::max<std::size_t>(1, todo.size())));
  summary.jobs = jobs;
  if (opt.on_plan) opt.on_plan(todo.size(), shard.RunsOf(spec.RunCount()), jobs);

  std::atomic<std::size_t> next{0};
  std::atomic<bool> fatal{false}, stopped{false};
  std::string fatal_message;
  std::mutex mutex;  // fatal_message, on_run_done
  const std::vector<std::string> variant_names = spec.VariantNames();
  auto worker = [&] {
    // this worker's own mjData, for every run on the shared model (RunOptions::data)
    const DataPtr data = MakeData(shared.get());
    for (;;) {
      if (fatal) return;
      if (opt.stop_requested && opt.stop_requested()) {
        stopped = true;
        return;
      }
      const std::size_t i = next.fetch_add(1);
      if (i >= todo.size()) return;
      const SweepRun run = ExpandRun(spec, todo[i]);
      SweepRecord rec;
      rec.index = run.index;
      const auto t0 = Clock::now();
      try {
        const Scenario sc = SweepScenario(spec, run);
        RunOptions o;
        o.seed = run.seed;
        o.model = sc.model == shared_path ? shared.get() : nullptr;
        o.data = data.get();
        o.variant_metrics = true;
        o.keep_series = false;  // only the metrics are kept
        const RunResult r = RunScenario(sc, o);
        rec.status = "ok";
        rec.variants.emplace_back(variant_names[0], FlattenMetrics(r.metrics));
        for (std::size_t v = 0; v < r.variant_metrics.size() && v + 1 < variant_names.size(); ++v)
          rec.variants.emplace_back(variant_names[v + 1], FlattenMetrics(r.variant_metrics[v]));
      } catch (const std::exception& e) {
        // a bad combination of values, an unreachable motion: recorded, the sweep goes on
        rec.status = "failed";
        rec.message = e.what();
        rec.variants.clear();
      }
      rec.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
      try {
        journal->Append(rec);
      } catch (const std::runtime_error& e) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!fatal) fatal_message = e.what();
        fatal = true;
        return;
      }
      if (opt.on_run_done) {
        std::lock_guard<std::mutex> lock(mutex);
        opt.on_run_done(rec.status != "ok");
      }
    }
  };
  const auto t0 = Clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < jobs; ++t) pool.emplace_back(worker);
  if (opt.meanwhile) opt.meanwhile();
  for (std::thread& t : pool) t.join();
  summary.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (fatal) {
    throw OutputError(fatal_message +
                      " (the journal keeps every run finished before it; fix and --resume)");
  }
  summary.interrupted = stopped;
  summary.journalled = journal->done().size();
  return summary;
}

SweepSpec WriteMergedPlan(const std::vector<std::string>& dirs, const std::string& out) {
  if (dirs.empty()) throw ScenarioError("armsim sweep merge: give the folders to merge");
  std::vector<SweepPlan> plans;
  for (const std::string& d : dirs) plans.push_back(ReadPlan(d));
  for (std::size_t i = 1; i < plans.size(); ++i)
    if (plans[i].fingerprint != plans[0].fingerprint)
      throw ScenarioError(dirs[i] + ": a different sweep (" + plans[i].spec.name + ", " +
                          plans[i].fingerprint + ") from " + dirs[0] + " (" + plans[0].spec.name +
                          ", " + plans[0].fingerprint + ")");
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw OutputError(out + ": cannot create output folder: " + ec.message());
  // the merged folder is the whole sweep's: its plan says so (shard 1/1) and its journal holds
  // every merged run once, so that it can be merged again or resumed (to run missing runs)
  const std::string plan_path = (fs::path(out) / "sweep.json").string();
  if (fs::exists(plan_path)) {
    const SweepPlan existing = ReadPlan(out);
    if (existing.fingerprint != plans[0].fingerprint)
      throw ScenarioError(out + ": holds the results of another sweep (" + existing.spec.name +
                          ")");
  } else {
    // the plan text as the shards have it, with shard 1/1
    std::ifstream in((fs::path(dirs[0]) / "sweep.json").string());
    Json j = Json::parse(in);
    j["shard"] = "1/1";
    j["runs_in_shard"] = j["runs"];
    WriteFileAtomic(plan_path, DumpJson(j) + "\n");
  }
  return plans[0].spec;
}

}  // namespace armsim::sim
