// armsim_filter_bench: cost of one attitude-filter update, QuatFilter against EulerKf
// (docs/tracker.md, Quaternion filter). Target: QuatFilter::Update ≤ 1 µs per sample on one core.
// The signal is a hand-held IMU at BROAD's 285.714 Hz: a smoothly varying 3-axis rotation (up to
// ≈ 2 rad/s), linear acceleration, sensor noise and gyro bias, so every branch a real recording
// takes (acc low-pass and update, heading update, rest detection) runs. A variant with a magnet on
// the sensor keeps the hard-iron sphere fit busy. Run: taskset -c 1 build/bin/armsim_filter_bench
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "tracker/euler_kf.h"
#include "tracker/quat_filter.h"
#include "tracker/quat_smoother.h"
#include "tracker/rotation.h"

namespace {

using namespace armsim::tracker;

constexpr double kRate_hz = 285.714;
constexpr int kSamples = 1 << 15;  // ≈ 115 s, replayed with shifted timestamps

std::vector<ImuSample> MakeSignal(const Eigen::Vector3d& hard_iron_uT) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n01(0.0, 1.0);
  const auto noise = [&](double sigma) -> Eigen::Vector3d {
    return Eigen::Vector3d(n01(rng), n01(rng), n01(rng)) * sigma;
  };
  const Eigen::Vector3d field_world_uT(16.0, 0.0, 41.0);  // BROAD's site, NED
  const Eigen::Vector3d bias_radps(0.004, -0.003, 0.002);
  std::vector<ImuSample> samples;
  samples.reserve(kSamples);
  Eigen::Quaterniond q_world_sensor = Eigen::Quaterniond::Identity();
  const double dt_s = 1.0 / kRate_hz;
  for (int k = 0; k < kSamples; ++k) {
    const double t_s = k * dt_s;
    const Eigen::Vector3d w_radps(1.2 * std::sin(0.9 * t_s), 0.8 * std::sin(1.3 * t_s + 1.0),
                                  1.5 * std::cos(0.6 * t_s));
    q_world_sensor = (q_world_sensor * QuatFromRotationVector(w_radps * dt_s)).normalized();
    const Eigen::Quaterniond q_sensor_world = q_world_sensor.conjugate();
    const Eigen::Vector3d lin_world_mps2(1.5 * std::sin(2.0 * t_s), std::cos(1.6 * t_s), 0.0);
    ImuSample s;
    s.t_s = t_s;
    s.gyr_radps = w_radps + bias_radps + noise(0.005);
    s.acc_mps2 = q_sensor_world * (Eigen::Vector3d(0.0, 0.0, -9.81) + lin_world_mps2) + noise(0.03);
    s.mag_uT = q_sensor_world * field_world_uT + hard_iron_uT + noise(0.8);
    samples.push_back(s);
  }
  return samples;
}

// replays the signal; each lap shifts the timestamps so that time keeps increasing.
template <typename Filter, typename Params>
void RunUpdates(benchmark::State& state, const std::vector<ImuSample>& samples,
                const Params& params) {
  Filter filter(params);
  const double lap_s = kSamples / kRate_hz;
  std::size_t i = 0;
  double offset_s = 0.0;
  for (auto _ : state) {
    ImuSample s = samples[i];
    s.t_s += offset_s;
    filter.Update(s);
    benchmark::DoNotOptimize(filter.state());
    if (++i == samples.size()) {
      i = 0;
      offset_s += lap_s;
    }
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_QuatFilterUpdate(benchmark::State& state) {
  static const std::vector<ImuSample> samples = MakeSignal(Eigen::Vector3d::Zero());
  RunUpdates<QuatFilter>(state, samples, QuatFilterParams{});
}
BENCHMARK(BM_QuatFilterUpdate);

// a 40 µT magnet on the sensor: the raw field fails, the sphere fit collects points and is solved
// every 0.1 s, and the offset-corrected field is used.
void BM_QuatFilterUpdateHardIron(benchmark::State& state) {
  static const std::vector<ImuSample> samples = MakeSignal(Eigen::Vector3d(20.0, -15.0, 30.0));
  RunUpdates<QuatFilter>(state, samples, QuatFilterParams{});
}
BENCHMARK(BM_QuatFilterUpdateHardIron);

void BM_QuatFilterUpdate6D(benchmark::State& state) {
  static const std::vector<ImuSample> samples = MakeSignal(Eigen::Vector3d::Zero());
  QuatFilterParams params;
  params.use_mag = false;
  RunUpdates<QuatFilter>(state, samples, params);
}
BENCHMARK(BM_QuatFilterUpdate6D);

// armsim track's defaults for real recordings: interval-mean gyro samples
void BM_QuatFilterUpdateIntervalMean(benchmark::State& state) {
  static const std::vector<ImuSample> samples = MakeSignal(Eigen::Vector3d::Zero());
  QuatFilterParams params;
  params.gyro_samples = GyroSamples::kIntervalMean;
  RunUpdates<QuatFilter>(state, samples, params);
}
BENCHMARK(BM_QuatFilterUpdateIntervalMean);

// the magnetometer's delay estimated and compensated (tracker/mag_delay.h)
void BM_QuatFilterUpdateMagDelay(benchmark::State& state) {
  static const std::vector<ImuSample> samples = MakeSignal(Eigen::Vector3d::Zero());
  QuatFilterParams params;
  params.gyro_samples = GyroSamples::kIntervalMean;
  params.estimate_mag_delay = true;
  RunUpdates<QuatFilter>(state, samples, params);
}
BENCHMARK(BM_QuatFilterUpdateMagDelay);

// the offline mode's extra cost (tracker/quat_smoother.h): the forward pass keeping its steps,
// then the backward pass, per sample of the ≈ 115 s signal (armsim track --offline's defaults)
void BM_QuatSmootherOffline(benchmark::State& state) {
  static const std::vector<ImuSample> samples = MakeSignal(Eigen::Vector3d::Zero());
  QuatFilterParams params;
  params.gyro_samples = GyroSamples::kIntervalMean;
  std::vector<QuatFilterStep> steps;
  steps.reserve(samples.size());
  for (auto _ : state) {
    QuatFilter filter(params);
    steps.clear();
    for (const ImuSample& s : samples) {
      steps.emplace_back();
      if (!filter.Update(s, steps.back())) steps.pop_back();
    }
    SmoothSteps(steps, params.estimate_gyro_bias, OfflineHeading::kForward);
    benchmark::DoNotOptimize(steps.front().q);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(samples.size()));
}
BENCHMARK(BM_QuatSmootherOffline)->Unit(benchmark::kMillisecond);

void BM_EulerKfUpdate(benchmark::State& state) {
  static const std::vector<ImuSample> samples = MakeSignal(Eigen::Vector3d::Zero());
  RunUpdates<EulerKf>(state, samples, EulerKfParams{});
}
BENCHMARK(BM_EulerKfUpdate);

}  // namespace

BENCHMARK_MAIN();
