#include "sweep_cmd.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>

#include "exit_codes.h"
#include "render/sweep_figures.h"
#include "render/sweep_plot.h"
#include "sim/io/errors.h"
#include "sim/io/file_names.h"
#include "sim/sweep/slurm.h"
#include "sim/sweep/sweep.h"
#include "sim/sweep/sweep_results.h"
#include "sim/sweep/sweep_runner.h"

namespace armsim::apps {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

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
  } catch (const sim::InputError& e) {  // a corrupt journal
    std::fprintf(stderr, "armsim %s: error: %s\n", cmd, e.what());
    return kBadInput;
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "armsim %s: error: %s\n", cmd, e.what());
    return kOutputFailed;
  }
  std::vector<std::string> written;
  if (plots && tally.missing_count == 0) {
    try {
      if (early != nullptr && !early->error.empty()) throw std::runtime_error(early->error);
      written =
          render::PlotSweep(spec, tally, out, early != nullptr ? early->plotter.get() : nullptr);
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
  sim::SweepRunOptions o;
  o.shard = ParseShard(st.shard);
  o.dir = st.out_dir.empty()
              ? (fs::path("out") / "sweeps" / sim::SafeFolderName(spec.name)).string()
              : st.out_dir;
  o.resume = st.resume;
  o.jobs =
      st.jobs > 0 ? st.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const sim::Shard& shard = o.shard;
  std::unique_ptr<Progress> progress;
  std::size_t todo_count = 0;
  o.on_plan = [&](std::size_t todo, std::size_t in_shard, int jobs) {
    if (!st.quiet) {
      std::fprintf(
          stderr,
          "armsim sweep: %s: %zu points × %d repeats × %zu variant(s)%s; %zu runs to do%s, %d "
          "worker%s\n",
          spec.name.c_str(), spec.PointCount(), spec.repeats, spec.VariantNames().size(),
          shard.count > 1
              ? (", shard " + shard.Text() + " (" + std::to_string(in_shard) + " runs)").c_str()
              : "",
          todo,
          todo < in_shard
              ? (" (" + std::to_string(in_shard - todo) + " already journalled)").c_str()
              : "",
          jobs, jobs == 1 ? "" : "s");
    }
    progress = std::make_unique<Progress>(st.quiet, todo, "armsim sweep " + spec.name);
    todo_count = todo;
  };
  o.on_run_done = [&](bool failed) { progress->Done(failed); };
  o.stop_requested = [] { return g_stop != 0; };
  // the plots' SweepPlotter loads its fonts and makes two page buffers (~30 ms, nearly all the
  // buffers' first page faults; the plots are drawn on the CPU, with no OpenGL context to make):
  // this thread makes it while the workers run, off the serial tail
  const bool plots = !st.no_plots && shard.count == 1;
  EarlyPlotter early;
  o.meanwhile = [&] {
    if (plots && !spec.plot_metrics.empty() && todo_count > 0) {
      try {
        early.plotter = std::make_unique<render::SweepPlotter>();
      } catch (const std::exception& e) {
        early.error = e.what();
      }
    }
  };
  g_stop = 0;
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  sim::SweepRunSummary run;
  try {
    run = sim::RunSweepRuns(spec, o);
  } catch (const sim::OutputError& e) {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    std::fprintf(stderr, "armsim sweep: error: %s\n", e.what());
    return kOutputFailed;
  } catch (...) {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    throw;
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (run.interrupted) {
    progress->Interrupted();
    std::fprintf(
        stderr,
        "armsim sweep: interrupted; %zu of %zu runs journalled in %s; continue with --resume\n",
        run.journalled, spec.RunCount(), o.dir.c_str());
    return kIncomplete;
  }
  if (!st.quiet && run.todo > 0)
    std::fprintf(stderr, "armsim sweep: %zu runs in %.2f s (%.1f runs/s, %d worker%s)\n", run.todo,
                 run.wall_s, static_cast<double>(run.todo) / run.wall_s, run.jobs,
                 run.jobs == 1 ? "" : "s");
  // a shard's plots would show a share of the points: the merge draws them
  return Finish(spec, {o.dir}, shard, o.dir, plots, st.quiet, "sweep", /*merge=*/false, &early);
}

int Merge(const SweepCliState& st) {
  sim::SweepSpec spec;
  try {
    spec = sim::WriteMergedPlan(st.merge_dirs, st.merge_out);
  } catch (const sim::OutputError& e) {
    std::fprintf(stderr, "armsim sweep merge: error: %s\n", e.what());
    return kOutputFailed;
  }
  return Finish(spec, st.merge_dirs, sim::Shard{}, st.merge_out, !st.no_plots, st.quiet,
                "sweep merge", /*merge=*/true);
}

int Slurm(const SweepCliState& st, const char* argv0) {
  sim::SlurmOptions o;
  o.sweep_file = st.slurm_file;
  o.out_dir = st.slurm_out;
  o.array = st.array;
  o.cpus_per_task = st.cpus_per_task;
  o.partition = st.partition;
  o.account = st.account;
  o.time_limit = st.time_limit;
  o.mem = st.mem;
  o.armsim_path = st.armsim_path;
  if (o.armsim_path.empty()) {
    std::error_code ec;
    o.armsim_path = fs::canonical("/proc/self/exe", ec).string();
    if (ec) o.armsim_path = fs::absolute(argv0).string();
  }
  sim::SlurmScripts scripts;
  try {
    scripts = sim::WriteSlurmScripts(o);
  } catch (const sim::OutputError& e) {
    std::fprintf(stderr, "armsim sweep slurm: error: %s\n", e.what());
    return kOutputFailed;
  }
  if (!st.quiet)
    std::printf(
        "wrote %s/{shards.sbatch, merge.sbatch, submit.sh}: %zu runs in %d shards; submit with\n  "
        "bash %s/submit.sh\n",
        scripts.dir.c_str(), scripts.runs, st.array, scripts.dir.c_str());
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
