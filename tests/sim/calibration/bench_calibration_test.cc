#include "sim/calibration/bench_calibration.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "sim/metrics/metric_catalogue.h"
#include "sim/run/run.h"
#include "sim/scenario/scenario.h"
#include "test_util.h"
#include "tracker/rotation.h"

namespace armsim::sim {
namespace {

constexpr double kG = 9.80665;

ImuErrors PaperParts() {
  // the presets of scenarios/paper_square_parts.yaml, loaded the way a scenario loads them
  const Scenario sc = LoadScenario(testing::SourcePath("scenarios/paper_square_parts.yaml"));
  return sc.fore.errors;
}

double At(const Json& m, const std::string& path) {
  const Json* v = FindMetric(m, path);
  EXPECT_NE(v, nullptr) << path;
  return v == nullptr ? 0.0 : v->get<double>();
}

std::string TempScenario(const std::string& name, const std::string& imu_fore,
                         const std::string& top = "") {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("armsim_bench_" + name + ".yaml")).string();
  std::ofstream out(path);
  out << "model: " << testing::SourcePath("models/arm.xml") << "\n"
      << "motion: {kind: elbow_cycles, count: 1, period_s: 2}\n"
      << "imu:\n  fore:\n"
      << imu_fore << top;
  return path;
}

// ---------------------------------------------------------------------------------------------
// The bench signal

TEST(BenchSignal, HoldsAreExactlyStaticAndMovesContinuous) {
  BenchCalibrationConfig cfg;
  const BenchSignal s = BuildBenchSignal(cfg, 1000.0);
  const IdealImuSignal& x = s.ideal;
  ASSERT_EQ(s.poses.size(), 26u);
  EXPECT_DOUBLE_EQ(s.duration_s, 26 * 2.0 + 25 * 1.0);
  ASSERT_EQ(x.size(), 77001u);
  const double B = kBenchFieldNed_uT.norm();
  std::size_t held = 0;
  for (const BenchPose& p : s.poses) {
    const auto j0 = static_cast<std::size_t>(std::llround(p.t_begin_s * 1000.0));
    const auto j1 = static_cast<std::size_t>(std::llround(p.t_end_s * 1000.0));
    const Eigen::Vector3d up = p.q_world_sensor.inverse() * Eigen::Vector3d(0, 0, -1);
    for (std::size_t j = j0; j <= j1; ++j, ++held) {
      ASSERT_EQ(x.gyr_radps[j], Eigen::Vector3d::Zero()) << j;
      ASSERT_EQ(x.acc_mps2[j], x.acc_mps2[j0]) << j;
      ASSERT_EQ(x.mag_uT[j], x.mag_uT[j0]) << j;
      ASSERT_NEAR(x.acc_mps2[j].norm(), kG, 1e-12);
      ASSERT_NEAR(x.mag_uT[j].norm(), B, 1e-12);
    }
    EXPECT_LT((x.acc_mps2[j0] - kG * up).norm(), 1e-12);  // at rest the specific force is up
    // the field keeps its dip against up: m·u = B·up_world = −44.10 µT
    EXPECT_NEAR(x.mag_uT[j0].dot(up), -44.10, 1e-9);
  }
  EXPECT_EQ(held, 26u * 2001u);
  // continuity: no jumps at 1 kHz (the fastest move is below 6 rad/s)
  double max_w = 0.0, max_dacc = 0.0, max_dmag = 0.0, max_dw = 0.0;
  for (std::size_t j = 1; j < x.size(); ++j) {
    max_w = std::max(max_w, x.gyr_radps[j].norm());
    max_dacc = std::max(max_dacc, (x.acc_mps2[j] - x.acc_mps2[j - 1]).norm());
    max_dmag = std::max(max_dmag, (x.mag_uT[j] - x.mag_uT[j - 1]).norm());
    max_dw = std::max(max_dw, (x.gyr_radps[j] - x.gyr_radps[j - 1]).norm());
  }
  EXPECT_GT(max_w, 0.5);
  EXPECT_LT(max_w, 6.0);
  EXPECT_LE(max_dacc, kG * max_w * 1e-3 * 1.01);
  EXPECT_LE(max_dmag, B * max_w * 1e-3 * 1.01);
  EXPECT_LT(max_dw, 0.05);  // minimum-jerk: the rate starts and ends at 0, smoothly
}

TEST(BenchSignal, GyroIntegratesToTheNextPoseAndTheSignalsAgree) {
  BenchCalibrationConfig cfg;
  cfg.poses = 14;
  const BenchSignal s = BuildBenchSignal(cfg, 1000.0);
  const IdealImuSignal& x = s.ideal;
  for (std::size_t i = 0; i + 1 < s.poses.size(); ++i) {
    Eigen::Quaterniond q = s.poses[i].q_world_sensor;
    const auto j0 = static_cast<std::size_t>(std::llround(s.poses[i].t_end_s * 1000.0));
    const auto j1 = static_cast<std::size_t>(std::llround(s.poses[i + 1].t_begin_s * 1000.0));
    for (std::size_t j = j0; j < j1; ++j) {
      const Eigen::Vector3d w = 0.5 * (x.gyr_radps[j] + x.gyr_radps[j + 1]);
      q = (q * tracker::QuatFromRotationVector(w * 1e-3)).normalized();
      // the specific force and the field are those of the integrated orientation
      const Eigen::Quaterniond qi = q.inverse();
      ASSERT_LT((x.acc_mps2[j + 1] - -(qi * kBenchGravityNed)).norm(), 1e-4 * kG) << j;
      ASSERT_LT((x.mag_uT[j + 1] - qi * kBenchFieldNed_uT).norm(), 1e-4 * 52.0) << j;
    }
    EXPECT_LT(q.angularDistance(s.poses[i + 1].q_world_sensor), 1e-5) << i;
  }
}

TEST(BenchSignal, UpAndFieldDirectionsBothCoverTheSphere) {
  const std::vector<Eigen::Quaterniond> q = BenchOrientations(26);
  Eigen::Matrix3d su = Eigen::Matrix3d::Zero(), sm = Eigen::Matrix3d::Zero();
  for (const auto& qi : q) {
    const Eigen::Vector3d u = qi.inverse() * Eigen::Vector3d(0, 0, -1);
    const Eigen::Vector3d m = qi.inverse() * kBenchFieldNed_uT.normalized();
    su += u * u.transpose() / 26.0, sm += m * m.transpose() / 26.0;
  }
  // scatter ≈ I/3 for both: no direction missing
  const Eigen::Vector3d eu = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(su).eigenvalues();
  const Eigen::Vector3d em = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(sm).eigenvalues();
  EXPECT_GT(eu.minCoeff(), 0.30);
  EXPECT_GT(em.minCoeff(), 0.25);
  const BenchCalibrationResult r =
      RunBenchCalibration(BenchCalibrationConfig{}, ImuErrors{}, 1, 2, 25.0);
  EXPECT_LT(At(r.metrics, "coverage.up_covering_deg"), 32.0);
  EXPECT_LT(At(r.metrics, "coverage.field_covering_deg"), 40.0);
}

// ---------------------------------------------------------------------------------------------
// The session

TEST(BenchCalibration, MeasuresTheVeryUnitOfTheArm) {
  const ImuErrors e = PaperParts();
  const std::uint64_t seed = DeriveSeed(7, 101);
  const BenchCalibrationResult r = RunBenchCalibration(BenchCalibrationConfig{}, e, seed, 9, 25.0);
  const ErrorSensorModel arm(e, seed);
  for (auto [a, b] :
       {std::pair{&r.unit.acc, &arm.unit().acc}, std::pair{&r.unit.gyr, &arm.unit().gyr},
        std::pair{&r.unit.mag, &arm.unit().mag}}) {
    EXPECT_EQ(a->bias, b->bias);
    EXPECT_EQ(a->scale, b->scale);
    EXPECT_EQ(a->misalignment_rad, b->misalignment_rad);
  }
  // and the unit did draw tolerances (it is not the nominal part)
  EXPECT_GT(r.unit.acc.bias.norm(), 0.01);
  EXPECT_EQ(r.metrics["accel"]["status"], "converged");
  EXPECT_EQ(r.metrics["mag"]["status"], "converged");
  EXPECT_EQ(At(r.metrics, "accel.poses"), 26.0);
  EXPECT_EQ(At(r.metrics, "mag.poses"), 26.0);
  EXPECT_EQ(r.samples.size(), 77u * 25u + 1u);
}

TEST(BenchCalibration, RecoversTheInjectedAccelBiasAndScaleWithinTheNoise) {
  const ImuErrors e = PaperParts();
  for (std::uint64_t s = 1; s <= 10; ++s) {
    const BenchCalibrationResult r = RunBenchCalibration(
        BenchCalibrationConfig{}, e, DeriveSeed(s, 100), DeriveSeed(s, 500), 25.0);
    ASSERT_TRUE(r.accel.has_value()) << s;
    const Json& m = r.metrics;
    const double n = At(m, "accel.poses");
    EXPECT_EQ(n, 26.0) << s;  // every hold is found
    // σ of one pose average (g), from the spread left by the true calibration; a 9-parameter
    // magnitude fit over a sphere of n poses leaves σ·√(3/n) per bias axis and σ·√(5/n) per
    // scale entry (information Σu_x² = n/3, Σu_x⁴ = n/5); bounds at 5 of those σ
    const double sigma = At(m, "accel.floor_g");
    EXPECT_GT(sigma, 1e-5);
    EXPECT_LT(sigma, 2e-3);
    const Eigen::Vector3d b_true = r.unit.acc.bias / kG;
    const tracker::AccelCalibration truth =
        tracker::AccelCalibration::FromK(r.unit.acc.Matrix(), b_true);
    // compare in the fit's own (upper-triangular) form: K_fit = Ĉ_fit⁻¹ vs Ĉ_true⁻¹
    const Eigen::Matrix3d k_true = tracker::UpperTriangularCorrection(truth.C).inverse();
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(r.accel->b_g[a], b_true[a], 5.0 * sigma * std::sqrt(3.0 / n)) << s << " " << a;
      EXPECT_NEAR(r.accel->K(a, a), k_true(a, a), 5.0 * sigma * std::sqrt(5.0 / n) + 1e-4)
          << s << " " << a;
      // and that upper-triangular K is the injected 1 + scale up to the misalignment's 2nd order
      EXPECT_NEAR(k_true(a, a), 1.0 + r.unit.acc.scale[a], 2e-4);
    }
    EXPECT_LT(At(m, "accel.parameter_error.bias_g"), 5.0 * sigma * std::sqrt(9.0 / n));
    EXPECT_LT(At(m, "accel.corrected.std_g"), 0.05 * At(m, "accel.raw.std_g"));
  }
}

TEST(BenchCalibration, CorrectedAdxl345InducesLessThanAThirdOfADegreeOfTilt) {
  const ImuErrors e = PaperParts();
  double worst_fit = 0.0, worst_raw = 1e9;
  for (std::uint64_t s = 1; s <= 10; ++s) {
    const BenchCalibrationResult r = RunBenchCalibration(
        BenchCalibrationConfig{}, e, DeriveSeed(s, 100), DeriveSeed(s, 500), 25.0);
    const Json& m = r.metrics;
    const double fit = At(m, "accel.tilt_error.fit.max_deg");
    const double corrected = At(m, "accel.tilt_error.corrected.max_deg");
    const double rotation = At(m, "accel.axis_rotation_deg");
    worst_fit = std::max(worst_fit, fit);
    worst_raw = std::min(worst_raw, At(m, "accel.tilt_error.raw.max_deg"));
    EXPECT_LT(fit, 0.3) << s;
    // the rotation a magnitude fit cannot see comes on top, at most its own angle
    EXPECT_LE(corrected, fit + rotation + 1e-9) << s;
    EXPECT_LT(corrected, At(m, "accel.tilt_error.raw.max_deg")) << s;
    EXPECT_LT(rotation, 1.2) << s;  // ≈ √(t_yx² + t_zx² + t_zy²), each within ±0.573°
  }
  EXPECT_GT(worst_raw, 2.0);  // uncalibrated, every unit tilts by degrees
  EXPECT_LT(worst_fit, 0.3);
}

TEST(BenchCalibration, CorrectedHmc5883lInducesLessThanHalfADegreeOfHeading) {
  const ImuErrors e = PaperParts();
  for (std::uint64_t s = 1; s <= 10; ++s) {
    const BenchCalibrationResult r = RunBenchCalibration(
        BenchCalibrationConfig{}, e, DeriveSeed(s, 101), DeriveSeed(s, 501), 25.0);
    ASSERT_TRUE(r.mag.has_value()) << s;
    const Json& m = r.metrics;
    EXPECT_LT(At(m, "mag.heading_error.fit.max_deg"), 0.5) << s;
    EXPECT_LT(At(m, "mag.heading_error.corrected.max_deg"), At(m, "mag.heading_error.raw.max_deg"))
        << s;
    // the corrected field has the magnitude the bench measured on average, whatever the unit's
    // scale: heading does not need the field's strength
    EXPECT_NEAR(At(m, "mag.corrected.mean_uT"), At(m, "mag.field_norm_uT"), 0.01);
    EXPECT_NEAR(At(m, "mag.field_norm_uT"), 52.0, 52.0 * 0.06);
    EXPECT_LT(At(m, "mag.corrected.std_uT"), 0.1 * At(m, "mag.raw.std_uT"));
  }
}

TEST(BenchCalibration, RecoversTheGyroZeroRateOffset) {
  const ImuErrors e = PaperParts();
  // σ of one L3G4200D sample: white noise N through its 12.5 Hz filter run at 1 kHz,
  // σ² = N²·f·α/(2 − α)
  const double alpha = 1.0 - std::exp(-2.0 * 3.14159265358979 * 12.5 / 1000.0);
  const double sigma = e.gyr.noise_density[0] * std::sqrt(1000.0 * alpha / (2.0 - alpha));
  for (std::uint64_t s = 1; s <= 10; ++s) {
    const BenchCalibrationResult r = RunBenchCalibration(
        BenchCalibrationConfig{}, e, DeriveSeed(s, 100), DeriveSeed(s, 500), 25.0);
    ASSERT_TRUE(r.gyro_bias_radps.has_value());
    const Json& m = r.metrics;
    const double n = At(m, "gyro.samples");
    EXPECT_GT(n, 26 * 20);
    EXPECT_GT(r.unit.gyr.bias.norm(), 0.01);  // the drawn zero-rate level: degrees per second
    EXPECT_LT(At(m, "gyro.bias_error_radps"), 5.0 * sigma * std::sqrt(3.0 / n)) << s;
  }
}

TEST(BenchCalibration, AlignsTheMagnetometerToTheAccelerometer) {
  // the unseen rotations of the two magnitude fits differ by 0.3–1.2° per unit; the constant-dip
  // fit recovers their difference to a few hundredths of a degree
  constexpr double kErrorSigmas = 5.0;        // the error's norm, in σ of the weakest axis
  constexpr double kHeadingAfter_deg = 0.35;  // fit share (< 0.22°, above) + the residual rotation
  const ImuErrors e = PaperParts();
  for (std::uint64_t s = 1; s <= 10; ++s) {
    const BenchCalibrationResult r = RunBenchCalibration(
        BenchCalibrationConfig{}, e, DeriveSeed(s, 101), DeriveSeed(s, 501), 25.0);
    ASSERT_TRUE(r.R_A_M.has_value()) << s;
    const Json& m = r.metrics;
    EXPECT_EQ(m["mag_alignment"]["status"], "converged") << s;
    const double truth = At(m, "mag_alignment.true_mag_to_accel_deg");
    const double err = At(m, "mag_alignment.error_deg");
    EXPECT_GT(truth, 0.1) << s;  // the units do have a rotation to recover
    EXPECT_LT(err, kErrorSigmas * At(m, "mag_alignment.observability.weakest_sigma_deg")) << s;
    EXPECT_LT(err, 0.2 * truth) << s;
    EXPECT_NEAR(At(m, "mag_alignment.mag_to_accel_deg"), truth, err + 1e-9) << s;
    // the bench's poses determine every axis of it (docs/calibration.md: observability)
    EXPECT_GT(At(m, "mag_alignment.observability.ratio"), 0.5) << s;
    EXPECT_NEAR(At(m, "mag_alignment.cos_angle"), At(m, "mag_alignment.true_cos_angle"), 1e-3);
    EXPECT_LT(At(m, "mag_alignment.rms_residual"),
              0.5 * At(m, "mag_alignment.initial_rms_residual"));
    // what a tracker levelling with the accelerometer sees of the field's heading
    EXPECT_LT(At(m, "mag_alignment.heading_error_vs_accel.after.max_deg"), kHeadingAfter_deg) << s;
    EXPECT_LT(At(m, "mag_alignment.heading_error_vs_accel.after.max_deg"),
              At(m, "mag_alignment.heading_error_vs_accel.before.max_deg"))
        << s;
  }
}

TEST(BenchCalibration, CorrectsTheGyrosScaleAndMisalignmentAgainstTheAccelerometer) {
  // L3G4200D: ±2 % scale, ±0.5° cross-axis; the accelerometer's frame itself is 0.2–0.8° off
  // ‖T − T_true‖_F against the fit's own σ (√Σσ² of the 9 entries, from the residual scatter:
  // the integrated rate noise and the holds' gravity directions). That σ treats the moves as
  // independent, but each hold's direction enters the move before and after it: over these 10
  // units err/σ reaches 2.5 (noise-free, the error is 1.4e-6: no bias). Bound at 3.
  constexpr double kTErrorSigmas = 3.0;
  constexpr double kTError = 4e-3;  // and in absolute terms: σ is 1e-3 here
  constexpr double kRotationAfter_deg = 0.1;
  constexpr double kScaleAfter = 3e-3;
  const ImuErrors e = PaperParts();
  for (std::uint64_t s = 1; s <= 10; ++s) {
    BenchCalibrationConfig cfg;
    cfg.gyro = false;  // as the acceptance scenarios: the offset is for the fit only
    const BenchCalibrationResult r =
        RunBenchCalibration(cfg, e, DeriveSeed(s, 100), DeriveSeed(s, 500), 25.0);
    ASSERT_TRUE(r.gyro_T.has_value()) << s;
    EXPECT_FALSE(r.gyro_bias_radps.has_value());
    const Json& m = r.metrics;
    EXPECT_EQ(m["gyro_alignment"]["status"], "converged") << s;
    EXPECT_LT(At(m, "gyro_alignment.T_error_frobenius"),
              kTErrorSigmas * At(m, "gyro_alignment.T_sigma_frobenius"))
        << s;
    EXPECT_LT(At(m, "gyro_alignment.T_error_frobenius"), kTError) << s;
    std::printf(
        "seed %d: T error %.2e (σ %.2e; before %.2e), rotation %.3f -> %.3f deg, scale %.4f -> "
        "%.4f, "
        "moves %g (+%g clipped)\n",
        static_cast<int>(s), At(m, "gyro_alignment.T_error_frobenius"),
        At(m, "gyro_alignment.T_sigma_frobenius"), At(m, "gyro_alignment.before.frobenius"),
        At(m, "gyro_alignment.before.rotation_deg"), At(m, "gyro_alignment.after.rotation_deg"),
        At(m, "gyro_alignment.before.scale_max"), At(m, "gyro_alignment.after.scale_max"),
        At(m, "gyro_alignment.moves_used"), At(m, "gyro_alignment.moves_saturated"));
    EXPECT_LT(At(m, "gyro_alignment.after.frobenius"),
              0.3 * At(m, "gyro_alignment.before.frobenius"))
        << s;
    EXPECT_LT(At(m, "gyro_alignment.after.rotation_deg"), kRotationAfter_deg) << s;
    EXPECT_LT(At(m, "gyro_alignment.after.scale_max"), kScaleAfter) << s;
    EXPECT_GT(At(m, "gyro_alignment.before.scale_max"), kScaleAfter) << s;
    // the bench's fastest turns pass ±250 °/s: those moves are dropped, enough remain
    EXPECT_GE(At(m, "gyro_alignment.moves_used"), 15.0) << s;
    EXPECT_EQ(At(m, "gyro_alignment.moves_used") + At(m, "gyro_alignment.moves_saturated"), 25.0);
    EXPECT_GT(At(m, "gyro_alignment.rcond"), 0.05) << s;
    EXPECT_LT(At(m, "gyro_alignment.rms_residual_rad"),
              0.2 * At(m, "gyro_alignment.initial_rms_residual_rad"))
        << s;
    // gyro: false — T reaches the recording, the offset does not: ω = T·ω_m exactly
    std::vector<tracker::ImuSample> x(1);
    x[0].gyr_radps = Eigen::Vector3d(0.3, -0.2, 0.1);
    EXPECT_LT((ApplyBenchCalibration(r, x)[0].gyr_radps - *r.gyro_T * x[0].gyr_radps).norm(),
              1e-15);
  }
}

TEST(BenchCalibration, TheAlignmentsCanBeTurnedOff) {
  BenchCalibrationConfig off;
  off.align_mag = off.gyro_misalignment = false;
  const ImuErrors e = PaperParts();
  const BenchCalibrationResult a = RunBenchCalibration(off, e, 5, 6, 25.0);
  const BenchCalibrationResult b = RunBenchCalibration(BenchCalibrationConfig{}, e, 5, 6, 25.0);
  EXPECT_FALSE(a.R_A_M || a.gyro_T);
  EXPECT_FALSE(a.metrics.contains("mag_alignment") || a.metrics.contains("gyro_alignment"));
  ASSERT_TRUE(b.R_A_M && b.gyro_T && b.gyro_bias_radps);
  // the magnitude fits are the same either way; only the rotation and T come on top
  EXPECT_EQ(a.metrics["accel"], b.metrics["accel"]);
  EXPECT_EQ(a.metrics["mag"], b.metrics["mag"]);
  std::vector<tracker::ImuSample> x(1);
  x[0].acc_mps2 = Eigen::Vector3d(1, -2, 9);
  x[0].gyr_radps = Eigen::Vector3d(0.3, -0.2, 0.1);
  x[0].mag_uT = Eigen::Vector3d(20, 5, 40);
  const auto ya = ApplyBenchCalibration(a, x), yb = ApplyBenchCalibration(b, x);
  EXPECT_EQ(ya[0].acc_mps2, yb[0].acc_mps2);
  EXPECT_LT((yb[0].mag_uT - *b.R_A_M * ya[0].mag_uT).norm(), 1e-12);
  EXPECT_LT((yb[0].gyr_radps - *b.gyro_T * ya[0].gyr_radps).norm(), 1e-15);
  EXPECT_LT((ya[0].gyr_radps - (x[0].gyr_radps - *a.gyro_bias_radps)).norm(), 1e-15);
  // without the magnetometer there is nothing to align
  BenchCalibrationConfig no_mag;
  no_mag.mag = false;
  const BenchCalibrationResult c = RunBenchCalibration(no_mag, e, 5, 6, 25.0);
  EXPECT_FALSE(c.R_A_M.has_value());
  EXPECT_FALSE(c.metrics.contains("mag_alignment"));
  EXPECT_TRUE(c.gyro_T.has_value());
}

TEST(BenchCalibration, AnIdealImuCalibratesToTheIdentity) {
  const BenchCalibrationResult r =
      RunBenchCalibration(BenchCalibrationConfig{}, ImuErrors{}, 1, 2, 25.0);
  ASSERT_TRUE(r.accel && r.mag);
  EXPECT_LT((r.accel->C - Eigen::Matrix3d::Identity()).norm(), 1e-4);
  EXPECT_LT(r.accel->b_g.norm(), 1e-4);
  EXPECT_LT((r.mag->C - Eigen::Matrix3d::Identity()).norm(), 1e-4);
  EXPECT_LT(r.mag->b_g.norm(), 1e-4);
  EXPECT_NEAR(r.mag_norm_uT, kBenchFieldNed_uT.norm(), 1e-3);
  EXPECT_LT(At(r.metrics, "accel.tilt_error.corrected.max_deg"), 0.01);
  EXPECT_LT(At(r.metrics, "mag.heading_error.corrected.max_deg"), 0.01);
  EXPECT_LT(r.gyro_bias_radps->norm(), 1e-8);  // the decimator's leak from the moves only
  // the inter-sensor alignments find nothing to turn: identity to the integration at 25 Hz
  ASSERT_TRUE(r.R_A_M && r.gyro_T);
  EXPECT_LT(At(r.metrics, "mag_alignment.mag_to_accel_deg"), 1e-3);
  EXPECT_LT((*r.gyro_T - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-4);
  // and the correction leaves an ideal recording (practically) as it was
  std::vector<tracker::ImuSample> x(1);
  x[0].acc_mps2 = Eigen::Vector3d(1, -2, 9);
  x[0].mag_uT = Eigen::Vector3d(20, 5, 40);
  const auto y = ApplyBenchCalibration(r, x);
  EXPECT_LT((y[0].acc_mps2 - x[0].acc_mps2).norm(), 2e-3);
  EXPECT_LT((y[0].mag_uT - x[0].mag_uT).norm(), 1e-2);
  x[0].gyr_radps = Eigen::Vector3d(0.5, -1.0, 2.0);
  EXPECT_LT((ApplyBenchCalibration(r, x)[0].gyr_radps - x[0].gyr_radps).norm(), 5e-4);
}

TEST(BenchCalibration, AccelOrMagAloneAndBadConfigs) {
  BenchCalibrationConfig cfg;
  cfg.mag = false;
  const BenchCalibrationResult r = RunBenchCalibration(cfg, PaperParts(), 3, 4, 25.0);
  EXPECT_TRUE(r.accel.has_value());
  EXPECT_FALSE(r.mag.has_value());
  EXPECT_FALSE(r.metrics.contains("mag"));
  auto bad = [](auto edit) {
    BenchCalibrationConfig c;
    edit(c);
    EXPECT_THROW(c.Validate(), std::invalid_argument);
  };
  bad([](BenchCalibrationConfig& c) { c.accel = c.mag = c.gyro = false; });
  bad([](BenchCalibrationConfig& c) { c.poses = 8; });
  bad([](BenchCalibrationConfig& c) { c.hold_s = 0.5; });
  bad([](BenchCalibrationConfig& c) { c.move_s = 0.0; });
  bad([](BenchCalibrationConfig& c) { c.solver = "newton"; });
}

TEST(BenchCalibration, ApplyMagCalibrationMirrorsTheAccelerometerOne) {
  const tracker::AccelCalibration cal = tracker::AccelCalibration::FromK(
      Eigen::Vector3d(1.05, 0.97, 1.02).asDiagonal(), Eigen::Vector3d(0.01, -0.02, 0.03));
  std::vector<tracker::ImuSample> x(1);
  x[0].t_s = 0.5;
  x[0].acc_mps2 = Eigen::Vector3d(1, 2, 3);
  x[0].gyr_radps = Eigen::Vector3d(0.1, 0.2, 0.3);
  x[0].mag_uT = Eigen::Vector3d(30, -5, 40);
  const auto y = ApplyMagCalibration(cal, x, 50.0);
  EXPECT_EQ(y[0].acc_mps2, x[0].acc_mps2);
  EXPECT_EQ(y[0].gyr_radps, x[0].gyr_radps);
  EXPECT_EQ(y[0].t_s, x[0].t_s);
  EXPECT_LT((y[0].mag_uT - 50.0 * cal.C * (x[0].mag_uT / 50.0 - cal.b_g)).norm(), 1e-12);
}

// ---------------------------------------------------------------------------------------------
// In the scenario and the run

TEST(BenchCalibrationScenario, TrueOrAMappingOfKeys) {
  Scenario sc = LoadScenario(TempScenario("true", "    bench_calibration: true\n"));
  EXPECT_TRUE(sc.fore.bench_calibration.enabled);
  EXPECT_FALSE(sc.upper.bench_calibration.enabled);
  EXPECT_EQ(sc.fore.bench_calibration.poses, 26);
  sc = LoadScenario(TempScenario(
      "map",
      "    bench_calibration: {mag: false, poses: 30, hold_s: 3, move_s: 1.5, solver: acor, "
      "align_mag: false, gyro_misalignment: false}\n"));
  const BenchCalibrationConfig& b = sc.fore.bench_calibration;
  EXPECT_TRUE(b.enabled && b.accel && !b.mag);
  EXPECT_FALSE(b.align_mag || b.gyro_misalignment);
  EXPECT_TRUE(sc.upper.bench_calibration.align_mag && sc.upper.bench_calibration.gyro_misalignment);
  EXPECT_EQ(b.poses, 30);
  EXPECT_EQ(b.hold_s, 3.0);
  EXPECT_EQ(b.move_s, 1.5);
  EXPECT_EQ(b.solver, "acor");
  sc = LoadScenario(TempScenario("false", "    bench_calibration: false\n"));
  EXPECT_FALSE(sc.fore.bench_calibration.enabled);
}

TEST(BenchCalibrationScenario, ErrorsPointAtTheKey) {
  auto message = [](const std::string& name, const std::string& imu, const std::string& top = "") {
    try {
      LoadScenario(TempScenario(name, imu, top));
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string m = message("poses", "    bench_calibration: {poses: 5}\n");
  EXPECT_NE(m.find(".yaml:5:"), std::string::npos) << m;
  EXPECT_NE(m.find("imu.fore.bench_calibration.poses: must be in [12, 500]"), std::string::npos)
      << m;
  m = message("key", "    bench_calibration: {holds: 5}\n");
  EXPECT_NE(m.find("imu.fore.bench_calibration.holds: unknown key"), std::string::npos) << m;
  m = message("bool", "    bench_calibration: yes please\n");
  EXPECT_NE(m.find("imu.fore.bench_calibration: expected true or false"), std::string::npos) << m;
  // not twice on the same accelerometer: a calibration file, or the run's own fit
  const std::string cal =
      (std::filesystem::temp_directory_path() / "armsim_bench_identity_cal.json").string();
  std::ofstream(cal) << R"({"K": [[1,0,0],[0,1,0],[0,0,1]], "b_g": [0,0,0]})";
  m = message("file", "    calibration_file: " + cal + "\n    bench_calibration: true\n");
  EXPECT_NE(m.find("imu.fore.bench_calibration: corrects the accelerometer"), std::string::npos)
      << m;
  EXPECT_EQ(message("file_mag",
                    "    calibration_file: " + cal + "\n    bench_calibration: {accel: false}\n"),
            "no error");
  m = message("calibrate", "    bench_calibration: true\n",
              "calibration: {imu: fore}\ntracker: {calibrate: true}\n");
  EXPECT_NE(m.find("imu.fore.bench_calibration: corrects the accelerometer that tracker.calibrate"),
            std::string::npos)
      << m;
  m = message("solver", "    bench_calibration: {solver: newton}\n");
  EXPECT_NE(m.find("imu.fore.bench_calibration.solver: unknown solver 'newton'"), std::string::npos)
      << m;
}

RunResult ShortPartsRun(bool bench, std::uint64_t seed) {
  std::vector<std::string> set = {"motion.laps=1"};
  if (bench)
    set.insert(set.end(), {"imu.upper.bench_calibration=true", "imu.fore.bench_calibration=true"});
  return RunScenario(LoadScenario(testing::SourcePath("scenarios/paper_square_parts.yaml"), set),
                     seed);
}

TEST(BenchCalibrationRun, TheTrackerGetsTheCorrectedSamplesAndTheCsvTheMeasuredOnes) {
  const RunResult raw = ShortPartsRun(false, 3), cal = ShortPartsRun(true, 3);
  // imu_*.csv keep the measured samples: identical with and without the bench
  EXPECT_EQ(ImuCsv(raw.upper), ImuCsv(cal.upper));
  EXPECT_EQ(ImuCsv(raw.fore), ImuCsv(cal.fore));
  EXPECT_FALSE(raw.metrics.contains("bench_calibration"));
  ASSERT_TRUE(cal.metrics.contains("bench_calibration"));
  // the tracker's input changed: its output did
  ASSERT_EQ(raw.estimate.size(), cal.estimate.size());
  double diff = 0.0;
  for (std::size_t i = 0; i < raw.estimate.size(); ++i)
    diff = std::max(diff, (raw.estimate[i].pose.wrist_m - cal.estimate[i].pose.wrist_m).norm());
  EXPECT_GT(diff, 1e-3);
  // … to exactly the measured samples corrected by the same unit's bench session
  const Scenario& sc = cal.scenario;
  BenchCalibrationResult b[2];
  for (int u = 0; u < 2; ++u) {
    const ImuConfig& imu = u == 0 ? sc.upper : sc.fore;
    b[u] = RunBenchCalibration(imu.bench_calibration, imu.errors, DeriveSeed(3, 100 + u),
                               DeriveSeed(3, 500 + u), imu.rate_hz);
    EXPECT_EQ(cal.metrics["bench_calibration"][u == 0 ? "upper" : "fore"], b[u].metrics);
  }
  const auto est = tracker::TrackArm(ApplyBenchCalibration(b[0], cal.upper),
                                     ApplyBenchCalibration(b[1], cal.fore), sc.tracker.params);
  ASSERT_EQ(est.size(), cal.estimate.size());
  for (std::size_t i = 0; i < est.size(); ++i)
    ASSERT_LT((est[i].pose.wrist_m - cal.estimate[i].pose.wrist_m).norm(), 1e-12) << i;
  // every registered path is written, and known to expect:
  for (const std::string& p : BenchCalibrationMetricPaths()) {
    EXPECT_NE(FindMetric(cal.metrics, p), nullptr) << p;
    EXPECT_TRUE(IsKnownMetric(p)) << p;
  }
}

TEST(BenchCalibrationRun, TheBenchUnitIsTheCalibrationBlocksUnit) {
  // the run's own `calibration:` block reports the drawn unit on the arm: the bench's is the same
  const RunResult run = RunScenario(LoadScenario(
      testing::SourcePath("scenarios/paper_square_parts.yaml"),
      {"motion.laps=1", "imu.fore.bench_calibration=true", "calibration={imu: fore}"}));
  EXPECT_EQ(run.metrics["calibration"]["true"]["K"],
            run.metrics["bench_calibration"]["fore"]["accel"]["true"]["K"]);
  EXPECT_EQ(run.metrics["calibration"]["true"]["b_g"],
            run.metrics["bench_calibration"]["fore"]["accel"]["true"]["b_g"]);
}

}  // namespace
}  // namespace armsim::sim
