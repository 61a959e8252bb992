#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/scenario/scenario.h"

/// A noise-parameter sweep (scenarios/sweeps/*.yaml, keys in docs/sweeps.md): a base scenario,
/// axes of scenario keys with their values, how the axes combine, the repeats per point, and the
/// tracker variants run on the very same signals. This module reads and expands the file; running
/// it is sim/sweep/sweep_runner.h, its results sim/sweep/sweep_results.h.
namespace armsim::sim {

/// One axis: a scenario key path (or several set to the same value, e.g. both IMUs' accelerometer
/// noise) and its values. Values are YAML scalars, kept as text: what `--set key=value` takes.
struct SweepAxis {
  std::string name;               ///< column name in results.csv (default: the first key)
  std::vector<std::string> keys;  ///< dotted scenario key paths
  std::vector<std::string> values;
  /// `labels`: what results.csv, summary.csv and plots show for each value (a motion or a sensor
  /// block is long YAML); empty: the values themselves
  std::vector<std::string> labels;
  bool log = false;  ///< from `logspace`: plots use a log axis
  /// what the tables show for value i
  const std::string& Shown(std::size_t i) const { return labels.empty() ? values[i] : labels[i]; }
  std::string where;  ///< "file:line:col" of the axis, for messages
};

/// One tracker variant: a `tracker:` block (as text) and its name.
struct SweepVariant {
  std::string name;
  std::string tracker_yaml;  ///< the variant's tracker mapping, YAML flow text
};

struct SweepSpec {
  std::string file;  ///< the sweep file as given
  std::string name;  ///< default: the file's stem
  std::string description;
  std::string base;                       ///< resolved path of the base scenario
  std::vector<std::string> set;           ///< fixed overrides "key=value", applied before the axes
  std::vector<SweepAxis> axes;            ///< ≥ 1
  bool zip = false;                       ///< mode: zip (axes advance together); default grid
  int repeats = 1;                        ///< seeds per point, ≥ 1
  std::uint64_t seed = 1;                 ///< the sweep's seed: run k gets RunSeed(seed, k)
  std::vector<SweepVariant> variants;     ///< empty: the base scenario's own tracker, as "scenario"
  std::vector<std::string> plot_metrics;  ///< metrics to plot (default: the headline four)
  std::string band = "iqr";  ///< plots' band: iqr (p25…p75) | minmax | std (mean ± std)
  bool plot_log_y = false;   ///< plots' metric axis in log10

  /// Grid points (cartesian product, first axis slowest) or zip points (axes' common length).
  std::size_t PointCount() const;
  std::size_t RunCount() const { return PointCount() * static_cast<std::size_t>(repeats); }
  /// The value index of every axis at point p.
  std::vector<std::size_t> PointIndices(std::size_t p) const;
  /// The variants' names in order ("scenario" when there are none).
  std::vector<std::string> VariantNames() const;
};

/// One run of the sweep: run index k = point · repeats + repeat.
struct SweepRun {
  std::size_t index = 0, point = 0;
  int repeat = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> values;     ///< one per axis, as the tables show it (its label)
  std::vector<std::string> overrides;  ///< spec.set, then "key=value" of every axis key
};

/// Each run's seed comes from the sweep's seed and the run's index alone (so any subset of a sweep
/// reproduces exactly), kept below 2^53 so it can also be written into a scenario file.
std::uint64_t RunSeed(std::uint64_t sweep_seed, std::size_t index);

SweepRun ExpandRun(const SweepSpec& spec, std::size_t index);

/// Reads and checks a sweep file. Errors (ScenarioError, one line, "FILE:LINE:COL: key: message")
/// for bad syntax, unknown keys, an empty axis, zero repeats, duplicate variant names — and, by
/// loading the base scenario once per axis value and once per variant, an axis key path the
/// scenario does not know, or a value or variant it rejects. Combinations of values are only
/// checked when their run starts (a failing combination is a failed run, not a bad file).
SweepSpec LoadSweep(const std::string& path);

/// The scenario of one run: the base with the run's overrides; with variants, the first variant
/// is the scenario's tracker and the others its `compare:` list (same signals). Throws
/// ScenarioError like LoadScenario.
Scenario SweepScenario(const SweepSpec& spec, const SweepRun& run);

/// A fingerprint of everything that decides the runs' results: the sweep file's expanded runs,
/// the variants, and the text of the base scenario. Resume and merge refuse folders of another
/// sweep.
std::string SweepFingerprint(const SweepSpec& spec);

}  // namespace armsim::sim
