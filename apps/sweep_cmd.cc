#include "sweep_cmd.h"

#include <unistd.h>

#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "render/renderer.h"
#include "render/sweep_plot.h"
#include "sim/atomic_file.h"
#include "sim/mujoco_model.h"
#include "sim/run.h"
#include "sim/sweep.h"
#include "sim/sweep_results.h"

namespace armsim::apps {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr int kOk = 0, kOutputFailed = 3, kIncomplete = 4, kRunsFailed = 64;

int FailedStatus(std::size_t failed) {
  if (failed == 0) return kOk;
  return kRunsFailed + static_cast<int>(std::min<std::size_t>(failed, 63));
}

// SIGINT / SIGTERM: finish the runs under way, journal them, stop (resume with --resume)
volatile std::sig_atomic_t g_stop = 0;
extern "C" void OnStopSignal(int) { g_stop = 1; }

sim::Shard ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  sim::Shard s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no /");
    std::size_t a = 0, b = 0;
    s.index = std::stoi(text.substr(0, slash), &a);
    s.count = std::stoi(text.substr(slash + 1), &b);
    if (a != slash || b != text.size() - slash - 1) throw std::invalid_argument("trailing text");
  } catch (const std::exception&) {
    throw sim::ScenarioError("--shard " + text + ": expected I/N, e.g. 2/8");
  }
  if (s.count < 1 || s.index < 1 || s.index > s.count)
    throw sim::ScenarioError("--shard " + text + ": need 1 ≤ I ≤ N");
  return s;
}

std::string Duration(double s) {
  char buf[64];
  if (!(s >= 0.0) || s > 1e7) return "?";
  if (s < 60.0)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 3600.0)
    std::snprintf(buf, sizeof buf, "%d min %02d s", static_cast<int>(s / 60),
                  static_cast<int>(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%d h %02d min", static_cast<int>(s / 3600),
                  static_cast<int>(s / 60) % 60);
  return buf;
}

/// Progress on stderr: a bar rewritten in place on a terminal; a plain line every 10 % or 10 s
/// otherwise (CI logs, Slurm output files).
class Progress {
 public:
  Progress(bool quiet, std::size_t total, std::string name)
      : quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1), total_(total), name_(std::move(name)) {}

  void Done(bool failed) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    if (failed) ++failed_;
    if (quiet_ || total_ == 0) return;
    const double t = std::chrono::duration<double>(Clock::now() - start_).count();
    const bool last = done_ == total_;
    if (tty_) {
      if (!last && t - last_print_s_ < 0.2) return;
    } else {
      const std::size_t decile = 10 * done_ / total_;
      if (!last && decile == last_decile_ && t - last_print_s_ < 10.0) return;
      last_decile_ = decile;
    }
    last_print_s_ = t;
    const double rate = t > 0.0 ? static_cast<double>(done_) / t : 0.0;
    const double eta = rate > 0.0 ? static_cast<double>(total_ - done_) / rate : -1.0;
    char fails[48] = "";
    if (failed_ > 0) std::snprintf(fails, sizeof fails, ", %zu failed", failed_);
    if (tty_) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(kWidth * done_ / total_);
      std::string bar(static_cast<std::size_t>(filled), '#');
      bar.resize(kWidth, '.');
      std::fprintf(stderr, "\r%s [%s] %zu/%zu runs, %.1f runs/s, ETA %s%s   ", name_.c_str(),
                   bar.c_str(), done_, total_, rate, last ? "0 s" : Duration(eta).c_str(), fails);
      if (last) std::fputc('\n', stderr);
    } else {
      std::fprintf(stderr, "%s: %zu/%zu runs (%zu%%), %.1f runs/s, ETA %s%s\n", name_.c_str(),
                   done_, total_, 100 * done_ / total_, rate, last ? "0 s" : Duration(eta).c_str(),
                   fails);
    }
  }
  void Interrupted() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (tty_ && !quiet_) std::fputc('\n', stderr);
  }

 private:
  std::mutex mutex_;
  bool quiet_, tty_;
  std::size_t total_, done_ = 0, failed_ = 0, last_decile_ = 0;
  std::string name_;
  Clock::time_point start_ = Clock::now();
  double last_print_s_ = -1.0;
};

bool ParseNumber(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return !s.empty() && end != s.c_str() && *end == '\0' && std::isfinite(out);
}

/// A value for a title: numbers to 3 significant digits (results.csv keeps the exact text).
std::string ShortValue(const std::string& s) {
  double v = 0.0;
  if (!ParseNumber(s, v)) return s;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string FileSafe(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) c = '_';
  return s;
}

/// plots/<metric>-vs-<axis>.png for every plot metric and every numeric axis: a line per variant
/// with its band over the repeats, a panel per combination of the other axes' values.
std::vector<std::string> WriteSweepPlots(const sim::SweepSpec& spec, const sim::SweepTally& tally,
                                         const std::string& dir, render::SweepPlotter* plotter) {
  std::vector<std::string> written;
  std::vector<std::pair<std::string, render::SweepFigure>> figures;
  if (tally.plot.empty()) return written;
  const fs::path plots = fs::path(dir) / "plots";
  fs::create_directories(plots);
  std::map<std::pair<std::size_t, std::size_t>, const sim::PointStats*> at;
  for (const sim::PointStats& p : tally.plot) at[{p.point, p.variant}] = &p;
  const std::vector<std::string> variants = spec.VariantNames();
  const std::size_t n_points = spec.PointCount();
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    std::vector<double> x(spec.axes[a].values.size());
    bool numeric = true;
    for (std::size_t i = 0; i < x.size(); ++i) numeric &= ParseNumber(spec.axes[a].values[i], x[i]);
    if (!numeric) continue;  // e.g. preset names: no x axis to draw them on
    // panels: one per combination of the other axes' value indices (zip: one panel)
    std::map<std::vector<std::size_t>, std::vector<std::size_t>> panel_points;
    for (std::size_t p = 0; p < n_points; ++p) {
      std::vector<std::size_t> idx = spec.PointIndices(p), other;
      if (!spec.zip)
        for (std::size_t b = 0; b < idx.size(); ++b)
          if (b != a) other.push_back(idx[b]);
      panel_points[other].push_back(p);
    }
    std::vector<std::vector<std::size_t>> keys;
    for (const auto& [k, pts] : panel_points) keys.push_back(k);
    std::vector<std::vector<std::size_t>> shown;
    const std::size_t max_panels = 12;
    for (std::size_t i = 0; i < std::min(keys.size(), max_panels); ++i)
      shown.push_back(
          keys[keys.size() <= max_panels ? i : i * (keys.size() - 1) / (max_panels - 1)]);
    for (std::size_t m = 0; m < spec.plot_metrics.size(); ++m) {
      render::SweepFigure fig;
      fig.title = spec.name + ": " + spec.plot_metrics[m] + " against " + spec.axes[a].name;
      if (shown.size() < keys.size())
        fig.title +=
            " (" + std::to_string(shown.size()) + " of " + std::to_string(keys.size()) + " panels)";
      fig.x_label = spec.axes[a].name;
      fig.y_label = spec.plot_metrics[m] + (spec.band == "std"      ? " (mean, band +-1 std)"
                                            : spec.band == "minmax" ? " (median, band min-max)"
                                                                    : " (median, band p25-p75)");
      fig.log_x = spec.axes[a].log;
      fig.log_y = spec.plot_log_y;
      for (const auto& key : shown) {
        render::SweepPanel panel;
        std::size_t o = 0;
        for (std::size_t b = 0; b < spec.axes.size() && !spec.zip; ++b) {
          if (b == a) continue;
          panel.title += (panel.title.empty() ? "" : ", ") + spec.axes[b].name + " = " +
                         ShortValue(spec.axes[b].values[key[o++]]);
        }
        if (panel.title.empty()) panel.title = spec.zip ? "axes in step (zip)" : "all points";
        for (std::size_t v = 0; v < variants.size(); ++v) {
          render::SweepSeries s;
          s.name = variants[v];
          s.rgb = render::SweepColor(static_cast<int>(v));
          for (std::size_t p : panel_points[key]) {
            const auto it = at.find({p, v});
            if (it == at.end()) continue;
            const sim::RepeatStats& st = it->second->metrics[m];
            s.x.push_back(x[spec.PointIndices(p)[a]]);
            if (spec.band == "std") {
              s.center.push_back(st.mean), s.lo.push_back(st.mean - st.std),
                  s.hi.push_back(st.mean + st.std);
            } else if (spec.band == "minmax") {
              s.center.push_back(st.median), s.lo.push_back(st.min), s.hi.push_back(st.max);
            } else {
              s.center.push_back(st.median), s.lo.push_back(st.p25), s.hi.push_back(st.p75);
            }
          }
          panel.series.push_back(std::move(s));
        }
        fig.panels.push_back(std::move(panel));
      }
      const fs::path out =
          plots / (FileSafe(spec.plot_metrics[m]) + "-vs-" + FileSafe(spec.axes[a].name) + ".png");
      figures.emplace_back(out.string(), std::move(fig));
      written.push_back(out.string());
    }
  }
  if (plotter != nullptr) {
    plotter->Write(figures);
  } else {
    render::WriteSweepPlots(figures);
  }
  return written;
}

/// The plot canvas made early (SweepPlotter), or why it could not be made.
struct EarlyPlotter {
  std::unique_ptr<render::SweepPlotter> plotter;
  std::string error;
};

/// Tables (and plots) from the journals of `dirs` into `out`; prints the tally. Returns the exit
/// status. `early`: a canvas made while the runs went (null: one is made here).
int Finish(const sim::SweepSpec& spec, const std::vector<std::string>& dirs,
           const sim::Shard& shard, const std::string& out, bool plots, bool quiet, const char* cmd,
           bool merge = false, EarlyPlotter* early = nullptr) {
  sim::SweepTally tally;
  try {
    tally = sim::WriteSweepTables(spec, dirs, shard, out, merge);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "armsim %s: error: %s\n", cmd, e.what());
    return kOutputFailed;
  }
  std::vector<std::string> written;
  if (plots && tally.missing_count == 0) {
    try {
      if (early != nullptr && !early->error.empty()) throw std::runtime_error(early->error);
      written =
          WriteSweepPlots(spec, tally, out, early != nullptr ? early->plotter.get() : nullptr);
    } catch (const std::exception& e) {
      std::fprintf(stderr,
                   "armsim %s: error: plots: %s (results.csv and summary.csv are written)\n", cmd,
                   e.what());
      return kOutputFailed;
    }
  }
  if (!quiet || tally.failed > 0 || tally.missing_count > 0) {
    std::printf(
        "%s: %zu of %zu runs ok, %zu failed%s; results in %s/ (results.csv, summary.csv%s)\n",
        spec.name.c_str(), tally.ok, tally.expected, tally.failed,
        tally.missing_count ? (", " + std::to_string(tally.missing_count) + " missing").c_str()
                            : "",
        out.c_str(),
        written.empty() ? ""
                        : (", plots/ with " + std::to_string(written.size()) + " PNG").c_str());
  }
  if (tally.missing_count > 0) {
    std::string list;
    for (std::size_t k : tally.missing) list += (list.empty() ? "" : ", ") + std::to_string(k);
    std::fprintf(stderr, "armsim %s: incomplete: %zu runs missing (%s%s)\n", cmd,
                 tally.missing_count, list.c_str(),
                 tally.missing_count > tally.missing.size() ? ", …" : "");
    return kIncomplete;
  }
  return FailedStatus(tally.failed);
}

int RunSweep(const SweepCliState& st) {
  const sim::SweepSpec spec = sim::LoadSweep(st.sweep_file);
  const sim::Shard shard = ParseShard(st.shard);
  const std::string dir =
      st.out_dir.empty() ? (fs::path("out") / "sweeps" / spec.name).string() : st.out_dir;
  const fs::path journal_path = fs::path(dir) / "journal.jsonl";
  if (!st.resume && (fs::exists(journal_path) || fs::exists(fs::path(dir) / "sweep.json")))
    throw sim::ScenarioError(
        dir + ": already holds a sweep; --resume continues it, or choose another folder");
  // the base model, compiled once and shared read-only by the workers — loaded before anything is
  // written, so that a model that does not compile leaves no folder behind (each run copies it to
  // place its IMU sites: sim/run.h, RunOptions::model)
  sim::ModelPtr shared;
  std::string shared_path;
  try {
    const sim::Scenario sc0 = sim::LoadScenario(spec.base, spec.set);
    shared = sim::LoadModel(sc0.model);
    shared_path = sc0.model;
  } catch (const std::runtime_error& e) {
    throw sim::ScenarioError(spec.base + ": model: " + e.what());
  }

  try {
    fs::create_directories(dir);
  } catch (const fs::filesystem_error& e) {
    std::fprintf(stderr, "armsim sweep: error: %s: cannot create output folder: %s\n", dir.c_str(),
                 e.what());
    return kOutputFailed;
  }
  sim::WriteOrCheckPlan(spec, dir, shard);
  std::unique_ptr<sim::SweepJournal> journal;
  try {
    journal = std::make_unique<sim::SweepJournal>(dir);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "armsim sweep: error: %s\n", e.what());
    return kOutputFailed;
  }
  std::vector<std::size_t> todo;
  for (std::size_t k = 0; k < spec.RunCount(); ++k)
    if (shard.Holds(k) && !journal->done().count(k)) todo.push_back(k);
  const std::size_t in_shard = shard.RunsOf(spec.RunCount());
  int jobs =
      st.jobs > 0 ? st.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs = static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(jobs), std::max<std::size_t>(1, todo.size())));
  if (!st.quiet) {
    std::fprintf(
        stderr,
        "armsim sweep: %s: %zu points × %d repeats × %zu variant(s)%s; %zu runs to do%s, %d "
        "worker%s\n",
        spec.name.c_str(), spec.PointCount(), spec.repeats, spec.VariantNames().size(),
        shard.count > 1
            ? (", shard " + shard.Text() + " (" + std::to_string(in_shard) + " runs)").c_str()
            : "",
        todo.size(),
        todo.size() < in_shard
            ? (" (" + std::to_string(in_shard - todo.size()) + " already journalled)").c_str()
            : "",
        jobs, jobs == 1 ? "" : "s");
  }

  g_stop = 0;
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  Progress progress(st.quiet, todo.size(), "armsim sweep " + spec.name);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> fatal{false};
  std::string fatal_message;
  std::mutex fatal_mutex;
  const std::vector<std::string> variant_names = spec.VariantNames();
  auto worker = [&] {
    // this worker's own mjData, for every run on the shared model (RunOptions::data)
    const sim::DataPtr data = sim::MakeData(shared.get());
    for (;;) {
      if (g_stop || fatal) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= todo.size()) return;
      const sim::SweepRun run = sim::ExpandRun(spec, todo[i]);
      sim::SweepRecord rec;
      rec.index = run.index;
      const auto t0 = Clock::now();
      try {
        const sim::Scenario sc = sim::SweepScenario(spec, run);
        sim::RunOptions o;
        o.seed = run.seed;
        o.model = sc.model == shared_path ? shared.get() : nullptr;
        o.data = data.get();
        o.variant_metrics = true;
        o.keep_series = false;  // only the metrics are kept
        const sim::RunResult r = sim::RunScenario(sc, o);
        rec.status = "ok";
        rec.variants.emplace_back(variant_names[0], sim::FlattenMetrics(r.metrics));
        for (std::size_t v = 0; v < r.variant_metrics.size() && v + 1 < variant_names.size(); ++v)
          rec.variants.emplace_back(variant_names[v + 1],
                                    sim::FlattenMetrics(r.variant_metrics[v]));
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
        std::lock_guard<std::mutex> lock(fatal_mutex);
        if (!fatal) fatal_message = e.what();
        fatal = true;
        return;
      }
      progress.Done(rec.status != "ok");
    }
  };
  const auto t0 = Clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < jobs; ++t) pool.emplace_back(worker);
  // the plots' SweepPlotter loads its fonts and makes two page buffers (~30 ms, nearly all the
  // buffers' first page faults; the plots are drawn on the CPU, with no OpenGL context to make):
  // this thread makes it while the workers run, off the serial tail
  const bool plots = !st.no_plots && shard.count == 1;
  EarlyPlotter early;
  if (plots && !spec.plot_metrics.empty() && !todo.empty()) {
    try {
      early.plotter = std::make_unique<render::SweepPlotter>();
    } catch (const std::exception& e) {
      early.error = e.what();
    }
  }
  for (std::thread& t : pool) t.join();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  if (fatal) {
    std::fprintf(stderr,
                 "armsim sweep: error: %s (the journal keeps every run finished before it; fix and "
                 "--resume)\n",
                 fatal_message.c_str());
    return kOutputFailed;
  }
  if (g_stop) {
    progress.Interrupted();
    std::fprintf(
        stderr,
        "armsim sweep: interrupted; %zu of %zu runs journalled in %s; continue with --resume\n",
        journal->done().size(), spec.RunCount(), dir.c_str());
    return kIncomplete;
  }
  if (!st.quiet && !todo.empty())
    std::fprintf(stderr, "armsim sweep: %zu runs in %.2f s (%.1f runs/s, %d worker%s)\n",
                 todo.size(), wall, static_cast<double>(todo.size()) / wall, jobs,
                 jobs == 1 ? "" : "s");
  journal.reset();
  // a shard's plots would show a share of the points: the merge draws them
  return Finish(spec, {dir}, shard, dir, plots, st.quiet, "sweep", /*merge=*/false, &early);
}

int Merge(const SweepCliState& st) {
  if (st.merge_dirs.empty())
    throw sim::ScenarioError("armsim sweep merge: give the folders to merge");
  std::vector<sim::SweepPlan> plans;
  for (const std::string& d : st.merge_dirs) plans.push_back(sim::ReadPlan(d));
  for (std::size_t i = 1; i < plans.size(); ++i)
    if (plans[i].fingerprint != plans[0].fingerprint)
      throw sim::ScenarioError(st.merge_dirs[i] + ": a different sweep (" + plans[i].spec.name +
                               ", " + plans[i].fingerprint + ") from " + st.merge_dirs[0] + " (" +
                               plans[0].spec.name + ", " + plans[0].fingerprint + ")");
  try {
    fs::create_directories(st.merge_out);
  } catch (const fs::filesystem_error& e) {
    std::fprintf(stderr, "armsim sweep merge: error: %s: cannot create output folder: %s\n",
                 st.merge_out.c_str(), e.what());
    return kOutputFailed;
  }
  // the merged folder is the whole sweep's: its plan says so (shard 1/1) and its journal holds
  // every merged run once, so that it can be merged again or resumed (to run missing runs)
  sim::SweepPlan whole = plans[0];
  const std::string plan_path = (fs::path(st.merge_out) / "sweep.json").string();
  if (fs::exists(plan_path)) {
    const sim::SweepPlan out = sim::ReadPlan(st.merge_out);
    if (out.fingerprint != whole.fingerprint)
      throw sim::ScenarioError(st.merge_out + ": holds the results of another sweep (" +
                               out.spec.name + ")");
  } else {
    // the plan text as the shards have it, with shard 1/1
    std::ifstream in((fs::path(st.merge_dirs[0]) / "sweep.json").string());
    sim::Json j = sim::Json::parse(in);
    j["shard"] = "1/1";
    j["runs_in_shard"] = j["runs"];
    try {
      sim::WriteFileAtomic(plan_path, j.dump(2) + "\n");
    } catch (const std::runtime_error& e) {
      std::fprintf(stderr, "armsim sweep merge: error: %s\n", e.what());
      return kOutputFailed;
    }
  }
  return Finish(whole.spec, st.merge_dirs, sim::Shard{}, st.merge_out, !st.no_plots, st.quiet,
                "sweep merge", /*merge=*/true);
}

/// A word for bash, single-quoted.
std::string Quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

int Slurm(const SweepCliState& st, const char* argv0) {
  const sim::SweepSpec spec =
      sim::LoadSweep(st.slurm_file);  // a bad file fails here, not on the cluster
  if (st.array < 1 ||
      static_cast<std::size_t>(st.array) > std::max<std::size_t>(1, spec.RunCount()))
    throw sim::ScenarioError("--array " + std::to_string(st.array) + ": must be in [1, " +
                             std::to_string(spec.RunCount()) + "] (the sweep's runs)");
  std::error_code ec;
  std::string armsim = st.armsim_path;
  if (armsim.empty()) {
    armsim = fs::canonical("/proc/self/exe", ec).string();
    if (ec) armsim = fs::absolute(argv0).string();
  }
  const std::string sweep = fs::absolute(st.slurm_file).lexically_normal().string();
  const std::string out = fs::absolute(st.slurm_out).lexically_normal().string();
  const fs::path sdir = fs::path(out) / "slurm";
  fs::create_directories(sdir / "logs", ec);
  if (ec) {
    std::fprintf(stderr, "armsim sweep slurm: error: %s: cannot create: %s\n", sdir.c_str(),
                 ec.message().c_str());
    return kOutputFailed;
  }
  const std::string n = std::to_string(st.array);
  auto header = [&](const std::string& job, const std::string& log) {
    std::string s = "#!/bin/bash\n";
    s += "# Generated by `armsim sweep slurm` for " + sweep + " (" +
         std::to_string(spec.RunCount()) + " runs in " + n +
         " shards). docs/sweeps.md explains it.\n";
    s += "#SBATCH --job-name=" + job + "\n";
    s += "#SBATCH --output=" + (sdir / "logs" / log).string() + "\n";
    if (!st.partition.empty()) s += "#SBATCH --partition=" + st.partition + "\n";
    if (!st.account.empty()) s += "#SBATCH --account=" + st.account + "\n";
    if (!st.time_limit.empty()) s += "#SBATCH --time=" + st.time_limit + "\n";
    return s;
  };
  const std::string job = "armsim-" + FileSafe(spec.name);
  std::string shards = header(job, "shard_%a.out");
  shards += "#SBATCH --array=1-" + n + "\n";
  shards += "#SBATCH --cpus-per-task=" + std::to_string(st.cpus_per_task) + "\n";
  if (!st.mem.empty()) shards += "#SBATCH --mem=" + st.mem + "\n";
  shards += "set -uo pipefail\n";
  shards +=
      "i=\"${SLURM_ARRAY_TASK_ID:?run with sbatch, or set SLURM_ARRAY_TASK_ID=1.." + n + "}\"\n";
  shards += "# --resume: a requeued or restarted task continues its own journal\n";
  shards += Quote(armsim) + " sweep " + Quote(sweep) + " -o " + Quote(out + "/shards/") +
            "\"shard_${i}\" --shard \"${i}/" + n +
            "\" -j \"${SLURM_CPUS_PER_TASK:-1}\" --resume --no-plots\n";
  shards += "rc=$?\n";
  shards +=
      "# 64 + n: n runs failed and are recorded with their messages; the merge reports them\n";
  shards +=
      "if [ \"$rc\" -ge 64 ]; then echo \"shard ${i}: $((rc - 64)) run(s) failed (recorded)\"; "
      "exit 0; fi\n";
  shards += "exit \"$rc\"\n";
  std::string merge = header(job + "-merge", "merge.out");
  merge += "#SBATCH --cpus-per-task=1\n";
  merge += "set -uo pipefail\n";
  merge += Quote(armsim) + " sweep merge";
  for (int i = 1; i <= st.array; ++i)
    merge += " " + Quote(out + "/shards/shard_" + std::to_string(i));
  merge += " -o " + Quote(out) + "\n";
  merge += "rc=$?\n";
  merge +=
      "if [ \"$rc\" -ge 64 ]; then echo \"$((rc - 64)) run(s) failed (see results.csv)\"; exit 0; "
      "fi\n";
  merge += "exit \"$rc\"\n";
  std::string submit = "#!/bin/bash\n";
  submit +=
      "# Submits the shards as a job array and the merge as a job that waits for all of them.\n";
  submit += "# Prints the array's job id, then the merge's.\n";
  submit += "set -euo pipefail\n";
  submit += "cd " + Quote(sdir.string()) + "\n";
  submit += "array=$(sbatch --parsable shards.sbatch)\n";
  submit += "array=\"${array%%;*}\"\n";
  submit += "merge=$(sbatch --parsable --dependency=afterok:\"${array}\" merge.sbatch)\n";
  submit += "merge=\"${merge%%;*}\"\n";
  submit += "echo \"${array}\"\n";
  submit += "echo \"${merge}\"\n";
  submit += "echo \"armsim: submitted shards as job ${array} (array 1-" + n +
            ") and the merge as job ${merge}; "
            "results in " +
            out + "/\" >&2\n";
  try {
    sim::WriteFileAtomic((sdir / "shards.sbatch").string(), shards);
    sim::WriteFileAtomic((sdir / "merge.sbatch").string(), merge);
    sim::WriteFileAtomic((sdir / "submit.sh").string(), submit);
    for (const char* f : {"shards.sbatch", "merge.sbatch", "submit.sh"})
      fs::permissions(sdir / f, fs::perms::owner_exec | fs::perms::group_exec,
                      fs::perm_options::add);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armsim sweep slurm: error: %s\n", e.what());
    return kOutputFailed;
  }
  if (!st.quiet)
    std::printf(
        "wrote %s/{shards.sbatch, merge.sbatch, submit.sh}: %zu runs in %d shards; submit with\n  "
        "bash %s/submit.sh\n",
        sdir.c_str(), spec.RunCount(), st.array, sdir.c_str());
  return kOk;
}

}  // namespace

void AddSweepCommand(CLI::App& app, SweepCliState& st) {
  st.command = app.add_subcommand(
      "sweep",
      "Run a noise-parameter sweep (scenarios/sweeps/*.yaml): every grid point × repeats in "
      "parallel, journalled so that a killed sweep resumes; writes results.csv, summary.csv and "
      "plots/*.png. Exit 0 all runs ok, 2 bad input, 3 output failed, 4 incomplete, 64+n n runs "
      "failed");
  st.command->add_option("sweep", st.sweep_file, "Sweep file (YAML, docs/sweeps.md)");
  st.command->add_option("-o,--out", st.out_dir,
                         "Results folder (default: out/sweeps/<sweep name>)");
  st.command->add_option("-j,--jobs", st.jobs, "Worker threads (default: every core)")
      ->check(CLI::Range(1, 1024));
  st.command->add_flag("--resume", st.resume,
                       "Continue the sweep in the results folder: runs already in its journal are "
                       "kept, the others run");
  st.command->add_option("--shard", st.shard,
                         "Run only shard I of N (runs k with k mod N = I-1); merge the shards' "
                         "folders with `armsim sweep merge`");
  st.command->add_flag("-q,--quiet", st.quiet, "No progress output");
  st.command->add_flag("--no-plots", st.no_plots, "Do not draw plots/*.png");
  st.command->require_subcommand(0, 1);

  st.merge = st.command->add_subcommand(
      "merge", "Merge the folders of a sweep's shards (or pieces) into one results folder");
  st.merge->add_option("dirs", st.merge_dirs, "Shard results folders")->required();
  st.merge->add_option("-o,--out", st.merge_out, "Merged results folder")->required();
  st.merge->add_flag("-q,--quiet", st.quiet, "Less output");
  st.merge->add_flag("--no-plots", st.no_plots, "Do not draw plots/*.png");

  st.slurm = st.command->add_subcommand(
      "slurm",
      "Write a Slurm job-array script that runs the sweep's shards, a merge job that waits for "
      "them, and submit.sh that submits both");
  st.slurm->add_option("sweep", st.slurm_file, "Sweep file (YAML)")->required();
  st.slurm->add_option("-o,--out", st.slurm_out, "Results folder (scripts go to <out>/slurm/)")
      ->required();
  st.slurm->add_option("--array", st.array, "Number of shards = array tasks (default 4)")
      ->check(CLI::Range(1, 100000));
  st.slurm->add_option("--cpus-per-task", st.cpus_per_task, "Cores per array task (default 2)")
      ->check(CLI::Range(1, 1024));
  st.slurm->add_option("--partition", st.partition, "Slurm partition (default: the cluster's)");
  st.slurm->add_option("--account", st.account, "Slurm account");
  st.slurm->add_option("--time", st.time_limit, "Time limit per task (default 01:00:00)");
  st.slurm->add_option("--mem", st.mem, "Memory per task, e.g. 2G (default: the cluster's)");
  st.slurm->add_option("--armsim", st.armsim_path,
                       "armsim binary the jobs run (default: this one)");
  st.slurm->add_flag("-q,--quiet", st.quiet, "Less output");
}

int RunSweepCommand(const SweepCliState& st, const char* argv0) {
  if (*st.merge) return Merge(st);
  if (*st.slurm) return Slurm(st, argv0);
  if (st.sweep_file.empty())
    throw sim::ScenarioError("armsim sweep: give a sweep file (or merge / slurm; see --help)");
  return RunSweep(st);
}

}  // namespace armsim::apps
