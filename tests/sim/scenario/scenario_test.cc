#include "sim/scenario/scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_util.h"

namespace armsim::sim {
namespace {
namespace fs = std::filesystem;

const char* kMinimal =
    "name: t\n"
    "motion:\n"
    "  kind: elbow_cycles\n";

class ScenarioFile : public ::testing::Test {
 protected:
  std::string Write(const std::string& text) {
    path_ = fs::temp_directory_path() / ("armsim_scn_" + std::to_string(::getpid()) + ".yaml");
    std::ofstream(path_) << text;
    return path_.string();
  }
  // the one-line message of a bad scenario
  std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
    try {
      LoadScenario(Write(text), overrides);
    } catch (const ScenarioError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      return msg;
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return "";
  }
  void TearDown() override { fs::remove(path_); }
  fs::path path_;
};

TEST(Scenarios, RepositoryScenariosLoad) {
  for (const auto& e : fs::directory_iterator(testing::SourcePath("scenarios"))) {
    if (e.path().extension() != ".yaml") continue;
    const Scenario sc = LoadScenario(e.path().string());
    EXPECT_FALSE(sc.expect.empty()) << e.path() << ": every shipped scenario checks something";
  }
}

TEST(Scenarios, PaperSquareValues) {
  const Scenario sc = LoadScenario(testing::SourcePath("scenarios/paper_square.yaml"));
  EXPECT_EQ(sc.name, "paper_square");
  EXPECT_EQ(sc.motion_kind, "wrist_path");
  const auto& w = std::get<WristPathMotionSpec>(sc.motion);
  EXPECT_DOUBLE_EQ(w.side_m, 0.25);
  EXPECT_EQ(w.laps, 2);
  EXPECT_DOUBLE_EQ(sc.upper.rate_hz, 25.0);
  EXPECT_EQ(std::get<tracker::EulerKfParams>(sc.tracker.params.fore).heading,
            tracker::HeadingMode::kTiltCompensated);
  EXPECT_TRUE(fs::exists(sc.model));
}

TEST_F(ScenarioFile, DefaultsAndOverrides) {
  const Scenario sc =
      LoadScenario(Write(kMinimal), {"tracker.variant=paper", "imu.fore.rate_hz=50", "seed=7"});
  EXPECT_EQ(sc.seed, 7u);
  // digits are read exactly up to 2^64 − 1; a seed is never rounded to another one
  EXPECT_EQ(LoadScenario(Write(kMinimal), {"seed=9007199254740993"}).seed, 9007199254740993u);
  EXPECT_EQ(LoadScenario(Write(kMinimal), {"seed=18446744073709551615"}).seed,
            18446744073709551615u);
  EXPECT_EQ(LoadScenario(Write(kMinimal), {"seed=1e3"}).seed, 1000u);
  for (const char* bad : {"seed=18446744073709551616", "seed=-1", "seed=2.5", "seed=1e17"})
    EXPECT_THROW(LoadScenario(Write(kMinimal), {bad}), ScenarioError) << bad;
  EXPECT_DOUBLE_EQ(sc.fore.rate_hz, 50.0);
  EXPECT_DOUBLE_EQ(sc.upper.rate_hz, 25.0);
  EXPECT_EQ(std::get<tracker::EulerKfParams>(sc.tracker.params.upper).heading,
            tracker::HeadingMode::kPaper);
  EXPECT_EQ(std::get<ElbowCyclesMotionSpec>(sc.motion).count, 4);
}

// A library ParamError lands at the scenario's own key, in the file's unit: the field travels
// typed (tracker/param_error.h), radians become the key's degrees, nested fields their leaf.
TEST_F(ScenarioFile, ParamErrorsNameTheKeyInItsUnit) {
  const std::string file = Write(kMinimal);
  struct Case {
    const char* set;
    const char* message;
  };
  for (const Case& c : {
           Case{"tracker.gimbal_guard_deg=120",
                "--set tracker.gimbal_guard_deg: must be in (0, 90°) (got 120°)"},
           Case{"tracker.tilt_noise_rad=-1", "--set tracker.tilt_noise_rad: must be > 0 (got -1)"},
           Case{"tracker.quat.mag_dip_tol_deg=100",
                "--set tracker.quat.mag_dip_tol_deg: must be < 90° (got 100°)"},
           Case{"tracker.constraints.carrying_tol_deg=-1",
                "--set tracker.constraints.carrying_tol_deg: must be >= 0 (got -1°)"},
           Case{"tracker.quat.mag_norm_tol=2",
                "--set tracker.quat.mag_norm_tol: must be in (0, 1) (got 2)"},
           Case{"tracker.quat.mag_delay_s=0.5",
                "--set tracker.quat.mag_delay_s: must be in [-0.1, 0.1] s (got 0.5)"},
       }) {
    SCOPED_TRACE(c.set);
    try {
      LoadScenario(file, {c.set});
      ADD_FAILURE() << "no error";
    } catch (const ScenarioError& e) {
      EXPECT_EQ(std::string(e.what()), c.message);
    }
  }
}

TEST_F(ScenarioFile, ArmsimVariantDefaultsAndOverrides) {
  const Scenario sc = LoadScenario(Write(std::string(kMinimal) + "tracker: {variant: armsim}\n"));
  const tracker::ArmTrackerParams& p = sc.tracker.params;
  ASSERT_TRUE(p.UsesQuatFilters());
  EXPECT_EQ(p.constraint, tracker::ConstraintMode::kProject);
  EXPECT_DOUBLE_EQ(p.warm_start_s, 0.0);
  EXPECT_DOUBLE_EQ(p.smoothing_s, 0.15);
  EXPECT_DOUBLE_EQ(std::get<tracker::QuatFilterParams>(p.upper).acc_lp_tau_s, 0.1);
  EXPECT_DOUBLE_EQ(std::get<tracker::QuatFilterParams>(p.fore).acc_lp_tau_s, 0.1);
  EXPECT_DOUBLE_EQ(std::get<tracker::QuatFilterParams>(p.fore).mag_ref_settle_s, 3.0);

  const Scenario off =
      LoadScenario(Write(std::string(kMinimal) + "tracker: {variant: armsim}\n"),
                   {"tracker.warm_start_s=5", "tracker.smoothing_s=0.2",
                    "tracker.quat.mag_ref_settle_s=1", "tracker.quat.acc_lp_tau_s=1"});
  EXPECT_DOUBLE_EQ(off.tracker.params.warm_start_s, 5.0);
  EXPECT_DOUBLE_EQ(off.tracker.params.smoothing_s, 0.2);
  EXPECT_DOUBLE_EQ(std::get<tracker::QuatFilterParams>(off.tracker.params.upper).mag_ref_settle_s,
                   1.0);
  EXPECT_DOUBLE_EQ(std::get<tracker::QuatFilterParams>(off.tracker.params.fore).acc_lp_tau_s, 1.0);
  // the harness's signals are instantaneous rates, and its magnetometers have no lag
  EXPECT_EQ(std::get<tracker::QuatFilterParams>(p.upper).gyro_samples,
            tracker::GyroSamples::kInstantaneous);
  EXPECT_FALSE(std::get<tracker::QuatFilterParams>(p.upper).estimate_mag_delay);
  const Scenario timing = LoadScenario(
      Write(std::string(kMinimal) + "tracker: {variant: armsim}\n"),
      {"tracker.quat.gyro_samples=interval_mean", "tracker.quat.estimate_mag_delay=true"});
  for (const auto* seg : {&timing.tracker.params.upper, &timing.tracker.params.fore}) {
    EXPECT_EQ(std::get<tracker::QuatFilterParams>(*seg).gyro_samples,
              tracker::GyroSamples::kIntervalMean);
    EXPECT_TRUE(std::get<tracker::QuatFilterParams>(*seg).estimate_mag_delay);
  }
  EXPECT_NE(ErrorOf(std::string(kMinimal) +
                    "tracker: {variant: armsim, quat: {gyro_samples: trapezoidal}}\n")
                .find("tracker.quat.gyro_samples: unknown gyro_samples 'trapezoidal' (known: "
                      "instantaneous, interval_mean)"),
            std::string::npos);

  EXPECT_NE(ErrorOf(std::string(kMinimal) + "tracker: {variant: armsim, smoothing_s: -1}\n")
                .find("tracker.smoothing_s: must be in [0, 10] s (got -1)"),
            std::string::npos)
      << ErrorOf(std::string(kMinimal) + "tracker: {variant: armsim, smoothing_s: -1}\n");
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "tracker: {variant: paper, warm_start_s: 5}\n")
                .find("tracker.warm_start_s: needs filter quat"),
            std::string::npos)
      << ErrorOf(std::string(kMinimal) + "tracker: {variant: paper, warm_start_s: 5}\n");
}

TEST_F(ScenarioFile, UnknownKeyNamesFileLineColumnAndKey) {
  const std::string msg = ErrorOf(std::string(kMinimal) + "  sid_m: 3\n");
  EXPECT_NE(msg.find(path_.string() + ":4:3: motion.sid_m: unknown key"), std::string::npos) << msg;
}

TEST_F(ScenarioFile, WrongTypesAndRanges) {
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "  period_s: fast\n")
                .find(":4:13: motion.period_s: expected a number, got 'fast'"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf(std::string(kMinimal) + "  period_s: .nan\n").find("motion.period_s: must be finite"),
      std::string::npos);
  EXPECT_NE(
      ErrorOf(std::string(kMinimal) + "  count: 0\n").find("motion.count: must be in [1, 100000]"),
      std::string::npos);
  EXPECT_NE(
      ErrorOf(std::string(kMinimal) + "  count: 1.5\n").find("motion.count: expected an integer"),
      std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "imu: {fore: {rate_hz: 30}}\n")
                .find("imu.fore.rate_hz: must divide"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "tracker: {tilt_noise_rad: -1}\n")
                .find("tracker.tilt_noise_rad: must be > 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "tracker: {variant: magic}\n")
                .find("tracker.variant: unknown variant 'magic'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "imu: {upper: {accel: adxl999}}\n")
                .find("imu.upper.accel: unknown preset 'adxl999' (known: ideal, "),
            std::string::npos);
}

TEST_F(ScenarioFile, SensorErrorValues) {
  const std::string base = std::string(kMinimal) + "imu:\n  fore:\n";
  EXPECT_NE(ErrorOf(base + "    gyro: adxl345\n")
                .find("imu.fore.gyro: preset 'adxl345' is a accelerometer, not a gyroscope"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    accel: {noise_density: -0.01}\n")
                .find("imu.fore.accel.noise_density: must be finite and ≥ 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    gyro: {bias_correlation_time_s: 0}\n")
                .find("imu.fore.gyro.bias_correlation_time_s: must be > 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    accel: {misalignment_deg: [90, 0, 0, 0, 0, 0]}\n")
                .find("imu.fore.accel.misalignment_deg: must be within ±90°"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    accel: {misalignment_deg: [1, 2]}\n").find("expected 6 angles"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    mag: {soft_iron: [[1, 0], [0, 1]]}\n")
                .find("imu.fore.mag.soft_iron: expected 3 rows"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    accel: {hard_iron: [1, 2, 3]}\n")
                .find("imu.fore.accel.hard_iron: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    timing: {drop_probability: 1.5}\n")
                .find("imu.fore.timing.drop_probability: must be in [0, 1)"),
            std::string::npos);
  const Scenario sc = LoadScenario(
      Write(base + "    accel: {preset: adxl345, bias: [0.1, 0, 0]}\n    gyro: l3g4200d\n"));
  EXPECT_EQ(sc.fore.accel_preset, "adxl345*");
  EXPECT_EQ(sc.fore.gyro_preset, "l3g4200d");
  EXPECT_DOUBLE_EQ(sc.fore.errors.acc.bias.x(), 0.1);
  EXPECT_NEAR(sc.fore.errors.acc.resolution, 0.038246, 1e-12);  // from the preset file
  EXPECT_TRUE(sc.upper.IsIdeal());
  EXPECT_FALSE(sc.fore.IsIdeal());
}

TEST_F(ScenarioFile, StructuralErrors) {
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "  count: 2\n  count: 3\n")
                .find(":5:3: motion.count: duplicate key"),
            std::string::npos);
  EXPECT_NE(ErrorOf("").find("empty"), std::string::npos);
  EXPECT_NE(ErrorOf("name: [unclosed\n").find("YAML syntax error"), std::string::npos);
  // a bad escape whose character is a control character (fuzz_scenario): still one line
  const std::string escape = ErrorOf("name: \"a\\\x01\"\n");
  EXPECT_NE(escape.find("YAML syntax error"), std::string::npos) << escape;
  EXPECT_NE(escape.find("\\x01"), std::string::npos) << escape;
  EXPECT_NE(ErrorOf("- 1\n- 2\n").find("(top level)"), std::string::npos);
  EXPECT_NE(ErrorOf("name: x\n").find("motion: required"), std::string::npos);
  EXPECT_NE(
      ErrorOf("motion: {kind: teleport}\n").find("motion.kind: unknown motion kind 'teleport'"),
      std::string::npos);
  // a name longer than the system allows (ENAMETOOLONG, fuzz_scenario) is not found either
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "model: " + std::string(5000, 'm') + ".xml\n")
                .find("model: model file not found"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf(std::string(kMinimal) + "model: nowhere.xml\n").find("model: model file not found"),
      std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "  posture_deg: {wrist_flexion: 3}\n")
                .find("motion.posture_deg.wrist_flexion: unknown joint"),
            std::string::npos);
}

TEST_F(ScenarioFile, ExpectationsAreChecked) {
  const std::string base = std::string(kMinimal) + "expect:\n";
  EXPECT_NE(ErrorOf(base + "  - {metric: position.wrist.rmse_3d, max: 1}\n")
                .find("expect[0].metric: unknown metric"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "  - {metric: position.wrist.rmse_3d_cm}\n").find("needs min or max"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "  - {metric: position.wrist.rmse_3d_cm, mx: 1}\n")
                .find("expect[0].mx: unknown key"),
            std::string::npos);
  const Scenario sc =
      LoadScenario(Write(base + "  - {metric: position.wrist.rmse_3d_cm, max: 1}\n"));
  ASSERT_EQ(sc.expect.size(), 1u);
  EXPECT_EQ(*sc.expect[0].max, 1.0);
  EXPECT_NE(sc.expect[0].where.find(":5:5"), std::string::npos) << sc.expect[0].where;
}

TEST_F(ScenarioFile, OverrideErrorsPointAtTheOverride) {
  EXPECT_NE(ErrorOf(kMinimal, {"motion.count=zero"}).find("--set motion.count: expected a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kMinimal, {"motion.colour=red"}).find("--set motion.colour: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kMinimal, {"novalue"}).find("--set novalue: expected key.path=value"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kMinimal, {"name.x=1"}).find("'name' is not a mapping"), std::string::npos);
}

TEST_F(ScenarioFile, OverridesReachListItems) {
  const std::string kf =
      "name: kf\nmotion:\n  kind: keyframes\n  keyframes:\n"
      "    - {joints_deg: {elbow_flexion: 10}, hold_s: 1}\n"
      "    - {joints_deg: {elbow_flexion: 80}, move_s: 2, hold_s: 1}\n";
  const Scenario sc = LoadScenario(Write(kf), {"motion.keyframes[1].hold_s=4"});
  const auto& frames = std::get<KeyframesMotionSpec>(sc.motion).keyframes;
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].hold_s, 1.0);
  EXPECT_EQ(frames[1].hold_s, 4.0);
  EXPECT_EQ(frames[1].move_s, 2.0);
  // a whole item replaced
  const Scenario whole =
      LoadScenario(Write(kf), {"motion.keyframes[0]={joints_deg: {elbow_flexion: 30}}"});
  EXPECT_EQ(std::get<KeyframesMotionSpec>(whole.motion).keyframes[0].hold_s, 0.0);
  // an error in an overridden item points at the override
  EXPECT_NE(ErrorOf(kf, {"motion.keyframes[1].hold_s=-1"}).find("--set motion.keyframes[1].hold_s"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kf, {"motion.keyframes[2].hold_s=1"}).find("'keyframes' has 2 items (0 … 1)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kf, {"motion.keyframes[x].hold_s=1"}).find("a list item is written key[N]"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kf, {"motion.kind[0]=1"}).find("'kind' is not a list"), std::string::npos);
}

TEST_F(ScenarioFile, HintsForCommonSlips) {
  EXPECT_NE(ErrorOf(kMinimal, {"tracker.constraints=none"})
                .find("--set tracker.constraints: expected a mapping of keys, got 'none': did you "
                      "mean tracker.constraints.mode: none?"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: s\nbase: ../x.yaml\naxes: []\n")
                .find("a sweep file (it has base: and axes:), not a scenario: run it with armsim "
                      "sweep"),
            std::string::npos);
}

TEST(Scenarios, MissingFile) {
  try {
    LoadScenario("/nonexistent/scenario.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scenario.yaml: cannot open"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace armsim::sim
