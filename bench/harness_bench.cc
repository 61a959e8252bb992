// Speed of the harness on scenarios/paper_square.yaml (docs/performance.md, "The harness").
// Targets: the whole run ≤ 0.1 s on one core, and harness time ≤ 1.3 × the lean kinematic floor
// (BM_KinematicOnly) for the same number of steps (mj_inverse, BM_MjInverseOnly, for reference).
// Run: build/bin/armsim_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <string>

#include "sim/model/arm_model.h"
#include "sim/model/mujoco_model.h"
#include "sim/model/sensor_step.h"
#include "sim/motion/motion_builder.h"
#include "sim/motion/playback.h"
#include "sim/run/run.h"
#include "sim/scenario/scenario.h"
#include "sim/sensors/sensor_model.h"

namespace {

using namespace armsim;

const sim::Scenario& Square() {
  static const sim::Scenario sc =
      sim::LoadScenario(std::string(ARMSIM_SOURCE_DIR) + "/scenarios/paper_square.yaml");
  return sc;
}

// Everything `armsim run` does except writing files: model, IK, playback, sensors, tracker, score.
void BM_PaperSquareRun(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(sim::RunScenario(Square()));
  state.counters["simulated_s"] =
      sim::RunScenario(Square()).metrics["timing"]["simulated_s"].get<double>();
}
BENCHMARK(BM_PaperSquareRun)->Unit(benchmark::kMillisecond);

// The same run with the paper's parts on both IMUs (every error model active): the cost of the
// sensor error models is the difference to BM_PaperSquareRun.
void BM_PaperSquarePartsRun(benchmark::State& state) {
  std::vector<std::string> sets;
  for (const char* imu : {"upper", "fore"})
    for (const char* part : {"accel=adxl345", "gyro=l3g4200d", "mag=hmc5883l"})
      sets.push_back(std::string("imu.") + imu + "." + part);
  sets.push_back("imu.fore.timing.jitter_s=0.001");
  sets.push_back("imu.fore.timing.drop_probability=0.01");
  const sim::Scenario sc =
      sim::LoadScenario(std::string(ARMSIM_SOURCE_DIR) + "/scenarios/paper_square.yaml", sets);
  for (auto _ : state) benchmark::DoNotOptimize(sim::RunScenario(sc));
}
BENCHMARK(BM_PaperSquarePartsRun)->Unit(benchmark::kMillisecond);

// A floor: one MuJoCo step per playback step, as many as the run plays, on pre-computed joint
// states (set qpos/qvel/qacc, then the pipeline).
void StepFloor(benchmark::State& state, sim::SensorPipeline pipeline) {
  const sim::Scenario& sc = Square();
  sim::ModelPtr m = sim::LoadModel(sc.model);
  const auto motion = sim::BuildMotion(m.get(), sc.motion);
  const auto n = static_cast<std::size_t>(motion->duration_s() * sc.internal_rate_hz) + 1;
  std::vector<double> q(n * 6), qd(n * 6), qdd(n * 6);
  for (std::size_t i = 0; i < n; ++i)
    motion->Evaluate(i / sc.internal_rate_hz, &q[6 * i], &qd[6 * i], &qdd[6 * i]);
  sim::DataPtr d = sim::MakeData(m.get());
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) {
      for (int j = 0; j < 6; ++j)
        d->qpos[j] = q[6 * i + j], d->qvel[j] = qd[6 * i + j], d->qacc[j] = qdd[6 * i + j];
      sim::SensorStep(m.get(), d.get(), pipeline);
    }
    benchmark::DoNotOptimize(d->sensordata[0]);
  }
  state.counters["steps"] = static_cast<double>(n);
}

// mj_inverse alone (what the playback ran before the lean pipeline), for reference.
void BM_MjInverseOnly(benchmark::State& state) { StepFloor(state, sim::SensorPipeline::kInverse); }
BENCHMARK(BM_MjInverseOnly)->Unit(benchmark::kMillisecond);

// The lean floor the playback runs on (sim/model/sensor_step.h): the kinematic stages alone.
void BM_KinematicOnly(benchmark::State& state) {
  StepFloor(state, sim::SensorPipeline::kKinematic);
}
BENCHMARK(BM_KinematicOnly)->Unit(benchmark::kMillisecond);

// The parts of a run, to see where the time goes.
void BM_ModelLoad(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(sim::LoadModel(Square().model));
}
BENCHMARK(BM_ModelLoad)->Unit(benchmark::kMillisecond);

void BM_WristPathIk(benchmark::State& state) {
  sim::ModelPtr m = sim::LoadModel(Square().model);
  for (auto _ : state) benchmark::DoNotOptimize(sim::BuildMotion(m.get(), Square().motion));
}
BENCHMARK(BM_WristPathIk)->Unit(benchmark::kMillisecond);

void BM_Playback(benchmark::State& state) {
  sim::ModelPtr m = sim::LoadModel(Square().model);
  const auto motion = sim::BuildMotion(m.get(), Square().motion);
  for (auto _ : state) benchmark::DoNotOptimize(sim::Play(m.get(), *motion, 1000.0, 25.0));
}
BENCHMARK(BM_Playback)->Unit(benchmark::kMillisecond);

void BM_SensorMeasure(benchmark::State& state) {
  sim::ModelPtr m = sim::LoadModel(Square().model);
  const auto motion = sim::BuildMotion(m.get(), Square().motion);
  const sim::PlaybackResult pb = sim::Play(m.get(), *motion, 1000.0, 25.0);
  sim::IdealSensorModel ideal;
  sim::Rng rng(1);
  for (auto _ : state) benchmark::DoNotOptimize(ideal.Measure(pb.upper, 25.0, rng));
}
BENCHMARK(BM_SensorMeasure)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
