#include "sim/calibration/calibration_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "sim/metrics/metric_catalogue.h"
#include "sim/run/run.h"
#include "test_util.h"
#include "tracker/param_error.h"

namespace armsim::sim {
namespace {

const std::string kScenario = "scenarios/paper_calibration.yaml";

double At(const Json& m, const std::string& path) {
  const Json* v = FindMetric(m, path);
  EXPECT_NE(v, nullptr) << path;
  return v == nullptr ? 0.0 : v->get<double>();
}

// One run shared by the tests (≈ 80 s of recording)
const RunResult& LmRun() {
  static const RunResult run = RunScenario(LoadScenario(testing::SourcePath(kScenario)));
  return run;
}

TEST(CalibrationRun, PaperCalibrationFindsEveryPoseAndPassesItsExpectations) {
  const RunResult& run = LmRun();
  const Json& m = run.metrics;
  EXPECT_EQ(m["calibration"]["solver"], "lm");
  EXPECT_EQ(m["calibration"]["status"], "converged");
  EXPECT_EQ(At(m, "calibration.poses"), 26.0);  // one interval per keyframe
  EXPECT_TRUE(m["expect"]["passed"].get<bool>()) << m["expect"].dump();
}

TEST(CalibrationRun, LmHeldOutIsNearTheFloorAndCorrectsTheRawSpread) {
  const Json& m = LmRun().metrics;
  const double floor = At(m, "calibration.floor_g");
  EXPECT_GT(floor, 0.0);
  EXPECT_LE(At(m, "calibration.heldout.std_g"), 1.2 * floor);
  EXPECT_LT(At(m, "calibration.corrected.std_g"), At(m, "calibration.raw.std_g"));
  EXPECT_LT(At(m, "calibration.corrected.std_g"), 0.01);
  EXPECT_NEAR(At(m, "calibration.corrected.mean_g"), 1.0, 0.005);
  // the preset reproduces the paper's raw Table 1 over a sphere of poses
  EXPECT_NEAR(At(m, "calibration.raw.mean_g"), 1.056, 0.02);
  EXPECT_NEAR(At(m, "calibration.raw.std_g"), 0.094, 0.02);
  EXPECT_EQ(At(m, "calibration.heldout.failed_folds"), 0.0);
}

TEST(CalibrationRun, EveryRegisteredPathIsWrittenAndKnown) {
  const Json& m = LmRun().metrics;
  for (const std::string& p : CalibrationMetricPaths()) {
    EXPECT_NE(FindMetric(m, p), nullptr) << p;
    EXPECT_TRUE(IsKnownMetric(p)) << p;
  }
  for (const char* p :
       {"calibration.raw.mean_g", "calibration.raw.std_g", "calibration.corrected.mean_g",
        "calibration.corrected.std_g", "calibration.heldout.std_g", "calibration.floor_g",
        "calibration.parameter_error.ctc_frobenius", "calibration.parameter_error.bias_g",
        "calibration.iterations", "calibration.evaluations", "calibration.time_s",
        "calibration.poses"})
    EXPECT_TRUE(IsKnownMetric(p)) << p;
  EXPECT_TRUE(m["calibration"]["status"].is_string());
  EXPECT_TRUE(m["calibration"]["solver"].is_string());
}

TEST(CalibrationRun, TrueParametersGiveTheFloorAndTheFitIsClose) {
  const Json& m = LmRun().metrics;
  EXPECT_LT(At(m, "calibration.parameter_error.ctc_frobenius"), 0.02);
  EXPECT_LT(At(m, "calibration.parameter_error.bias_g"), 0.01);
}

TEST(CalibrationRun, IdealSensorNeedsNoCorrection) {
  // the same poses, ideal accelerometer: raw magnitudes are 1 g up to filtering
  const Scenario sc =
      LoadScenario(testing::SourcePath(kScenario), {"imu.fore.accel=ideal", "expect=[]"});
  const Json m = RunCalibration(sc.calibration, RunScenario(sc).fore, TriadErrors{}, 1);
  EXPECT_EQ(m["poses"].get<int>(), 26);
  EXPECT_LT(m["raw"]["std_g"].get<double>(), 1e-3);
  EXPECT_LT(m["floor_g"].get<double>(), 1e-3);
}

TEST(CalibrationRun, TooFewPosesIsIllConditionedNotANumber) {
  CalibrationConfig cfg;
  std::vector<tracker::ImuSample> still(200);
  for (std::size_t i = 0; i < still.size(); ++i) {
    still[i].t_s = 0.04 * static_cast<double>(i);
    still[i].acc_mps2 = Eigen::Vector3d(0, 0, 9.80665);
  }
  const Json m = RunCalibration(cfg, still, TriadErrors{}, 1);
  EXPECT_EQ(m["poses"].get<int>(), 1);
  EXPECT_EQ(m["status"], "ill_conditioned");
  EXPECT_EQ(FindMetric(m, "corrected.std_g"), nullptr);
  EXPECT_EQ(FindMetric(m, "heldout.std_g"), nullptr);
}

void ExpectError(const std::vector<std::string>& overrides, const std::string& needle) {
  try {
    LoadScenario(testing::SourcePath(kScenario), overrides);
    ADD_FAILURE() << "no error for " << overrides.front();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(CalibrationRun, IntervalsAreListedOnePerPose) {
  const Json& c = LmRun().metrics["calibration"];
  ASSERT_TRUE(c["intervals"].is_array());
  ASSERT_EQ(c["intervals"].size(), c["poses"].get<std::size_t>());
  double last_end = -1.0;
  for (const Json& iv : c["intervals"]) {
    EXPECT_LT(last_end, iv["t_begin_s"].get<double>());  // in time order, not overlapping
    EXPECT_LE(iv["t_begin_s"].get<double>(), iv["t_end_s"].get<double>());
    EXPECT_GT(iv["samples"].get<int>(), 0);
    last_end = iv["t_end_s"].get<double>();
  }
  EXPECT_FALSE(c.contains("uncertainty"));  // a scenario does not bootstrap
}

TEST(CalibrationRun, BootstrapSigmaFollowsTheNoise) {
  // the same poses with twice the noise on the measured stream: the bootstrap σ of the bias
  // (and of Ĉ) about doubles; noise-free, it is rounding-sized. (The pose averages' own noise
  // is what the resampling sees: σ ∝ noise for a fixed pose set.)
  // expected 1.94 (the recording's own ≈ 0.015 m/s² adds in quadrature); a σ estimated from 26
  // poses scatters by ≈ 1/√(2·26) = 14 %, the ratio of two by ≈ 20 %: the bounds are ±2 of that
  constexpr double kRatioLo = 1.5, kRatioHi = 2.7;
  const Scenario sc = LoadScenario(testing::SourcePath(kScenario));
  const std::vector<tracker::ImuSample>& measured = LmRun().fore;
  CalibrationConfig cfg = sc.calibration;
  cfg.bootstrap = 200;
  const auto sigma_b = [&](double extra_noise_mps2, unsigned seed) {
    std::vector<tracker::ImuSample> s = measured;
    std::mt19937 rng(seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    for (auto& x : s)
      x.acc_mps2 += extra_noise_mps2 * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    CalibrationConfig c = cfg;  // the detector told the noise, as a user would
    c.detector.acc_noise_mps2 = std::hypot(cfg.detector.acc_noise_mps2, extra_noise_mps2);
    const Json m = RunCalibration(c, s, TriadErrors{}, 1);
    EXPECT_EQ(m["poses"], 26);
    EXPECT_EQ(m["uncertainty"]["failed"], 0);
    EXPECT_EQ(m["uncertainty"]["resamples"], 200);
    double sum = 0.0;
    for (int i = 0; i < 3; ++i) sum += m["uncertainty"]["b_g_sd"][i].get<double>();
    return sum;
  };
  // noise well above the recording's own (≈ 0.015 m/s² per sample) dominates it
  const double s1 = sigma_b(0.05, 3), s2 = sigma_b(0.10, 4);
  EXPECT_GT(s1, 0.0);
  EXPECT_GE(s2 / s1, kRatioLo);
  EXPECT_LE(s2 / s1, kRatioHi);
  CalibrationConfig bad = cfg;
  bad.bootstrap = -1;
  EXPECT_THROW(bad.Validate(), tracker::ParamError);
}

TEST(CalibrationRun, BadKeysNameTheKey) {
  ExpectError({"calibration.solver=newton"}, "calibration.solver");
  ExpectError({"calibration.objective=cubic"}, "calibration.objective");
  ExpectError({"calibration.objective=abs"}, "calibration.objective");  // lm: squared only
  ExpectError({"calibration.parameterisation=full9"}, "calibration.parameterisation");
  ExpectError({"calibration.imu=hand"}, "calibration.imu");
  ExpectError({"calibration.folds=1"}, "calibration.folds");
  ExpectError({"calibration.window_s=0"}, "calibration.window_s");
  ExpectError({"calibration.threshold_factor=-1"}, "calibration.threshold_factor");
  ExpectError({"calibration.min_interval_s=-1"}, "calibration.min_interval_s");
  ExpectError({"calibration.acc_noise_mps2=0"}, "calibration.acc_noise_mps2");
  ExpectError({"calibration.solvr=lm"}, "calibration.solvr");
}

TEST(CalibrationRun, BadKeyInAFileGivesFileLineColumn) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "armsim_calibration_badkey.yaml").string();
  {
    std::ofstream out(path);
    out << "motion:\n  kind: keyframes\n  keyframes:\n    - {joints_deg: {elbow_flexion: 10}}\n"
           "calibration:\n  solver: lm\n  fold: 5\n";
  }
  try {
    LoadScenario(path);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":7:3: calibration.fold: unknown key");
  }
  std::filesystem::remove(path);
}

TEST(CalibrationRun, ApplyAccelCalibrationCorrectsOnlyTheAccelerometer) {
  const Eigen::Matrix3d K =
      (Eigen::Matrix3d() << 1.05, 0.02, 0, -0.01, 0.97, 0.03, 0, 0, 1.02).finished();
  const Eigen::Vector3d b(0.02, -0.05, 0.1);  // g
  const auto cal = tracker::AccelCalibration::FromK(K, b);
  tracker::ImuSample s;
  s.t_s = 1.5;
  s.gyr_radps = Eigen::Vector3d(0.1, 0.2, 0.3);
  s.mag_uT = Eigen::Vector3d(20, 0, 40);
  const Eigen::Vector3d a_true(1.0, -4.0, 8.5);  // m/s²
  s.acc_mps2 = 9.80665 * (K * (a_true / 9.80665) + b);
  const auto out = ApplyAccelCalibration(cal, {s});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].acc_mps2.isApprox(a_true, 1e-12));
  EXPECT_EQ(out[0].t_s, s.t_s);
  EXPECT_EQ(out[0].gyr_radps, s.gyr_radps);
  EXPECT_EQ(out[0].mag_uT, s.mag_uT);
}

TEST(CalibrationRun, TrackerCalibrateCorrectsTheForearmBeforeTracking) {
  const RunResult& raw = LmRun();
  const Scenario sc = LoadScenario(testing::SourcePath(kScenario), {"tracker.calibrate=true"});
  EXPECT_TRUE(sc.tracker.calibrate);
  const RunResult cal = RunScenario(sc);
  EXPECT_TRUE(cal.metrics["calibration"]["applied"].get<bool>());
  EXPECT_FALSE(raw.metrics["calibration"].contains("applied"));
  // the recorded stream is the measured one; only the tracker's input is corrected
  ASSERT_EQ(cal.fore.size(), raw.fore.size());
  for (std::size_t i = 0; i < raw.fore.size(); i += 97)
    EXPECT_EQ(cal.fore[i].acc_mps2, raw.fore[i].acc_mps2);
  // measured on this scenario (seed 1): raw 13.95°, calibrated 3.25°, ideal accelerometer 0.50°.
  // The rest is the rotation a magnitude-only fit cannot see (5.5° here, docs/calibration.md).
  const double raw_deg = At(raw.metrics, "orientation.fore.rmse_deg");
  const double cal_deg = At(cal.metrics, "orientation.fore.rmse_deg");
  EXPECT_GT(raw_deg, 10.0);
  EXPECT_LT(cal_deg, 4.0);
  EXPECT_LT(At(cal.metrics, "position.wrist.rmse_3d_cm"),
            0.5 * At(raw.metrics, "position.wrist.rmse_3d_cm"));
  // the upper arm is untouched
  EXPECT_EQ(At(cal.metrics, "orientation.upper.rmse_deg"),
            At(raw.metrics, "orientation.upper.rmse_deg"));
}

TEST(CalibrationRun, TrackerCalibrateWithoutAFitTracksUncorrected) {
  // one pose only: ill_conditioned, nothing to apply
  const Scenario sc =
      LoadScenario(testing::SourcePath(kScenario),
                   {"tracker.calibrate=true", "expect=[]",
                    "motion.keyframes=[{joints_deg: {elbow_flexion: 10}, hold_s: 5}]"});
  const RunResult run = RunScenario(sc);
  EXPECT_EQ(run.metrics["calibration"]["status"], "ill_conditioned");
  EXPECT_FALSE(run.metrics["calibration"]["applied"].get<bool>());
}

TEST(CalibrationRun, TrackerCalibrateNeedsACalibrationBlock) {
  try {
    LoadScenario(testing::SourcePath("scenarios/paper_square.yaml"), {"tracker.calibrate=true"});
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("tracker.calibrate"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("calibration"), std::string::npos) << e.what();
  }
  ExpectError({"tracker.calibrate=yes"}, "tracker.calibrate");
}

}  // namespace
}  // namespace armsim::sim
