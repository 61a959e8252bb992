#include "tracker/quat_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "count_allocations.h"  // g_allocations
#include "quat_synthetic.h"
#include "tracker/rotation.h"

namespace armsim::tracker {
namespace {

using namespace quat_synthetic;  // NOLINT: the test's vocabulary

constexpr double kClosedFormTol_rad = 1e-12;  // ideal signals, a few trig calls of rounding
// ideal signals over 1000 steps: each step's corrections are rounding-sized.
constexpr double kIntegrationTol_rad = 1e-9;

double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.normalized().angularDistance(b.normalized());
}

// heading and inclination parts of the error, as BROAD splits them (world vertical = NED z).
OrientationError Error(const QuatFilter& f, const Eigen::Quaterniond& q_true) {
  return ErrorBetween(f.q_world_sensor(), q_true);
}

// the world-frame vertical seen from the sensor: what the tilt is.
Eigen::Vector3d DownInSensor(const Eigen::Quaterniond& q_world_sensor) {
  return q_world_sensor.normalized().conjugate() * Eigen::Vector3d::UnitZ();
}

double SignedHeadingError(const Eigen::Quaterniond& q_est, const Eigen::Quaterniond& q_true) {
  Eigen::Quaterniond e = q_est.normalized() * q_true.normalized().conjugate();
  if (e.w() < 0.0) e.coeffs() *= -1.0;
  return 2.0 * std::atan2(e.z(), e.w());
}

std::string ThrownMessage(const QuatFilterParams& params) {
  try {
    params.Validate();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

TEST(QuatFilterParamsTest, DefaultsAreValid) { EXPECT_NO_THROW(QuatFilterParams{}.Validate()); }

TEST(QuatFilterParamsTest, ValidateNamesTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* field;
    double QuatFilterParams::*member;
    double value;
  };
  const std::vector<Case> cases = {
      {"gravity_mps2", &QuatFilterParams::gravity_mps2, 0.0},
      {"gyro_noise_radps", &QuatFilterParams::gyro_noise_radps, -0.1},
      {"gyro_noise_radps", &QuatFilterParams::gyro_noise_radps, inf},
      {"gyro_scale_noise", &QuatFilterParams::gyro_scale_noise, -0.01},
      {"gyro_bias_walk_radps2", &QuatFilterParams::gyro_bias_walk_radps2, nan},
      {"gyro_bias_init_radps", &QuatFilterParams::gyro_bias_init_radps, 0.0},
      {"acc_noise_mps2", &QuatFilterParams::acc_noise_mps2, -1.0},
      {"acc_gate_mps2", &QuatFilterParams::acc_gate_mps2, nan},
      {"acc_lp_tau_s", &QuatFilterParams::acc_lp_tau_s, -1.0},
      {"heading_noise_rad", &QuatFilterParams::heading_noise_rad, 0.0},
      {"mag_norm_tol", &QuatFilterParams::mag_norm_tol, 0.0},
      {"mag_norm_tol", &QuatFilterParams::mag_norm_tol, 1.0},
      {"mag_dip_tol_rad", &QuatFilterParams::mag_dip_tol_rad, 0.0},
      {"mag_dip_tol_rad", &QuatFilterParams::mag_dip_tol_rad, 2.0},
      {"mag_ref_tau_s", &QuatFilterParams::mag_ref_tau_s, 0.0},
      {"mag_new_ref_s", &QuatFilterParams::mag_new_ref_s, inf},
      {"mag_ref_settle_s", &QuatFilterParams::mag_ref_settle_s, -1.0},
      {"hard_iron_memory", &QuatFilterParams::hard_iron_memory, 5.0},
      {"hard_iron_memory", &QuatFilterParams::hard_iron_memory, inf},
      {"hard_iron_step_rad", &QuatFilterParams::hard_iron_step_rad, 0.0},
      {"hard_iron_min_spread", &QuatFilterParams::hard_iron_min_spread, 1.5},
      {"hard_iron_max_rms_uT", &QuatFilterParams::hard_iron_max_rms_uT, -2.0},
      {"mag_delay_s", &QuatFilterParams::mag_delay_s, 0.2},
      {"rest_gyro_radps", &QuatFilterParams::rest_gyro_radps, 0.0},
      {"rest_acc_mps2", &QuatFilterParams::rest_acc_mps2, nan},
      {"rest_min_s", &QuatFilterParams::rest_min_s, -1.0},
      {"rest_bias_noise_radps", &QuatFilterParams::rest_bias_noise_radps, 0.0},
      {"max_gap_s", &QuatFilterParams::max_gap_s, 0.0},
  };
  for (const Case& c : cases) {
    QuatFilterParams params;
    params.*(c.member) = c.value;
    const std::string message = ThrownMessage(params);
    EXPECT_NE(message.find(c.field), std::string::npos)
        << c.field << " = " << c.value << " gave \"" << message << "\"";
    EXPECT_THROW(QuatFilter{params}, std::invalid_argument) << c.field;
  }
}

TEST(QuatFilterTest, InitialisesExactlyFromOneStaticSample) {
  // includes upside down (roll 180°), near-vertical pitch and every yaw quadrant.
  const std::vector<Eigen::Quaterniond> poses = {
      Quat(0.0, 0.0, 0.0),        Quat(30.0, -20.0, 100.0),  Quat(180.0, 0.0, 45.0),
      Quat(-170.0, 60.0, -120.0), Quat(90.0, 0.0, 180.0),    Quat(0.0, 85.0, 10.0),
      Quat(0.0, -89.0, -60.0),    Quat(175.0, -30.0, -175.0)};
  for (const Eigen::Quaterniond& q_true : poses) {
    QuatFilter f;
    f.Update(IdealSample(q_true, 3.0));
    ASSERT_TRUE(f.state().initialised);
    EXPECT_LE(AngleBetween(f.q_world_sensor(), q_true), kClosedFormTol_rad)
        << q_true.coeffs().transpose();
    EXPECT_EQ(f.state().samples, 1u);
    EXPECT_NEAR(f.state().mag_ref_norm_uT, kField_uT.norm(), 1e-9);
    EXPECT_NEAR(f.state().mag_ref_dip_rad, std::atan2(kFieldDown_uT, kFieldNorth_uT), 1e-12);
  }
}

TEST(QuatFilterTest, WithoutMagInitialisesTiltWithZeroHeading) {
  QuatFilterParams params;
  params.use_mag = false;
  QuatFilter f(params);
  f.Update(IdealSample(Quat(25.0, -40.0, 130.0), 0.0));
  EXPECT_LE(AngleBetween(f.q_world_sensor(), Quat(25.0, -40.0, 0.0)), kClosedFormTol_rad);
}

TEST(QuatFilterTest, ConstantRateMatchesClosedForm) {
  const Eigen::Vector3d w_radps(0.4, -0.7, 1.1);  // 1.36 rad/s, body frame
  const Eigen::Quaterniond q0 = Quat(20.0, 35.0, -70.0);
  for (const double rate_hz : {25.0, 100.0, 1000.0}) {
    QuatFilter f;
    const int steps = static_cast<int>(10.0 * rate_hz);
    for (int k = 0; k <= steps; ++k) {
      const double t_s = k / rate_hz;
      f.Update(IdealSample(q0 * QuatFromRotationVector(w_radps * t_s), t_s, w_radps));
    }
    // q(t) = q0 ⊗ Exp(ω·t): the trapezoidal step is exact for a constant rate, and ideal
    // acc/mag readings leave nothing to correct.
    const Eigen::Quaterniond q_closed = q0 * QuatFromRotationVector(w_radps * 10.0);
    EXPECT_LE(AngleBetween(f.q_world_sensor(), q_closed), kIntegrationTol_rad) << rate_hz;
    EXPECT_LE(f.state().gyr_bias_radps.norm(), kIntegrationTol_rad) << rate_hz;
    EXPECT_EQ(f.state().rest_samples, 0u);
  }
}

// A turn about a fixed axis at a rate growing linearly, θ(t) = a·t + c·t²/2, sampled both ways:
// the rate at each time stamp, and the mean rate over the interval ending at it. Each convention
// integrates its own samples exactly (a linear rate's trapezoid is exact, and so is the interval
// mean's rectangle); read the other way, a sample is half a step off in time and the estimate
// lags or leads.
TEST(QuatFilterTest, GyroSamplesInstantaneousOrIntervalMeanEachExact) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.4, -0.7, 1.1).normalized();
  const double a = 0.3, c = 0.2;  // rad/s, rad/s²
  const Eigen::Quaterniond q0 = Quat(20.0, 35.0, -70.0);
  auto theta = [&](double t) { return a * t + 0.5 * c * t * t; };
  const double rate_hz = 100.0;
  const int steps = 1000;
  for (const GyroSamples samples : {GyroSamples::kInstantaneous, GyroSamples::kIntervalMean}) {
    for (const GyroSamples read_as : {GyroSamples::kInstantaneous, GyroSamples::kIntervalMean}) {
      QuatFilterParams p;
      p.gyro_samples = read_as;
      QuatFilter f(p);
      for (int k = 0; k <= steps; ++k) {
        const double t = k / rate_hz, t_prev = (k - 1) / rate_hz;
        const double w = samples == GyroSamples::kInstantaneous
                             ? a + c * t
                             : (theta(t) - theta(t_prev)) * rate_hz;  // the interval's mean
        f.Update(IdealSample(q0 * QuatFromRotationVector(axis * theta(t)), t, axis * w));
      }
      const Eigen::Quaterniond q_true = q0 * QuatFromRotationVector(axis * theta(steps / rate_hz));
      const double err = AngleBetween(f.q_world_sensor(), q_true);
      if (samples == read_as)
        EXPECT_LE(err, kIntegrationTol_rad) << GyroSamplesName(samples);
      else  // the ideal acc and mag pull it back, but not all the way
        EXPECT_GE(err, 1e3 * kIntegrationTol_rad)
            << GyroSamplesName(samples) << " read as " << GyroSamplesName(read_as);
    }
  }
}

TEST(QuatFilterTest, GyroSamplesNamesRoundTrip) {
  for (const GyroSamples g : {GyroSamples::kInstantaneous, GyroSamples::kIntervalMean}) {
    GyroSamples back =
        g == GyroSamples::kInstantaneous ? GyroSamples::kIntervalMean : GyroSamples::kInstantaneous;
    EXPECT_TRUE(GyroSamplesFromString(GyroSamplesName(g), back));
    EXPECT_EQ(back, g);
  }
  GyroSamples unchanged = GyroSamples::kIntervalMean;
  EXPECT_FALSE(GyroSamplesFromString("trapezoidal", unchanged));
  EXPECT_EQ(unchanged, GyroSamples::kIntervalMean);
  QuatFilterParams bad;
  bad.gyro_samples = static_cast<GyroSamples>(7);
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

// A sensor turning steadily about a tilted axis whose magnetometer samples the field 12 ms late:
// the field it reads is turned by ω·δ (2° about the vertical here), and the heading follows it.
// Estimated (or given) the delay, each field sample is turned back and the heading error shrinks;
// the estimate finds the 12 ms.
TEST(QuatFilterTest, MagDelayEstimatedAndCompensated) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.4, 0.9).normalized();
  const Eigen::Quaterniond q0 = Quat(5.0, -10.0, 40.0);
  auto theta = [](double t) { return 3.0 * t + 0.5 * std::sin(2 * kPi * 0.5 * t); };
  auto rate = [](double t) { return 3.0 + 0.5 * 2 * kPi * 0.5 * std::cos(2 * kPi * 0.5 * t); };
  auto truth = [&](double t) { return q0 * QuatFromRotationVector(axis * theta(t)); };
  const double delay_s = 0.012, rate_hz = 200.0, seconds = 60.0;
  struct Run {
    double heading_rms_rad;
    double delay_s;
  };
  auto run = [&](bool estimate, double fixed_s) {
    QuatFilterParams p;
    p.estimate_mag_delay = estimate;
    p.mag_delay_s = fixed_s;
    QuatFilter f(p);
    double sum = 0.0;
    int n = 0;
    for (int k = 0; k <= seconds * rate_hz; ++k) {
      const double t = k / rate_hz;
      ImuSample s = IdealSample(truth(t), t, axis * rate(t));
      s.mag_uT = truth(t - delay_s).conjugate() * kField_uT;  // sampled late
      f.Update(s);
      if (t > seconds / 2) sum += std::pow(Error(f, truth(t)).heading_rad, 2), ++n;
    }
    return Run{std::sqrt(sum / n), f.state().mag_delay.delay_s()};
  };
  const Run as_sampled = run(false, 0.0), estimated = run(true, 0.0), told = run(false, delay_s);
  EXPECT_NEAR(estimated.delay_s, delay_s, 1e-3);
  EXPECT_EQ(as_sampled.delay_s, 0.0);
  // as sampled 0.40°; estimated 0.12° (the estimate settles over the first half); told 0.001°
  EXPECT_GT(as_sampled.heading_rms_rad, 2.0 * estimated.heading_rms_rad);
  EXPECT_GT(as_sampled.heading_rms_rad, 100.0 * told.heading_rms_rad);
}

TEST(QuatFilterTest, StaticBiasIsLearnedAtRestAndHeadingStopsDrifting) {
  constexpr double kBiasTol_radps = 1e-3;  // 3 mrad/s noise averaged over ≥ 1000 samples: 10σ+
  constexpr double kHeldDrift_rad = 0.5 * kRadPerDeg;  // 30 s × a residual bias of ~1e-4 rad/s
  SimOptions o;
  o.rate = ZeroRate;
  o.q0 = Quat(25.0, -15.0, 60.0);
  o.gyr_bias_radps = Eigen::Vector3d(0.012, -0.015, 0.010);  // |b| = 1.2°/s
  o.gyr_noise_radps = 0.003;
  o.acc_noise_mps2 = 0.02;
  o.duration_s = 60.0;
  const Recording rec = Simulate(o);

  for (const bool estimate : {true, false}) {
    QuatFilterParams params;
    params.use_mag = false;  // the heading rides on the gyro alone: any bias shows as drift
    params.estimate_gyro_bias = estimate;
    QuatFilter f(params);
    double heading_at_30_rad = 0.0;
    for (std::size_t k = 0; k < rec.samples.size(); ++k) {
      f.Update(rec.samples[k]);
      if (k == 3000) {  // t = 30 s
        heading_at_30_rad = SignedHeadingError(f.q_world_sensor(), rec.truth[k]);
        if (estimate) {
          EXPECT_TRUE(f.state().at_rest);
          EXPECT_LE((f.state().gyr_bias_radps - o.gyr_bias_radps).norm(), kBiasTol_radps);
        }
      }
    }
    const double drift_rad =
        std::abs(SignedHeadingError(f.q_world_sensor(), rec.truth.back()) - heading_at_30_rad);
    if (estimate) {
      EXPECT_GT(f.state().rest_samples, 5000u);
      EXPECT_LE((f.state().gyr_bias_radps - o.gyr_bias_radps).norm(), kBiasTol_radps);
      EXPECT_LE(drift_rad, kHeldDrift_rad);
      EXPECT_LE(Error(f, rec.truth.back()).inclination_rad, 0.2 * kRadPerDeg);
    } else {
      // the ablation drifts at the bias's vertical component, b·down ≈ 0.33°/s here (and the
      // accelerometer holds the tilt only to |b_horizontal|·(τ_lp + σ_acc/σ_gyro) ≈ 13°).
      EXPECT_EQ(f.state().gyr_bias_radps, Eigen::Vector3d::Zero());
      EXPECT_GT(drift_rad, 5.0 * kRadPerDeg);
    }
  }
}

TEST(QuatFilterTest, RestIsSeenThroughALargeBias) {
  // an L3G4200D-sized zero-rate level (≈ 10 °/s): |ω − b| starts far above rest_gyro_radps, but
  // the readings are steady, so rest is detected and the bias is read off the gyro.
  constexpr double kBiasTol_radps = 2e-3;
  SimOptions o;
  o.rate = ZeroRate;
  o.q0 = Quat(-40.0, 10.0, 120.0);
  o.gyr_bias_radps = Eigen::Vector3d(0.10, -0.12, 0.08);
  o.gyr_noise_radps = 0.003;
  o.acc_noise_mps2 = 0.02;
  o.duration_s = 5.0;
  const Recording rec = Simulate(o);
  QuatFilter f;
  for (const ImuSample& s : rec.samples) f.Update(s);
  EXPECT_TRUE(f.state().at_rest);
  EXPECT_GT(f.state().rest_samples, 100u);
  EXPECT_LE((f.state().gyr_bias_radps - o.gyr_bias_radps).norm(), kBiasTol_radps);
}

TEST(QuatFilterTest, SixDModeHoldsHeadingOnTheGyro) {
  QuatFilterParams params;
  params.use_mag = false;
  QuatFilter f(params);
  // a level sensor turning about the vertical at 0.3 rad/s for 5 s, with a field that would pull
  // the heading elsewhere if it were used.
  const Eigen::Vector3d w_radps(0.0, 0.0, 0.3);
  const Eigen::Vector3d wrong_field_uT(-10.0, 25.0, 40.0);
  for (int k = 0; k <= 500; ++k) {
    const double t_s = 0.01 * k;
    f.Update(IdealSample(QuatFromRotationVector(w_radps * t_s), t_s, w_radps, wrong_field_uT));
  }
  EXPECT_EQ(f.state().heading_updates, 0u);
  EXPECT_LE(AngleBetween(f.q_world_sensor(), QuatFromRotationVector(w_radps * 5.0)),
            kIntegrationTol_rad);
}

// a static sensor; from 20 s to 35 s the field is disturbed in a way that would turn the heading by
// 40° if it were believed.
void RunDisturbance(const Eigen::Vector3d& disturbed_field_uT) {
  constexpr double kHoldTol_rad = 0.5 * kRadPerDeg;  // noise-free gyro, noisy mag before
  constexpr double kRecoveredTol_rad = 0.5 * kRadPerDeg;
  SimOptions o;
  o.rate = ZeroRate;
  o.duration_s = 50.0;
  o.mag_noise_uT = 0.3;
  o.acc_noise_mps2 = 0.02;
  Recording rec = Simulate(o);
  const Eigen::Quaterniond q_true = rec.truth.front();
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 0.3);
  for (ImuSample& s : rec.samples) {
    if (s.t_s >= 20.0 && s.t_s < 35.0) {
      s.mag_uT =
          q_true.conjugate() * disturbed_field_uT + Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    }
  }
  QuatFilter f;
  std::uint64_t flagged = 0, window = 0, heading_updates_at_end = 0;
  double p_heading_before = 0.0, p_heading_end = 0.0;
  for (std::size_t k = 0; k < rec.samples.size(); ++k) {
    const ImuSample& s = rec.samples[k];
    f.Update(s);
    const bool in_window = s.t_s >= 20.0 && s.t_s < 35.0;
    if (k == 1999) p_heading_before = f.state().P(2, 2);  // t = 19.99 s
    if (in_window) {
      ++window;
      flagged += f.state().mag_disturbed;
      EXPECT_LE(Error(f, q_true).heading_rad, kHoldTol_rad) << s.t_s;
      p_heading_end = f.state().P(2, 2);
      heading_updates_at_end = f.state().heading_updates;
    }
    // the raw field must look right over about a second (its low-passed disagreement below half
    // the tolerance, from 3 tolerances: ln 6 ≈ 1.8 s) before it steers the heading again.
    if (s.t_s >= 38.0) {
      EXPECT_FALSE(f.state().mag_disturbed) << s.t_s;
      EXPECT_LE(Error(f, q_true).heading_rad, kRecoveredTol_rad) << s.t_s;
    }
  }
  EXPECT_EQ(flagged, window);
  EXPECT_GE(f.state().mag_rejected, window);
  // heading uncertainty grew while the gyro alone carried it, and the magnetometer is back.
  EXPECT_GT(p_heading_end, p_heading_before);
  EXPECT_GT(f.state().heading_updates, heading_updates_at_end + 1000);
}

TEST(QuatFilterTest, FieldNormDisturbanceIsFlaggedHeldAndRecovered) {
  // +30 % norm, and turned 40° about the vertical (dip unchanged).
  RunDisturbance(1.3 *
                 (Eigen::AngleAxisd(40.0 * kRadPerDeg, Eigen::Vector3d::UnitZ()) * kField_uT));
}

TEST(QuatFilterTest, DipDisturbanceIsFlaggedHeldAndRecovered) {
  // same norm, dip 58° → 43°, and turned 40° about the vertical.
  const double dip_rad = 43.0 * kRadPerDeg;
  const Eigen::Vector3d tilted_uT(kField_uT.norm() * std::cos(dip_rad), 0.0,
                                  kField_uT.norm() * std::sin(dip_rad));
  RunDisturbance(Eigen::AngleAxisd(40.0 * kRadPerDeg, Eigen::Vector3d::UnitZ()) * tilted_uT);
}

TEST(QuatFilterTest, MagUpdateNeverChangesInclination) {
  const Eigen::Quaterniond q_true = Quat(30.0, -25.0, 50.0);
  QuatFilterParams params;
  // no rest detection: its bias observation would feed the planted correlations back into the
  // tilt, which is the Kalman filter at work, not the magnetometer.
  params.rest_min_s = 1e9;
  QuatFilter f(params);
  f.Update(IdealSample(q_true, 0.0));
  // strong artificial correlation between tilt, heading and bias: a plain Kalman gain would tilt.
  QuatFilterState st = f.state();
  st.P(0, 2) = st.P(2, 0) = 0.5 * std::sqrt(st.P(0, 0) * st.P(2, 2));
  st.P(1, 2) = st.P(2, 1) = -0.4 * std::sqrt(st.P(1, 1) * st.P(2, 2));
  st.P(3, 2) = st.P(2, 3) = 0.3 * std::sqrt(st.P(3, 3) * st.P(2, 2));
  f.set_state(st);
  // a field turned 30° about the vertical: same norm and dip, so it passes the disturbance tests
  // and is used, but it disagrees with the (correct) heading.
  const Eigen::Vector3d turned_uT =
      Eigen::AngleAxisd(30.0 * kRadPerDeg, Eigen::Vector3d::UnitZ()) * kField_uT;
  const Eigen::Vector3d down_true = DownInSensor(q_true);
  for (int k = 1; k <= 500; ++k) {
    f.Update(IdealSample(q_true, 0.01 * k, Eigen::Vector3d::Zero(), turned_uT));
    ASSERT_LE((DownInSensor(f.q_world_sensor()) - down_true).norm(), kIntegrationTol_rad) << k;
  }
  EXPECT_EQ(f.state().heading_updates, 500u);
  EXPECT_EQ(f.state().mag_rejected, 0u);
  EXPECT_GT(Error(f, q_true).heading_rad, 10.0 * kRadPerDeg);  // the heading did follow
}

TEST(QuatFilterTest, RejectsNonFiniteAndTimeGoingBack) {
  const Eigen::Quaterniond q_true = Quat(10.0, 20.0, 30.0);
  QuatFilter f;
  f.Update(IdealSample(q_true, 1.0));
  f.Update(IdealSample(q_true, 1.01));
  const QuatFilterState before = f.state();

  const double nan = std::numeric_limits<double>::quiet_NaN();
  ImuSample nan_gyr = IdealSample(q_true, 1.02);
  nan_gyr.gyr_radps.y() = nan;
  ImuSample inf_mag = IdealSample(q_true, 1.02);
  inf_mag.mag_uT.x() = std::numeric_limits<double>::infinity();
  ImuSample nan_acc = IdealSample(q_true, 1.02);
  nan_acc.acc_mps2.z() = nan;
  for (const ImuSample& s : {nan_gyr, inf_mag, nan_acc, IdealSample(q_true, nan),
                             IdealSample(q_true, 1.01), IdealSample(q_true, 0.5)}) {
    f.Update(s);
  }
  EXPECT_EQ(f.state().rejected, 6u);
  EXPECT_EQ(f.state().samples, before.samples);
  EXPECT_EQ(f.state().t_s, before.t_s);
  EXPECT_EQ(f.q_world_sensor().coeffs(), before.q_world_sensor.coeffs());
  EXPECT_EQ(f.state().P, before.P);
  f.Update(IdealSample(q_true, 1.02));
  EXPECT_EQ(f.state().samples, before.samples + 1);
  EXPECT_LE(AngleBetween(f.q_world_sensor(), q_true), kIntegrationTol_rad);

  // a rejected first sample leaves the filter uninitialised
  QuatFilter fresh;
  fresh.Update(nan_gyr);
  EXPECT_FALSE(fresh.state().initialised);
  EXPECT_EQ(fresh.state().rejected, 1u);
}

TEST(QuatFilterTest, GapReinitialisesAndKeepsTheBias) {
  QuatFilter f;  // max_gap_s = 1
  f.Update(IdealSample(Quat(0.0, 0.0, 0.0), 0.0));
  f.Update(IdealSample(Quat(0.0, 0.0, 0.0), 0.01));
  QuatFilterState st = f.state();
  st.gyr_bias_radps = Eigen::Vector3d(0.01, 0.02, -0.03);
  f.set_state(st);
  const Eigen::Quaterniond q_new = Quat(-40.0, 25.0, 160.0);
  f.Update(IdealSample(q_new, 2.0));
  // a filter update would move only part of the way; re-initialisation jumps to the fix
  EXPECT_LE(AngleBetween(f.q_world_sensor(), q_new), kClosedFormTol_rad);
  EXPECT_EQ(f.state().gyr_bias_radps, st.gyr_bias_radps);  // a property of the gyro, kept
  EXPECT_EQ(f.state().P.topRightCorner(3, 3).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(f.state().samples, 3u);
}

TEST(QuatFilterTest, StateRoundTripReproducesOutput) {
  SimOptions o;
  o.duration_s = 4.0;
  o.gyr_noise_radps = 0.01;
  o.acc_noise_mps2 = 0.05;
  o.mag_noise_uT = 0.5;
  o.lin_acc_mps2 = 1.0;
  const Recording rec = Simulate(o);
  QuatFilter a;
  for (std::size_t k = 0; k < 150; ++k) a.Update(rec.samples[k]);
  const QuatFilterState saved = a.state();
  QuatFilter b;
  b.set_state(saved);
  for (std::size_t k = 150; k < rec.samples.size(); ++k) {
    a.Update(rec.samples[k]);
    b.Update(rec.samples[k]);
    ASSERT_EQ(a.q_world_sensor().coeffs(), b.q_world_sensor().coeffs()) << k;
  }
  EXPECT_EQ(a.state().P, b.state().P);
  EXPECT_EQ(a.state().gyr_bias_radps, b.state().gyr_bias_radps);
  EXPECT_EQ(a.state().samples, b.state().samples);
}

TEST(QuatFilterTest, FirstReferenceIsLearnedOverTheSettleWindow) {
  // a still, level sensor whose first sample carries a 1.2 m/s² push along x (a skin-mounted
  // sensor's first sample is as likely off by this): initialised 7° tilted, so the first
  // sample's field shows a dip 7° off. learned from that one sample, the reference would reject
  // the true field ever after (beyond the 5° tolerance); learned over the 3 s settle window, it
  // ends with the tilt of 3 s later (~2° off, still converging), and the field is used.
  SimOptions o;
  o.rate = ZeroRate;
  o.q0 = Eigen::Quaterniond::Identity();
  o.duration_s = 20.0;
  o.acc_noise_mps2 = 0.02;
  o.mag_noise_uT = 0.3;
  Recording rec = Simulate(o);
  rec.samples[0].acc_mps2.x() += 1.2;
  for (const double settle_s : {0.0, 3.0}) {
    QuatFilterParams params;
    params.mag_ref_settle_s = settle_s;
    QuatFilter f(params);
    std::uint64_t rejected_at_10s = 0;
    for (std::size_t k = 0; k < rec.samples.size(); ++k) {
      const ImuSample& s = rec.samples[k];
      f.Update(s);
      if (s.t_s <= 10.0) rejected_at_10s = f.state().mag_rejected;
    }
    const std::uint64_t rejected_late = f.state().mag_rejected - rejected_at_10s;
    if (settle_s == 0.0) {
      EXPECT_EQ(rejected_late, 1000u);  // every sample of the last 10 s
      EXPECT_TRUE(f.state().mag_disturbed);
    } else {
      EXPECT_EQ(f.state().mag_rejected, 0u);
      EXPECT_NEAR(f.state().mag_ref_dip_rad, std::atan2(kFieldDown_uT, kFieldNorth_uT),
                  2.5 * kRadPerDeg);
      EXPECT_LE(Error(f, rec.truth.back()).total_rad, 0.2 * kRadPerDeg);
    }
  }
}

TEST(QuatFilterTest, ReverseTimeRetracesTheRecordingBackwards) {
  // forward over 5 s of a turning sensor with a gyro bias, then the same samples backwards
  // (t → −t, ω → −ω): the filter ends where the recording started, bias and all. twice
  // ReverseTime is the identity.
  SimOptions o;
  o.duration_s = 5.0;
  o.gyr_bias_radps = Eigen::Vector3d(0.02, -0.03, 0.01);
  const Recording rec = Simulate(o);
  QuatFilterParams params;
  params.gyro_bias_init_radps = 1e-6;  // told the bias exactly: only the integration is tested
  QuatFilter f(params);
  QuatFilterState st = f.state();
  st.gyr_bias_radps = o.gyr_bias_radps;
  f.set_state(st);
  for (const ImuSample& s : rec.samples) f.Update(s);
  QuatFilter g = f;
  g.ReverseTime();
  g.ReverseTime();
  EXPECT_EQ(g.state().t_s, f.state().t_s);
  EXPECT_EQ(g.state().gyr_bias_radps, f.state().gyr_bias_radps);
  EXPECT_EQ(g.state().P, f.state().P);

  f.ReverseTime();
  EXPECT_LE((f.state().gyr_bias_radps + o.gyr_bias_radps).norm(), 1e-6);
  for (std::size_t i = rec.samples.size(); i-- > 0;) {
    ImuSample s = rec.samples[i];
    s.t_s = -s.t_s;
    s.gyr_radps = -s.gyr_radps;
    f.Update(s);
  }
  f.ReverseTime();
  EXPECT_EQ(f.state().t_s, rec.samples.front().t_s);
  EXPECT_LE((f.state().gyr_bias_radps - o.gyr_bias_radps).norm(), 1e-4);
  EXPECT_LE(AngleBetween(f.q_world_sensor(), rec.truth.front()), 1e-4);
}

// Interval-mean samples backwards: the interval just left is covered by the previous sample fed
// (the later in time), so a backward pass over exact interval means is exact too: at every
// sample it is where the turn was (the growing-rate turn of the test above).
TEST(QuatFilterTest, ReverseTimeRetracesIntervalMeanSamples) {
  const Eigen::Vector3d axis = Eigen::Vector3d(-0.2, 0.9, 0.3).normalized();
  const double a = -0.4, c = 0.3;  // rad/s, rad/s²
  const Eigen::Quaterniond q0 = Quat(-15.0, 25.0, 110.0);
  auto theta = [&](double t) { return a * t + 0.5 * c * t * t; };
  auto truth = [&](double t) { return q0 * QuatFromRotationVector(axis * theta(t)); };
  const double rate_hz = 100.0;
  const int steps = 500;
  std::vector<ImuSample> rec;
  for (int k = 0; k <= steps; ++k) {
    const double t = k / rate_hz;
    rec.push_back(IdealSample(truth(t), t, axis * (theta(t) - theta(t - 1 / rate_hz)) * rate_hz));
  }
  QuatFilterParams params;
  params.gyro_samples = GyroSamples::kIntervalMean;
  QuatFilter f(params);
  for (const ImuSample& s : rec) f.Update(s);
  f.ReverseTime();
  EXPECT_TRUE(f.state().time_reversed);
  double worst = 0.0;
  for (std::size_t i = rec.size() - 1; i-- > 0;) {
    ImuSample s = rec[i];
    s.t_s = -s.t_s;
    s.gyr_radps = -s.gyr_radps;
    f.Update(s);
    worst = std::max(worst, AngleBetween(f.q_world_sensor(), truth(rec[i].t_s)));
  }
  EXPECT_LE(worst, kIntegrationTol_rad);
  f.ReverseTime();
  EXPECT_FALSE(f.state().time_reversed);
}

TEST(QuatFilterTest, WarmStartLearnsTheBiasFromTheHead) {
  // an L3G4200D-sized zero-rate level (6°–7°/s per axis) on a sensor that never rests: a cold
  // filter starts with the bias unknown and its first seconds wander; warm-started on 10 s, the
  // filter starts at t = 0 with the bias it learned from them.
  SimOptions o;
  o.duration_s = 10.0;
  o.gyr_bias_radps = Eigen::Vector3d(0.10, -0.12, 0.11);
  o.gyr_noise_radps = 0.003;
  o.acc_noise_mps2 = 0.03;
  o.mag_noise_uT = 0.5;
  const Recording rec = Simulate(o);
  auto worst_first_2s = [&](QuatFilter& f, std::size_t from) {
    double worst = 0.0;
    for (std::size_t k = from; k < rec.samples.size() && rec.samples[k].t_s <= 2.0; ++k) {
      f.Update(rec.samples[k]);
      worst = std::max(worst, Error(f, rec.truth[k]).total_rad);
    }
    return worst;
  };
  QuatFilter cold;
  const double cold_rad = worst_first_2s(cold, 0);
  QuatFilter warm;
  EXPECT_EQ(WarmStart(warm, rec.samples), 0.0);
  EXPECT_EQ(warm.state().samples, 1u);  // as if only the first sample had been fed
  EXPECT_EQ(warm.state().rejected, 0u);
  const double cold_bias_radps = (cold.state().gyr_bias_radps - o.gyr_bias_radps).norm();
  const double warm_bias_radps = (warm.state().gyr_bias_radps - o.gyr_bias_radps).norm();
  const double warm_rad = worst_first_2s(warm, 1);
  // measured: cold 10.7° worst, its bias still 0.10 rad/s off at 2 s; warm 1.5°, 0.02 rad/s
  EXPECT_LE(warm_bias_radps, 0.04);
  EXPECT_LE(warm_bias_radps, 0.5 * cold_bias_radps);
  EXPECT_LE(warm_rad, 2.0 * kRadPerDeg);
  EXPECT_GE(cold_rad, 5.0 * warm_rad) << "cold " << cold_rad << ", warm " << warm_rad;

  // nothing usable: the filter is left as it was
  QuatFilter none;
  ImuSample bad = rec.samples[0];
  bad.acc_mps2.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(WarmStart(none, {bad})));
  EXPECT_FALSE(none.state().initialised);
}

TEST(QuatFilterTest, TracksAMovingAcceleratingSensorAtAnyRate) {
  // realistic noise and 1 m/s² of linear acceleration (the low-pass leaves ≈ 0.4 m/s² of it at
  // 2 rad/s, 2.5° of apparent tilt before the Kalman gain); worst errors after a 10 s warm-up.
  constexpr double kInclinationTol_rad = 2.0 * kRadPerDeg;
  constexpr double kHeadingTol_rad = 3.0 * kRadPerDeg;  // tilt errors leak ×tan(dip) = ×1.6
  for (const double rate_hz : {25.0, 100.0, 1000.0}) {
    SimOptions o;
    o.rate_hz = rate_hz;
    o.duration_s = 60.0;
    o.gyr_bias_radps = Eigen::Vector3d(0.005, -0.004, 0.003);
    o.gyr_noise_radps = 0.003;
    o.acc_noise_mps2 = 0.03;
    o.mag_noise_uT = 0.5;
    o.lin_acc_mps2 = 1.0;
    o.seed = static_cast<unsigned>(rate_hz);
    const Recording rec = Simulate(o);
    QuatFilter f;
    double worst_incl = 0.0, worst_heading = 0.0;
    for (std::size_t k = 0; k < rec.samples.size(); ++k) {
      f.Update(rec.samples[k]);
      if (rec.samples[k].t_s < 10.0) continue;
      const OrientationError e = Error(f, rec.truth[k]);
      worst_incl = std::max(worst_incl, e.inclination_rad);
      worst_heading = std::max(worst_heading, e.heading_rad);
    }
    EXPECT_LE(worst_incl, kInclinationTol_rad) << rate_hz;
    EXPECT_LE(worst_heading, kHeadingTol_rad) << rate_hz;
  }
}

TEST(QuatFilterTest, HardIronIsEstimatedUsedAndDroppedWithTheMagnet) {
  constexpr double kOffsetTol_uT = 1.0;                 // 0.5 µT noise, hundreds of points
  constexpr double kHeadingTol_rad = 3.0 * kRadPerDeg;  // with the corrected field
  SimOptions o;
  o.duration_s = 150.0;
  o.gyr_noise_radps = 0.003;
  o.acc_noise_mps2 = 0.03;
  o.mag_noise_uT = 0.5;
  o.hard_iron_uT = Eigen::Vector3d(20.0, -15.0, 30.0);  // a magnet on the sensor, 40 µT
  o.hard_iron_from_s = 10.0;
  o.hard_iron_until_s = 110.0;
  const Recording rec = Simulate(o);
  QuatFilter f;
  double worst_heading_in_use = 0.0;
  std::uint64_t in_use = 0;
  for (std::size_t k = 0; k < rec.samples.size(); ++k) {
    f.Update(rec.samples[k]);
    const double t_s = rec.samples[k].t_s;
    if (t_s >= 90.0 && t_s < 110.0) {
      EXPECT_TRUE(f.state().hard_iron_valid) << t_s;
      EXPECT_LE((f.state().hard_iron_uT - o.hard_iron_uT).norm(), kOffsetTol_uT) << t_s;
    }
    if (f.state().hard_iron_in_use) {
      ++in_use;
      worst_heading_in_use = std::max(worst_heading_in_use, Error(f, rec.truth[k]).heading_rad);
    }
    if (t_s >= 115.0) {
      // the magnet is gone: the raw field explains the data again.
      EXPECT_FALSE(f.state().hard_iron_in_use) << t_s;
      EXPECT_FALSE(f.state().mag_disturbed) << t_s;
    }
  }
  EXPECT_GT(in_use, 3000u);  // ≥ 30 s of the 100 s with the magnet
  EXPECT_LE(worst_heading_in_use, kHeadingTol_rad);
  EXPECT_LE(Error(f, rec.truth.back()).total_rad, kHeadingTol_rad);
}

TEST(QuatFilterTest, StartingWithAMagnetOnTheSensorLearnsTheEarthFieldFromTheFit) {
  constexpr double kHeadingTol_rad = 3.0 * kRadPerDeg;
  SimOptions o;
  o.duration_s = 120.0;
  o.gyr_noise_radps = 0.003;
  o.acc_noise_mps2 = 0.03;
  o.mag_noise_uT = 0.5;
  o.hard_iron_uT = Eigen::Vector3d(-25.0, 10.0, 20.0);  // there from the first sample
  const Recording rec = Simulate(o);
  QuatFilter f;
  double worst_heading_rad = 0.0;
  for (std::size_t k = 0; k < rec.samples.size(); ++k) {
    f.Update(rec.samples[k]);
    if (rec.samples[k].t_s >= 100.0) {
      EXPECT_TRUE(f.state().hard_iron_in_use) << rec.samples[k].t_s;
      worst_heading_rad = std::max(worst_heading_rad, Error(f, rec.truth[k]).heading_rad);
    }
  }
  // the first sample's field (|m + c|) was a wrong reference; a sound fit whose corrected field
  // stayed self-consistent for mag_new_ref_s replaced it with the earth's.
  EXPECT_NEAR(f.state().mag_ref_norm_uT, kField_uT.norm(), 0.05 * kField_uT.norm());
  EXPECT_LE(worst_heading_rad, kHeadingTol_rad);
}

// Unit norm over 10^7 updates (about 3 s in Release; the normalisation after every
// rotation keeps it at rounding level, checked every 10^6 updates, not only at the end).
TEST(QuatFilterTest, UnitNormOverTenMillionUpdates) {
  constexpr double kNormTol = 1e-12;
  constexpr int kUpdates = 10000000;
  std::mt19937 rng(42);
  std::normal_distribution<double> n01(0.0, 1.0);
  QuatFilter f;
  Eigen::Vector3d w_radps = Eigen::Vector3d::Zero();
  ImuSample s;
  double worst_norm_error = 0.0;
  for (int k = 0; k < kUpdates; ++k) {
    // a random-walk rate (≈ 3 rad/s rms), readings loosely tied to no particular pose
    w_radps = 0.999 * w_radps + 0.15 * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    s.t_s = 1e-3 * k;
    s.gyr_radps = w_radps;
    s.acc_mps2 = Eigen::Vector3d(n01(rng), n01(rng), 9.8 + n01(rng));
    s.mag_uT = Eigen::Vector3d(20.0 + n01(rng), n01(rng), 40.0 + n01(rng));
    f.Update(s);
    if ((k + 1) % 1000000 == 0)
      worst_norm_error = std::max(worst_norm_error, std::abs(f.q_world_sensor().norm() - 1.0));
  }
  EXPECT_LE(worst_norm_error, kNormTol);
  EXPECT_TRUE(f.state().P.allFinite());
  EXPECT_EQ(f.state().P, f.state().P.transpose());
  EXPECT_GT(f.state().P.diagonal().minCoeff(), 0.0);
  EXPECT_EQ(f.state().samples, static_cast<std::uint64_t>(kUpdates));
}

TEST(QuatFilterTest, UpdateDoesNotAllocate) {
  SimOptions o;
  o.duration_s = 20.0;
  o.mag_noise_uT = 0.5;
  o.hard_iron_uT = Eigen::Vector3d(20.0, -15.0, 30.0);  // exercises the sphere fit
  o.hard_iron_from_s = 5.0;
  Recording rec = Simulate(o);
  rec.samples[50].acc_mps2.x() = std::numeric_limits<double>::quiet_NaN();  // rejected path
  rec.samples[120].acc_mps2 *= 3.0;                                         // gated path
  rec.samples[150].t_s = 0.0;                                               // time going back
  QuatFilter f;
  const long before = g_allocations;
  for (const ImuSample& s : rec.samples) f.Update(s);
  EXPECT_EQ(g_allocations - before, 0);
  EXPECT_EQ(f.state().rejected, 2u);
  EXPECT_GT(f.state().hard_iron_points, 0u);
}

}  // namespace
}  // namespace armsim::tracker
