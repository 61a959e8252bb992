#include "sim/sensors/sensor_errors.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "sim/analysis/allan.h"
#include "sim/motion/motion.h"
#include "sim/scenario/data_paths.h"
#include "sim/scenario/scenario.h"
#include "tracker/param_error.h"

namespace armsim::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// a static (or slowly turning) unit at 1 kHz, `seconds` long
IdealImuSignal Signal(double seconds, const Eigen::Vector3d& acc, const Eigen::Vector3d& gyr,
                      const Eigen::Vector3d& mag, double internal_rate_hz = 1000.0) {
  IdealImuSignal s;
  s.rate_hz = internal_rate_hz;
  const auto n = static_cast<std::size_t>(seconds * internal_rate_hz) + 1;
  s.acc_mps2.assign(n, acc);
  s.gyr_radps.assign(n, gyr);
  s.mag_uT.assign(n, mag);
  return s;
}

std::vector<tracker::ImuSample> Measure(const ImuErrors& e, const IdealImuSignal& s, double rate,
                                        std::uint64_t seed = 1) {
  Rng rng(seed);
  return ErrorSensorModel(e, 1000 + seed).Measure(s, rate, rng);
}

// white noise: σ at the output rate is N·√f_s (IEEE 952), per axis; 2·10⁴ samples give the
// sample σ to ±1.5 % (3σ), so 5 % is decisive
TEST(SensorErrors, WhiteNoiseSigmaMatchesDensity) {
  ImuErrors e;
  e.gyr.noise_density = Eigen::Vector3d(5e-4, 1e-3, 2e-3);
  const double rate = 100.0;
  const auto out = Measure(e,
                           Signal(200.0, Eigen::Vector3d(0, 0, -9.8), Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d(20, 0, 40)),
                           rate);
  ASSERT_EQ(out.size(), 20001u);
  for (int a = 0; a < 3; ++a) {
    double sum = 0, sq = 0;
    for (const auto& s : out) sum += s.gyr_radps[a], sq += s.gyr_radps[a] * s.gyr_radps[a];
    const double n = static_cast<double>(out.size());
    const double sigma = std::sqrt(sq / n - (sum / n) * (sum / n));
    EXPECT_NEAR(sigma / (e.gyr.noise_density[a] * std::sqrt(rate)), 1.0, 0.05) << "axis " << a;
  }
}

TEST(SensorErrors, SameSeedIdenticalOtherSeedUncorrelated) {
  ImuErrors e;
  e.acc.noise_density.setConstant(3e-3);
  e.acc.bias_instability.setConstant(1e-3);
  e.acc.random_walk.setConstant(1e-4);
  const IdealImuSignal s = Signal(100.0, Eigen::Vector3d(0, 0, -9.8), Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d(20, 0, 40));
  const auto a = Measure(e, s, 100.0, 7), b = Measure(e, s, 100.0, 7), c = Measure(e, s, 100.0, 8);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_EQ(a[i].acc_mps2, b[i].acc_mps2);  // bit-identical
  // white parts of two seeds: first differences remove the slow bias terms
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 1; i < a.size(); ++i) {
    const double x = a[i].acc_mps2.x() - a[i - 1].acc_mps2.x(),
                 y = c[i].acc_mps2.x() - c[i - 1].acc_mps2.x();
    sab += x * y, saa += x * x, sbb += y * y;
  }
  EXPECT_LT(std::abs(sab / std::sqrt(saa * sbb)), 4.0 / std::sqrt(static_cast<double>(a.size())));
}

TEST(SensorErrors, QuantisationAndSaturationAreExact) {
  ImuErrors e;
  e.acc.resolution = 0.04;
  e.acc.range = 19.6;
  e.mag.resolution = 0.1;
  e.mag.range = 130.0;
  e.mag.overflow_value_set = true;
  e.mag.overflow_value = -375.78;
  const auto out = Measure(e,
                           Signal(1.0, Eigen::Vector3d(0.123, 25.0, -9.81), Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d(27.56, 200.0, -44.1)),
                           25.0);
  for (const auto& s : out) {
    EXPECT_DOUBLE_EQ(s.acc_mps2.x(), std::round(0.123 / 0.04) * 0.04);
    EXPECT_DOUBLE_EQ(s.acc_mps2.y(), 19.6);  // clamped at full scale
    EXPECT_DOUBLE_EQ(s.acc_mps2.z(), std::round(-9.81 / 0.04) * 0.04);
    EXPECT_DOUBLE_EQ(s.mag_uT.y(), -375.78);  // HMC5883L-style overflow code
    EXPECT_DOUBLE_EQ(s.mag_uT.x(), std::round(27.56 / 0.1) * 0.1);
  }
}

// a least-squares fit over known inputs recovers K and b exactly (no noise)
TEST(SensorErrors, LeastSquaresRecoversKAndBias) {
  ImuErrors e;
  e.acc.scale = Eigen::Vector3d(0.03, -0.02, 0.05);
  e.acc.misalignment_rad = {0.01, -0.02, 0.015, 0.005, -0.01, 0.02};
  e.acc.bias = Eigen::Vector3d(0.2, -0.3, 0.5);
  Eigen::MatrixXd A(12, 4), Y(12, 3);
  int row = 0;
  for (const Eigen::Vector3d& x :
       {Eigen::Vector3d(9.8, 0, 0), Eigen::Vector3d(0, 9.8, 0), Eigen::Vector3d(0, 0, 9.8),
        Eigen::Vector3d(-9.8, 0, 0), Eigen::Vector3d(0, -9.8, 0), Eigen::Vector3d(0, 0, -9.8),
        Eigen::Vector3d(5, 5, 5), Eigen::Vector3d(-3, 7, 1), Eigen::Vector3d(2, -6, 4),
        Eigen::Vector3d(1, 1, -8), Eigen::Vector3d(-4, -4, 2), Eigen::Vector3d(6, 0, -7)}) {
    const auto out =
        Measure(e, Signal(0.5, x, Eigen::Vector3d::Zero(), Eigen::Vector3d(20, 0, 40)), 25.0);
    A.row(row) << x.transpose(), 1.0;
    Y.row(row) = out[5].acc_mps2.transpose();
    ++row;
  }
  const Eigen::MatrixXd P = A.colPivHouseholderQr().solve(Y);  // rows: Kᵀ then bᵀ
  EXPECT_TRUE(P.topRows(3).transpose().isApprox(e.acc.Matrix(), 1e-12));
  EXPECT_TRUE(P.row(3).transpose().isApprox(e.acc.bias, 1e-12));
  // the paper's factorised form: K = diag(1 + s)·T (eq. 2)
  Eigen::Matrix3d T;
  T << 1, -0.01, -0.02, 0.015, 1, -0.005, 0.01, 0.02, 1;
  EXPECT_TRUE(e.acc.Matrix().isApprox(Eigen::Vector3d(1.03, 0.98, 1.05).asDiagonal() * T, 1e-15));
}

TEST(SensorErrors, EachUnitDrawsItsOwnTolerances) {
  ImuErrors e;
  e.acc.bias_tolerance = Eigen::Vector3d(1.5, 1.5, 2.5);
  e.acc.scale_tolerance.setConstant(0.1);
  const ErrorSensorModel u1(e, 11), u2(e, 12), u1b(e, 11);
  EXPECT_NE(u1.unit().acc.bias, u2.unit().acc.bias);
  EXPECT_EQ(u1.unit().acc.bias, u1b.unit().acc.bias);
  EXPECT_TRUE((u1.unit().acc.bias.array().abs() <= e.acc.bias_tolerance.array()).all());
  EXPECT_TRUE((u2.unit().acc.scale.array().abs() <= 0.1).all());
}

TEST(SensorErrors, GyroGSensitivityHardSoftIronAndDisturbance) {
  ImuErrors e;
  e.gyr.g_sensitivity = Eigen::Matrix3d::Identity() * 1e-3;
  e.mag.hard_iron = Eigen::Vector3d(5, -3, 2);
  e.mag.soft_iron << 1.1, 0.05, 0, 0.05, 0.9, 0, 0, 0, 1.0;
  e.mag.disturbances.push_back({2.0, 6.0, 1.0, Eigen::Vector3d(0, 30, 0)});
  const Eigen::Vector3d acc(0, 0, -9.8), field(27.56, 0, 44.1);
  const auto out = Measure(e, Signal(8.0, acc, Eigen::Vector3d::Zero(), field), 25.0);
  EXPECT_TRUE(out[10].gyr_radps.isApprox(1e-3 * acc, 1e-12));
  const Eigen::Vector3d base = e.mag.soft_iron * field + e.mag.hard_iron;
  EXPECT_TRUE(out[25].mag_uT.isApprox(base, 1e-12));                               // t = 1 s
  EXPECT_TRUE(out[100].mag_uT.isApprox(base + Eigen::Vector3d(0, 30, 0), 1e-12));  // t = 4 s
  EXPECT_NEAR(out[63].mag_uT.y() - base.y(), 30.0 * MinimumJerkBlend(0.52).s,
              1e-9);                                   // ramp, 2.52 s
  EXPECT_TRUE(out[175].mag_uT.isApprox(base, 1e-12));  // t = 7 s
}

TEST(SensorErrors, ClockOffsetDriftJitterAndDrops) {
  // a gyro axis ramping with time exposes when each sample was really taken
  IdealImuSignal s = Signal(20.0, Eigen::Vector3d(0, 0, -9.8), Eigen::Vector3d::Zero(),
                            Eigen::Vector3d(20, 0, 40));
  for (std::size_t i = 0; i < s.size(); ++i) s.gyr_radps[i].x() = 0.01 * (i / 1000.0);
  ImuErrors e;
  e.timing.clock_offset_s = 0.2;
  e.timing.clock_drift_ppm = 1000.0;
  const auto out = Measure(e, s, 25.0);
  // tick 250 (10 s on the unit's clock) was taken at true (10 − 0.2)/1.001 s
  EXPECT_NEAR(out[250].gyr_radps.x(), 0.01 * (9.8 / 1.001), 1e-9);
  EXPECT_DOUBLE_EQ(out[250].t_s, 10.0);
  ImuErrors d;
  d.timing.drop_probability = 0.1;
  const auto dropped = Measure(d, s, 25.0);
  EXPECT_NEAR(static_cast<double>(dropped.size()), 0.9 * 501, 3 * std::sqrt(501 * 0.09));
  for (std::size_t i = 1; i < dropped.size(); ++i) EXPECT_GT(dropped[i].t_s, dropped[i - 1].t_s);
  ImuErrors j;
  j.timing.jitter_s = 0.002;
  const auto jit = Measure(j, s, 25.0);
  double sq = 0;
  for (std::size_t i = 25; i + 25 < jit.size(); ++i) {
    const double dt = (jit[i].gyr_radps.x() - 0.01 * jit[i].t_s) / 0.01;
    sq += dt * dt;
  }
  EXPECT_NEAR(std::sqrt(sq / (jit.size() - 50)), 0.002, 0.0003);
}

// Measuring while the signal arrives (MeasureStream): an output sample comes out as soon as the
// input reaches its instant plus the anti-alias filter's half width (+ 2 samples of margin), so a
// run holds a few hundred internal samples, not the record; a stream fed the wrong number of
// samples says so.
TEST(SensorErrors, StreamEmitsEachSampleOnceItsInputHasArrived) {
  const IdealImuSignal s = Signal(20.0, Eigen::Vector3d(0, 0, -9.8), Eigen::Vector3d(0.01, 0, 0),
                                  Eigen::Vector3d(20, 0, 40));
  ImuErrors parts;  // a part filter, jitter and drops: every path through the stream
  parts.acc.bandwidth_odr_ratio = 0.5;
  parts.acc.noise_density = Eigen::Vector3d::Constant(1e-3);
  parts.gyr.noise_density = Eigen::Vector3d::Constant(1e-4);
  parts.timing.jitter_s = 1e-3;
  const ErrorSensorModel errors(parts, 7);
  const IdealSensorModel ideal;
  for (const SensorModel* model :
       {static_cast<const SensorModel*>(&ideal), static_cast<const SensorModel*>(&errors)}) {
    const double rate = 25.0;
    const long half = 8 * 40, jitter_reach = model == &ideal ? 0 : 12;  // samples at 1 kHz
    Rng rng(3), rng_whole(3);
    std::vector<tracker::ImuSample> out;
    const auto stream = model->Start(s.rate_hz, s.size(), rate, rng, out);
    for (std::size_t i = 0; i < s.size(); ++i) {
      stream->Push({s.gyr_radps[i], s.acc_mps2[i], s.mag_uT[i]});
      // every tick whose input (at most half + 2 + the jitter's 12 σ past it) is in was measured
      const long ready = (static_cast<long>(i) - half - 2 - jitter_reach) / 40 + 1;
      ASSERT_GE(static_cast<long>(out.size()), std::min<long>(ready, 501) - 1)
          << model->name() << i;
    }
    stream->Finish();
    const auto whole = model->Measure(s, rate, rng_whole);
    ASSERT_EQ(out.size(), whole.size());
    for (std::size_t k = 0; k < out.size(); ++k) {
      ASSERT_EQ(out[k].t_s, whole[k].t_s);
      ASSERT_EQ(out[k].acc_mps2, whole[k].acc_mps2);
      ASSERT_EQ(out[k].gyr_radps, whole[k].gyr_radps);
    }
    EXPECT_EQ(rng(), rng_whole());  // the generator left where Measure leaves it
    std::vector<tracker::ImuSample> more;
    const auto short_stream = model->Start(s.rate_hz, 10, rate, rng, more);
    for (int i = 0; i < 9; ++i) short_stream->Push({s.gyr_radps[i], s.acc_mps2[i], s.mag_uT[i]});
    EXPECT_THROW(short_stream->Finish(), std::logic_error);
    short_stream->Push({s.gyr_radps[9], s.acc_mps2[9], s.mag_uT[9]});
    EXPECT_THROW(short_stream->Push({s.gyr_radps[9], s.acc_mps2[9], s.mag_uT[9]}),
                 std::logic_error);
  }
}

// A part filter's noise, held for a short record or drawn twice for a long one (ErrorSensorModel::
// set_noise_buffer_limit): the same samples, and the generator left in the same state.
TEST(SensorErrors, PartFilterNoiseHeldOrRedrawnGivesTheSameSamples) {
  const IdealImuSignal s = Signal(10.0, Eigen::Vector3d(0, 0, -9.8), Eigen::Vector3d(0.01, 0, 0),
                                  Eigen::Vector3d(20, 0, 40));
  ImuErrors parts;
  parts.acc.bandwidth_odr_ratio = 0.5;
  parts.acc.noise_density = Eigen::Vector3d(1e-3, 0.0, 2e-3);  // one axis without noise
  parts.gyr.bandwidth_hz = 12.5;
  parts.gyr.noise_density = Eigen::Vector3d::Constant(1e-4);
  parts.gyr.bias_instability = Eigen::Vector3d::Constant(1e-4);  // per-sample draws after them
  parts.timing.jitter_s = 1e-3;
  const ErrorSensorModel held(parts, 11);
  ErrorSensorModel redrawn(parts, 11);
  redrawn.set_noise_buffer_limit(0);
  Rng rng_held(5), rng_redrawn(5);
  const auto a = held.Measure(s, 25.0, rng_held), b = redrawn.Measure(s, 25.0, rng_redrawn);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].acc_mps2, b[k].acc_mps2) << k;
    ASSERT_EQ(a[k].gyr_radps, b[k].gyr_radps) << k;
    ASSERT_EQ(a[k].mag_uT, b[k].mag_uT) << k;
  }
  EXPECT_NE(a[100].acc_mps2, a[101].acc_mps2);  // the noise is there
  EXPECT_EQ(rng_held(), rng_redrawn());
}

TEST(SensorErrors, ValidateNamesTheField) {
  TriadErrors t;
  t.noise_density = Eigen::Vector3d(-1, 0, 0);
  EXPECT_THROW(t.Validate(), std::invalid_argument);
  TriadErrors m;
  m.misalignment_rad[2] = kPi / 2;
  try {
    m.Validate();
    FAIL();
  } catch (const tracker::ParamError& ex) {
    EXPECT_EQ(ex.field(), "misalignment_deg");  // the scenario key
    EXPECT_EQ(std::string(ex.what()).rfind("TriadErrors.misalignment_deg", 0), 0u) << ex.what();
  }
}

}  // namespace
}  // namespace armsim::sim

namespace armsim::sim {
namespace {

// presets/paper_raw_accel.yaml over a static sphere of poses: Table 1's raw figures (1.056 g,
// 0.094 g) within 5 %; each pose averaged over 2 s as the paper's static intervals are
constexpr double kG = 9.80665;
TEST(SensorPresets, PaperRawAccelReproducesTable1) {
  const std::string path = ::testing::TempDir() + "/raw_accel.yaml";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("motion: {kind: elbow_cycles}\nimu: {fore: {accel: paper_raw_accel}}\n", f);
    std::fclose(f);
  }
  const Scenario sc = LoadScenario(path);
  std::vector<double> mags;
  const int kPoses = 200;
  for (int i = 0; i < kPoses; ++i) {
    const double z = 1 - 2 * (i + 0.5) / kPoses, r = std::sqrt(1 - z * z),
                 ph = i * 2.399963229728653;
    const Eigen::Vector3d up(r * std::cos(ph), r * std::sin(ph), z);
    const auto out = Measure(
        sc.fore.errors, Signal(2.0, kG * up, Eigen::Vector3d::Zero(), Eigen::Vector3d(20, 0, 40)),
        25.0, i + 1);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& s : out) mean += s.acc_mps2;
    mags.push_back((mean / out.size()).norm() / kG);
  }
  double m = 0, q = 0;
  for (double v : mags) m += v, q += v * v;
  m /= kPoses;
  const double sd = std::sqrt(q / kPoses - m * m);
  EXPECT_NEAR(m / 1.056, 1.0, 0.05) << "mean " << m;
  EXPECT_NEAR(sd / 0.094, 1.0, 0.05) << "std " << sd;
}

}  // namespace
}  // namespace armsim::sim

namespace armsim::sim {
namespace {

// Allan deviation of simulated static records recovers the injected terms (IEEE 952 fits)
std::vector<double> GyroX(const ImuErrors& e, double seconds, double rate, std::uint64_t seed) {
  // a static record: the internal rate may equal the output rate (nothing to band-limit)
  const auto out = Measure(e,
                           Signal(seconds, Eigen::Vector3d(0, 0, -9.8), Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d(20, 0, 40), rate),
                           rate, seed);
  std::vector<double> x;
  x.reserve(out.size());
  for (const auto& s : out) x.push_back(s.gyr_radps.x());
  return x;
}

TEST(SensorAllan, WhiteNoiseAndRandomWalkRecovered) {
  ImuErrors e;
  e.gyr.noise_density.setConstant(5.236e-4);  // L3G4200D, 0.03 °/s/√Hz
  e.gyr.random_walk.setConstant(2e-5);
  const double rate = 50.0;
  const auto x = GyroX(e, 20000.0, rate, 3);
  const AllanCurve c = OverlappingAllan(x, rate, AllanTaus(x.size(), rate));
  const AllanFit f = FitAllan(c);
  EXPECT_NEAR(f.white_density / 5.236e-4, 1.0, 0.05) << f.message;
  EXPECT_NEAR(f.random_walk / 2e-5, 1.0, 0.20) << f.message;
}

TEST(SensorAllan, BiasInstabilityPeaksAtItsDefinition) {
  // a Gauss–Markov bias alone: its Allan deviation peaks at 0.664·B (our definition of B for a
  // correlated bias), near τ = 1.89·T
  ImuErrors e;
  e.gyr.bias_instability.setConstant(1e-3);
  e.gyr.bias_correlation_time_s = 5.0;
  const double rate = 20.0;
  const auto x = GyroX(e, 20000.0, rate, 4);
  const AllanCurve c = OverlappingAllan(x, rate, AllanTaus(x.size(), rate, 20));
  std::size_t peak = 0;
  for (std::size_t i = 0; i < c.adev.size(); ++i)
    if (c.tau_s[i] < 200.0 && c.adev[i] > c.adev[peak]) peak = i;
  EXPECT_NEAR(c.adev[peak] / (0.664 * 1e-3), 1.0, 0.20);
  EXPECT_NEAR(c.tau_s[peak] / (1.89 * 5.0), 1.0, 0.35);
}

}  // namespace
}  // namespace armsim::sim

namespace armsim::sim {
namespace {

// with the part's own filter the sampled noise is a first-order autoregression: coefficient
// r = ρ^D = exp(−2π·f_c/f_out) and a white density (its low-frequency level) equal to the stated
// N, so its variance is N²·f_out·(1 − r)/(1 + r) — not N²·f_out as white noise, and not the
// N²·f_int·α/(2 − α) the internal-rate noise would give unscaled (power folded into the band)
TEST(SensorPartFilter, OutputDensityIsTheStatedOne) {
  ImuErrors e;
  e.acc.noise_density.setConstant(2.844e-3);
  e.acc.bandwidth_odr_ratio = 0.5;  // ADXL345: bandwidth = ODR/2
  const double rate = 25.0;
  const auto out = Measure(e,
                           Signal(400.0, Eigen::Vector3d(0, 0, -9.8), Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d(20, 0, 40)),
                           rate, 9);
  const double r = std::exp(-2.0 * kPi * 12.5 / rate);
  const double expected = 2.844e-3 * 2.844e-3 * rate * (1.0 - r) / (1.0 + r);
  double sum = 0, sq = 0, lag1 = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double x = out[i].acc_mps2.x();
    sum += x, sq += x * x;
    if (i > 0) lag1 += x * out[i - 1].acc_mps2.x();
  }
  const double n = static_cast<double>(out.size()), mean = sum / n, var = sq / n - mean * mean;
  EXPECT_NEAR(var / expected, 1.0, 0.06);
  EXPECT_NEAR((lag1 / (n - 1) - mean * mean) / var, r, 0.03);  // 10⁴ samples: ±0.01 (1σ)
}

// the gain in closed form: 1 for a filter far below the output's Nyquist frequency, √D for one
// far above it (the sampled noise is then white of the internal variance), and ADXL345's case
TEST(SensorPartFilter, NoiseFoldingGainLimits) {
  EXPECT_NEAR(NoiseFoldingGain(1000.0, 100.0, 0.01), 1.0, 1e-4);
  EXPECT_NEAR(NoiseFoldingGain(1000.0, 100.0, 1e5), std::sqrt(10.0), 1e-6);
  const double alpha = 1.0 - std::exp(-2.0 * kPi * 50.0 / 1000.0), rd = std::exp(-kPi);
  EXPECT_NEAR(NoiseFoldingGain(1000.0, 100.0, 50.0),
              std::sqrt(10.0 * alpha / (2.0 - alpha) * (1.0 + rd) / (1.0 - rd)), 1e-12);
  EXPECT_NEAR(NoiseFoldingGain(1000.0, 100.0, 50.0), 1.3034, 1e-4);
}

TEST(SensorPartFilter, StepResponseHasTheFiltersLag) {
  IdealImuSignal s =
      Signal(2.0, Eigen::Vector3d(0, 0, -9.8), Eigen::Vector3d::Zero(), Eigen::Vector3d(20, 0, 40));
  for (std::size_t i = 1000; i < s.size(); ++i) s.gyr_radps[i].x() = 1.0;  // a step at t = 1 s
  ImuErrors e;
  e.gyr.bandwidth_hz = 5.0;
  const auto out = Measure(e, s, 100.0);
  // first order: 1 − e^{−t/τ}, τ = 1/(2π·5 Hz) = 31.8 ms; 31 filter steps (1.000…1.030 s) in
  EXPECT_NEAR(out[103].gyr_radps.x(), 1.0 - std::exp(-0.031 * 2 * kPi * 5.0), 1e-9);
  EXPECT_NEAR(out[99].gyr_radps.x(), 0.0, 1e-12);  // causal: nothing before the step
}

}  // namespace
}  // namespace armsim::sim

namespace armsim::sim {
namespace {

// a flicker-like bias (a bank of Gauss–Markov processes one decade apart) has the flat Allan
// floor that `armsim allan` reads: B comes back within 20 %
TEST(SensorAllan, FlickerBankBiasInstabilityRecoveredByTheFit) {
  // seeds 5…14 read 0.83–1.05 × B (9 of 10 within 5 %); five of them here
  for (std::uint64_t seed : {5u, 6u, 7u, 8u, 9u}) {
    ImuErrors e;
    // white noise dominates below ~2 s, the floor spans ~2 s … 2000 s, random walk takes over
    // after that, as on a real part
    e.gyr.noise_density.setConstant(1e-4);
    e.gyr.bias_instability.setConstant(1e-4);
    e.gyr.bias_correlation_time_s = 1000.0;
    e.gyr.bias_decades = 4;  // 1000 s, 100 s, 10 s, 1 s
    e.gyr.random_walk.setConstant(2.5e-6);
    const double rate = 10.0;
    const auto x = GyroX(e, 40000.0, rate, seed);
    const AllanFit f = FitAllan(OverlappingAllan(x, rate, AllanTaus(x.size(), rate)));
    EXPECT_NEAR(f.bias_instability / 1e-4, 1.0, 0.20) << "seed " << seed << ": " << f.message;
  }
}

}  // namespace
}  // namespace armsim::sim

namespace armsim::sim {
namespace {

// Var[q·round(X/q)] for X ~ N(μ, σ²): the output variance after quantisation. With σ below an
// LSB it depends on where μ sits between two codes (ADXL345 at 100 Hz: σ = 0.74 LSB).
double QuantisedVariance(double mu, double sigma, double q) {
  const auto phi = [&](double x) { return 0.5 * std::erfc(-(x - mu) / (sigma * std::sqrt(2.0))); };
  double m = 0.0, m2 = 0.0;
  for (long k = std::lround((mu - 10 * sigma) / q); k <= std::lround((mu + 10 * sigma) / q); ++k) {
    const double p = phi((k + 0.5) * q) - phi((k - 0.5) * q), v = k * q;
    m += p * v, m2 += p * v * v;
  }
  return m2 - m * m;
}

// Every shipped preset's output, as an independent Allan deviation of a static 30-minute record
// at 100 Hz reads it: the white level at τ = 1 s is the stated density, with quantisation's
// share added (the variance it adds to a sample, Var[Q(x)] − σ², as white noise: exact for the
// parts whose noise spans many codes, and within 1 % for ADXL345's nearly white ODR/2 output),
// within 5 % per axis. 1.8·10⁵ samples give the overlapping estimate at τ = 1 s to about ±1.3 %
// (1σ); the seed is fixed.
TEST(SensorPresets, EveryPresetShowsItsStatedWhiteDensity) {
  const double rate = 100.0, seconds = 1800.0;
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(PresetDir())) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string name = entry.path().stem().string();
    // a preset goes only where its kind fits: try each slot
    const char* slots[3] = {"accel", "gyro", "mag"};
    int slot = -1;
    Scenario sc;
    for (int j = 0; j < 3 && slot < 0; ++j) {
      try {
        sc = LoadScenarioText("preset.yaml", "motion: {kind: elbow_cycles}\nimu: {fore: {" +
                                                 std::string(slots[j]) + ": " + name + "}}\n");
        slot = j;
      } catch (const ScenarioError&) {
      }
    }
    ASSERT_GE(slot, 0) << name << ": fits no sensor slot";
    const TriadErrors& t = slot == 0   ? sc.fore.errors.acc
                           : slot == 1 ? sc.fore.errors.gyr
                                       : sc.fore.errors.mag;
    const std::uint64_t seed = 31;
    const ErrorSensorModel model(sc.fore.errors, 1000 + seed);  // the unit Measure draws
    const ImuErrors& unit = model.unit();
    const Eigen::Matrix3d k = (slot == 0 ? unit.acc : slot == 1 ? unit.gyr : unit.mag).Matrix();
    // a static pose well inside every range: 1 g on z, no rotation, a 45 µT field
    const auto out = Measure(sc.fore.errors,
                             Signal(seconds, Eigen::Vector3d(0, 0, 9.80665),
                                    Eigen::Vector3d::Zero(), Eigen::Vector3d(20, 0, 40)),
                             rate, seed);
    for (int a = 0; a < 3; ++a) {
      std::vector<double> x;
      x.reserve(out.size());
      for (const auto& s : out)
        x.push_back(slot == 0 ? s.acc_mps2[a] : slot == 1 ? s.gyr_radps[a] : s.mag_uT[a]);
      const AllanCurve c = OverlappingAllan(x, rate, {1.0});
      // white noise is added in output units; a part filter's noise enters with the quantity,
      // so the unit's own K scales it (a sensitivity error of +7 % reads 7 % noisier): row a of
      // K applied to the noise
      const double bw = t.BandwidthAt(rate), r = bw > 0.0 ? std::exp(-2.0 * kPi * bw / rate) : 0.0;
      double n2 = 0.0;
      for (int j = 0; j < 3; ++j)
        n2 += std::pow((bw > 0.0 ? k(a, j) : double(a == j)) * t.noise_density[j], 2);
      // the unquantised sample variance: white, or the part filter's autoregression
      const double sigma = std::sqrt(n2 * rate * (1.0 - r) / (1.0 + r));
      double added = 0.0;
      if (t.resolution > 0.0) {
        double mean = 0.0;
        for (double v : x) mean += v;
        mean /= static_cast<double>(x.size());
        added = QuantisedVariance(mean, sigma, t.resolution) - sigma * sigma;
      }
      const double expected = std::sqrt(n2 + added / rate);
      EXPECT_NEAR(c.adev[0] / expected, 1.0, 0.05)
          << name << " axis " << a << ": Allan deviation at 1 s " << c.adev[0] << ", expected "
          << expected << " (density " << t.noise_density[a] << ")";
    }
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

}  // namespace
}  // namespace armsim::sim
