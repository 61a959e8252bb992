#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "sim/metrics/scoring.h"
#include "sim/sweep/sweep.h"

/// A sweep's results on disk (docs/sweeps.md):
/// - sweep.json: the plan (sweep file, fingerprint, axes, runs, shard), written first;
/// - journal.jsonl: append-only, one JSON line per finished run, each flushed and fsynced before
///   the next run is reported done — what survives a kill;
/// - results.csv (one row per run and variant) and summary.csv (per grid point and variant: mean,
///   std, median, p95 over the repeats), written atomically from the journal(s), streaming, so
///   memory does not grow with the number of runs (an index of 16 bytes per run apart).
namespace armsim::sim {

/// What a finished run leaves in the journal.
struct SweepRecord {
  std::size_t index = 0;
  std::string status;   ///< "ok" | "failed"
  std::string message;  ///< why it failed
  /// per variant, in the sweep's order: every scalar metric of metrics.json as a flat dotted path
  /// (timing excluded: results must not depend on the machine)
  std::vector<std::pair<std::string, Json>> variants;
  double wall_s = 0.0;
};

/// Every finite-or-not number (and boolean, as 0/1) of a metrics object under its dotted path, in
/// the object's order; arrays and strings are left out, and so are the `timing` and `expect`
/// blocks and the seed (results.csv gives it a column of its own).
Json FlattenMetrics(const Json& metrics);

/// The journal of one output folder. Thread-safe appends.
class SweepJournal {
 public:
  /// Opens (creating) DIR/journal.jsonl for appending. A last line cut short by a kill (no
  /// newline) is cut off first. Throws std::runtime_error naming the file.
  explicit SweepJournal(const std::string& dir);
  ~SweepJournal();
  SweepJournal(const SweepJournal&) = delete;
  SweepJournal& operator=(const SweepJournal&) = delete;

  /// The runs already in the journal (read when opened).
  const std::set<std::size_t>& done() const { return done_; }
  /// Appends one line and fsyncs. Throws std::runtime_error (e.g. disk full).
  void Append(const SweepRecord& record);

 private:
  std::string path_;
  int fd_ = -1;
  std::set<std::size_t> done_;
  std::mutex mutex_;
};

/// Which runs a folder holds: shard I of N takes the runs k with k mod N = I − 1 (1/1: all).
struct Shard {
  int index = 1, count = 1;
  bool Holds(std::size_t run) const {
    return static_cast<int>(run % static_cast<std::size_t>(count)) == index - 1;
  }
  std::size_t RunsOf(std::size_t total) const;
  std::string Text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

/// Writes DIR/sweep.json (the plan: everything `armsim sweep merge` needs, and the fingerprint),
/// or — when it exists (resume) — checks that it is the plan of this very sweep and shard.
/// Throws ScenarioError ("DIR holds the results of another sweep …").
void WriteOrCheckPlan(const SweepSpec& spec, const std::string& dir, const Shard& shard);

/// A folder's plan as written by WriteOrCheckPlan: the sweep (without re-reading its files), its
/// fingerprint and shard. Throws ScenarioError naming the folder when absent or unreadable.
struct SweepPlan {
  SweepSpec spec;
  std::string fingerprint;
  Shard shard;
};
SweepPlan ReadPlan(const std::string& dir);

/// summary.csv's statistics of one metric over the repeats of a point (ok runs only).
struct RepeatStats {
  std::size_t n = 0;
  double mean = 0, std = 0, median = 0, p95 = 0, p25 = 0, p75 = 0, min = 0, max = 0;
};
/// Linear-interpolation percentiles (the "type 7" of R and NumPy's default); std is the sample
/// standard deviation (n − 1), 0 for one repeat. Non-finite values are left out (n counts the
/// finite ones); no finite value: every field NaN.
RepeatStats StatsOf(std::vector<double> v);

/// For the plots: the statistics of spec.plot_metrics at every point and variant.
struct PointStats {
  std::size_t point = 0, variant = 0;
  std::vector<RepeatStats> metrics;  ///< one per spec.plot_metrics entry
};

struct SweepTally {
  std::size_t expected = 0;  ///< runs the folders should hold (the sweep's, or a shard's)
  std::size_t ok = 0, failed = 0;
  std::vector<std::size_t> missing;  ///< expected runs no journal holds (first 20)
  std::size_t missing_count = 0;
  std::vector<PointStats> plot;  ///< point-major, then variant
};

/// Reads the journals of `dirs` (one folder, or the shards of a sweep) and writes
/// OUT/results.csv and OUT/summary.csv atomically, rows in run order whatever order the runs
/// finished in; `expected` says which runs the journals should hold (a run in two journals counts
/// once). Throws std::runtime_error on a journal that is corrupt in its middle, or an output that
/// cannot be written.
/// With write_journal (merge), OUT/journal.jsonl is rewritten too, atomically, with every run's
/// line once and in run order: the merged folder is then a whole sweep's folder that can itself
/// be merged again or resumed.
SweepTally WriteSweepTables(const SweepSpec& spec, const std::vector<std::string>& dirs,
                            const Shard& expected, const std::string& out_dir,
                            bool write_journal = false);

}  // namespace armsim::sim
