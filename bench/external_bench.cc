// Samples per second through the external-tracker protocol's pipes (docs/performance.md,
// "External trackers"): the harness formats both IMUs' samples, the program answers every
// upper-arm sample, the harness parses the rows into estimates. The programs: the protocol's
// echo (awk, a constant quaternion: the pipe and the parsing alone), the C++ example tracker
// (examples/trackers/complementary.cc), and the built-in tilt_compensated tracker in process for
// scale.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim/external/external_tracker.h"
#include "tracker/variants.h"

namespace {

using armsim::tracker::ImuSample;

// a sensor turning at 0.5 rad/s about a tilted axis, 100 Hz, exact gravity and field
std::vector<ImuSample> Stream(std::size_t n, double phase) {
  std::vector<ImuSample> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 0.01 * static_cast<double>(i), a = 0.5 * t + phase;
    ImuSample& s = out[i];
    s.t_s = t;
    s.gyr_radps = {0.1, 0.2, 0.5};
    s.acc_mps2 = {9.80665 * std::sin(a) * 0.1, 9.80665 * std::cos(a) * 0.1, -9.75};
    s.mag_uT = {20.0 * std::cos(a), -20.0 * std::sin(a), 45.0};
  }
  return out;
}

void RunExternal(benchmark::State& state, const std::vector<std::string>& command) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const std::vector<ImuSample> upper = Stream(n, 0.0), fore = Stream(n, 1.0);
  armsim::sim::ExternalTrackerSpec spec;
  spec.command = command;
  armsim::sim::ExternalRunInfo info;
  info.scenario = "bench";
  info.upper_rate_hz = info.fore_rate_hz = 100.0;
  std::size_t estimates = 0;
  for (auto _ : state) {
    armsim::sim::ExternalTracker t(spec, info,
                                   [&](const armsim::tracker::ArmEstimate&) { ++estimates; });
    for (std::size_t i = 0; i < n; ++i) t.AddFore(fore[i]), t.AddUpper(upper[i]);
    t.Finish();
  }
  benchmark::DoNotOptimize(estimates);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(2 * n));
  state.counters["rows_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * static_cast<double>(2 * n),
                         benchmark::Counter::kIsRate);
}

void BM_ExternalEcho(benchmark::State& state) {
  RunExternal(state, {ARMSIM_SOURCE_DIR "/tests/apps/external/echo_identity.sh"});
}
BENCHMARK(BM_ExternalEcho)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ExternalCppExample(benchmark::State& state) {
  RunExternal(state, {ARMSIM_EXAMPLE_TRACKER});
}
BENCHMARK(BM_ExternalCppExample)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BuiltinTiltCompensated(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const std::vector<ImuSample> upper = Stream(n, 0.0), fore = Stream(n, 1.0);
  const auto params = *armsim::tracker::ArmTrackerVariant("tilt_compensated");
  std::size_t estimates = 0;
  for (auto _ : state) {
    armsim::tracker::ArmTracker t(params,
                                  [&](const armsim::tracker::ArmEstimate&) { ++estimates; });
    for (std::size_t i = 0; i < n; ++i) t.AddFore(fore[i]), t.AddUpper(upper[i]);
    t.Finish();
  }
  benchmark::DoNotOptimize(estimates);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(2 * n));
}
BENCHMARK(BM_BuiltinTiltCompensated)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
