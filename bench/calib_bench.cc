// armsim_calib_bench: time of one accelerometer calibration on 30 static poses (σ = 0.01 g),
// one core, for each solver (docs/calibration.md). The trial's seed changes per iteration range
// so the figure is not one lucky draw.
#include <benchmark/benchmark.h>

#include "calib_synthetic.h"
#include "tracker/calib_solvers.h"

namespace {

using namespace armsim::tracker;

template <typename Fit, typename Params>
void RunSolver(benchmark::State& state, Fit fit, const Params& params) {
  std::vector<calib_synthetic::Trial> trials;
  for (int s = 1; s <= 20; ++s) trials.push_back(calib_synthetic::MakeTrial(s, 30, 0.01));
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& t = trials[i % trials.size()];
    CalibrationResult r = fit(t.fit_poses_g, params, i);
    benchmark::DoNotOptimize(r.objective);
    ++i;
  }
}

void BM_Linear(benchmark::State& state) {
  const auto t = calib_synthetic::MakeTrial(1, 30, 0.01);
  for (auto _ : state) benchmark::DoNotOptimize(FitEllipsoidLinear(t.fit_poses_g).objective);
}
void BM_LmUpper9(benchmark::State& state) { RunSolver(state, FitLm, LmParams{}); }
void BM_LmFull12(benchmark::State& state) {
  LmParams p;
  p.parameterisation = CalibParameterisation::kFull12;
  RunSolver(state, FitLm, p);
}
void BM_AcorUpper9(benchmark::State& state) { RunSolver(state, FitAcor, AcorParams{}); }
void BM_AcorFull12(benchmark::State& state) {
  AcorParams p;
  p.parameterisation = CalibParameterisation::kFull12;
  RunSolver(state, FitAcor, p);
}
void BM_AcoPaperFull12Abs(benchmark::State& state) {
  RunSolver(state, FitAcoPaper, AcoPaperParams{});
}
void BM_AcoPaperFull12Squared(benchmark::State& state) {
  AcoPaperParams p;
  p.objective = CalibObjective::kSquared;
  RunSolver(state, FitAcoPaper, p);
}
void BM_AcoPaperUpper9Abs(benchmark::State& state) {
  AcoPaperParams p;
  p.parameterisation = CalibParameterisation::kUpper9;
  RunSolver(state, FitAcoPaper, p);
}
void BM_Objective30(benchmark::State& state) {
  const auto t = calib_synthetic::MakeTrial(1, 30, 0.01);
  const Eigen::Matrix3Xd poses = PackPoses(t.fit_poses_g);
  for (auto _ : state) {
    benchmark::DoNotOptimize(EvaluateObjective(CalibObjective::kSquared, t.truth, poses));
  }
}

BENCHMARK(BM_Objective30);
BENCHMARK(BM_Linear)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LmUpper9)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LmFull12)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AcorUpper9)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AcorFull12)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AcoPaperFull12Abs)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AcoPaperFull12Squared)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AcoPaperUpper9Abs)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
