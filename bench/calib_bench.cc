// armsim_calib_bench: time of one accelerometer calibration on 30 static poses (σ = 0.01 g),
// one core, for each solver, and of the gyro's fit on a 500 s session (docs/calibration.md). The
// trial's seed changes per iteration range so the figure is not one lucky draw.
#include <benchmark/benchmark.h>

#include "calib_synthetic.h"
#include "gyro_synthetic.h"
#include "tracker/calib_solvers.h"
#include "tracker/triad_alignment.h"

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

// The gyro's T from the moves of a 500 s session at 100 Hz: 100 poses, each held 3 s after a
// 2 s move (99 moves, 20 000 gyro samples integrated per residual evaluation), noise 1e-3 rad/s.
void BM_GyroFit500s(benchmark::State& state) {
  const std::vector<GyroMove> moves =
      gyro_synthetic::Moves(gyro_synthetic::Poses(100), gyro_synthetic::TrueT(),
                            Eigen::Vector3d(0.01, -0.02, 0.015), 100.0, 2.0, 1e-3, 7);
  for (auto _ : state) {
    const GyroAlignmentResult r = FitGyroToAccel(moves, Eigen::Vector3d(0.01, -0.02, 0.015));
    benchmark::DoNotOptimize(r.T(0, 0));
    state.counters["iterations"] = r.iterations;
    state.counters["evaluations"] = static_cast<double>(r.evaluations);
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
BENCHMARK(BM_GyroFit500s)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
