// The calibration posture prelude (motion.calibration_posture) and the random mounting
// (imu.*.mounting_random_deg): the motion, the scenario keys, and a whole run whose posture the
// tracker's EstimateMounting reads back.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "sim/motion/motion_builder.h"
#include "sim/run/run.h"
#include "sim/scenario/scenario.h"
#include "test_util.h"
#include "tracker/mounting_alignment.h"
#include "tracker/rotation.h"

namespace armsim::sim {
namespace {
namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRad = kPi / 180.0;

struct State {
  Eigen::VectorXd q, qd, qdd;
};
State At(const Motion& m, double t) {
  State s{Eigen::VectorXd(m.dof()), Eigen::VectorXd(m.dof()), Eigen::VectorXd(m.dof())};
  m.Evaluate(t, s.q.data(), s.qd.data(), s.qdd.data());
  return s;
}

KeyframesMotionSpec SomeKeyframes() {
  KeyframesMotionSpec k;
  k.keyframes.push_back({{{"shoulder_flexion", 40.0},
                          {"elbow_flexion", 70.0},
                          {"forearm_pronation", 30.0},
                          {"shoulder_abduction", 10.0}},
                         1.0,
                         0.5});
  k.keyframes.push_back({{{"elbow_flexion", 120.0}}, 1.2, 0.3});
  return k;
}

TEST(CalibrationPosture, DurationPosesAndTheShiftedMotion) {
  ModelPtr m = testing::ArmModelForTest();
  const CalibrationPostureSpec posture{true};
  EXPECT_DOUBLE_EQ(posture.duration_s(), 7.0);  // 2 + 1.5 + 2 + 1.5
  EXPECT_DOUBLE_EQ(CalibrationPostureSpec{}.duration_s(), 0.0);
  const auto inner = BuildMotion(m.get(), SomeKeyframes());
  const auto motion = BuildMotion(m.get(), SomeKeyframes(), posture);
  EXPECT_DOUBLE_EQ(motion->duration_s(), inner->duration_s() + 7.0);
  // the two poses are held exactly, at rest
  for (double t = 0.0; t <= 2.0; t += 0.05) {
    const State s = At(*motion, t);
    EXPECT_EQ(s.q, HangingPose()) << t;
    EXPECT_TRUE(s.qd.isZero(0.0) && s.qdd.isZero(0.0)) << t;
  }
  for (double t = 3.5; t <= 5.5; t += 0.05) {
    const State s = At(*motion, t);
    EXPECT_EQ(s.q, ReferencePose()) << t;
    EXPECT_TRUE(s.qd.isZero(0.0) && s.qdd.isZero(0.0)) << t;
  }
  EXPECT_DOUBLE_EQ(ReferencePose()[kShoulderFlexion], 90.0 * kRad);
  EXPECT_DOUBLE_EQ(ReferencePose().norm(), 90.0 * kRad);  // every other joint 0
  // after the prelude: the motion itself, 7 s later (up to the rounding of t + 7 − 7)
  for (double t = 0.0; t <= inner->duration_s() + 0.5; t += 0.037) {
    const State a = At(*inner, t), b = At(*motion, t + 7.0);
    EXPECT_LT((a.q - b.q).cwiseAbs().maxCoeff(), 1e-12) << t;
    EXPECT_LT((a.qd - b.qd).cwiseAbs().maxCoeff(), 1e-12) << t;
    EXPECT_LT((a.qdd - b.qdd).cwiseAbs().maxCoeff(), 1e-11) << t;
  }
  // before the start: the hanging pose at rest
  EXPECT_EQ(At(*motion, -1.0).q, HangingPose());
  // disabled: the motion unchanged
  EXPECT_DOUBLE_EQ(BuildMotion(m.get(), SomeKeyframes(), CalibrationPostureSpec{})->duration_s(),
                   inner->duration_s());
}

TEST(CalibrationPosture, ContinuousAtTheJoinsAndDerivativesAgree) {
  ModelPtr m = testing::ArmModelForTest();
  // every kind: their start poses differ (keyframes: a flexed elbow; the square: from IK)
  std::vector<MotionSpec> specs = {SomeKeyframes(), ElbowCyclesMotionSpec{}, WristPathMotionSpec{}};
  for (const MotionSpec& spec : specs) {
    const auto motion = BuildMotion(m.get(), spec, CalibrationPostureSpec{true});
    const double eps = 1e-7;
    for (double join : {2.0, 3.5, 5.5, 7.0}) {
      const State a = At(*motion, join - eps), b = At(*motion, join + eps);
      // minimum-jerk joins: q, q̇ and q̈ all continuous (q̈ is O(jerk · ε) apart)
      EXPECT_LT((a.q - b.q).cwiseAbs().maxCoeff(), 1e-9) << join;
      EXPECT_LT((a.qd - b.qd).cwiseAbs().maxCoeff(), 1e-6) << join;
      EXPECT_LT((a.qdd - b.qdd).cwiseAbs().maxCoeff(), 1e-4) << join;
    }
    // q̇ and q̈ are the derivatives of q (central differences) throughout the prelude
    const double h = 1e-5;
    for (double t = 0.01; t < 7.0; t += 0.0731) {
      const State s = At(*motion, t), lo = At(*motion, t - h), hi = At(*motion, t + h);
      EXPECT_LT((s.qd - (hi.q - lo.q) / (2 * h)).cwiseAbs().maxCoeff(), 1e-6) << t;
      EXPECT_LT((s.qdd - (hi.qd - lo.qd) / (2 * h)).cwiseAbs().maxCoeff(), 1e-5) << t;
    }
  }
}

// --- scenario keys -------------------------------------------------------------------------------

class PostureScenario : public ::testing::Test {
 protected:
  std::string Write(const std::string& text) {
    path_ = fs::temp_directory_path() / ("armsim_posture_" + std::to_string(::getpid()) + ".yaml");
    std::ofstream(path_) << text;
    return path_.string();
  }
  std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
    try {
      LoadScenario(Write(text), overrides);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return "";
  }
  void TearDown() override { fs::remove(path_); }
  fs::path path_;
};

const char* kMinimal =
    "name: t\n"
    "motion:\n"
    "  kind: elbow_cycles\n";

TEST_F(PostureScenario, KeysDefaultsAndErrors) {
  const Scenario d = LoadScenario(Write(kMinimal));
  EXPECT_FALSE(d.calibration_posture.enabled);
  EXPECT_DOUBLE_EQ(d.upper.mounting_random_rad, 0.0);
  EXPECT_DOUBLE_EQ(ScoredFrom(d), 0.0);
  const Scenario s = LoadScenario(
      Write(std::string(kMinimal) + "  calibration_posture: true\nscoring: {warmup_s: 1.5}\n"),
      {"imu.fore.mounting_random_deg=12.5"});
  EXPECT_TRUE(s.calibration_posture.enabled);
  EXPECT_DOUBLE_EQ(ScoredFrom(s), 8.5);  // the prelude, then warmup_s
  EXPECT_NEAR(s.fore.mounting_random_rad, 12.5 * kRad, 1e-15);
  EXPECT_DOUBLE_EQ(s.upper.mounting_random_rad, 0.0);
  // every kind takes it
  for (const char* kind :
       {"keyframes\n  keyframes: [{joints_deg: {elbow_flexion: 30}}]", "wrist_path"}) {
    const Scenario k = LoadScenario(
        Write(std::string("motion:\n  kind: ") + kind + "\n  calibration_posture: true\n"));
    EXPECT_TRUE(k.calibration_posture.enabled) << kind;
  }
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "  calibration_posture: yes please\n")
                .find(":4:24: motion.calibration_posture: expected true or false"),
            std::string::npos);
  // a mapping plays the posture with its own holds: its length moves the scored part along
  const Scenario m = LoadScenario(
      Write(std::string(kMinimal) + "  calibration_posture: {hang_s: 4, reference_s: 3.5}\n"));
  EXPECT_TRUE(m.calibration_posture.enabled);
  EXPECT_DOUBLE_EQ(m.calibration_posture.hang_s, 4.0);
  EXPECT_DOUBLE_EQ(m.calibration_posture.move_s, 1.5);
  EXPECT_DOUBLE_EQ(m.calibration_posture.reference_s, 3.5);
  EXPECT_DOUBLE_EQ(ScoredFrom(m), 10.5);
  const Scenario ms = LoadScenario(Write(kMinimal), {"motion.calibration_posture={move_s: 2}"});
  EXPECT_TRUE(ms.calibration_posture.enabled);
  EXPECT_DOUBLE_EQ(ms.calibration_posture.move_s, 2.0);
  for (const auto& [value, message] : std::vector<std::pair<std::string, std::string>>{
           {"{hang_s: 6}", "motion.calibration_posture.hang_s: must be in [1.5, 5] s"},
           {"{move_s: 0.1}", "motion.calibration_posture.move_s: must be in [0.5, 3] s"},
           {"{reference_s: 1}", "motion.calibration_posture.reference_s: must be in [1.5, 5] s"},
           {"{hold_s: 4}", "motion.calibration_posture.hold_s"}}) {
    const std::string error =
        ErrorOf(std::string(kMinimal) + "  calibration_posture: " + value + "\n");
    EXPECT_NE(error.find(message), std::string::npos) << value << ": " << error;
  }
  const std::string base = std::string(kMinimal) + "imu:\n  upper:\n";
  EXPECT_NE(ErrorOf(base + "    mounting_random_deg: 181\n")
                .find(":6:26: imu.upper.mounting_random_deg: must be in [0, 180]° (got 181)"),
            std::string::npos)
      << ErrorOf(base + "    mounting_random_deg: 181\n");
  EXPECT_NE(ErrorOf(base + "    mounting_random_deg: -1\n")
                .find("imu.upper.mounting_random_deg: must be in [0, 180]°"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    mounting_random_deg: .inf\n")
                .find("imu.upper.mounting_random_deg: must be finite"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kMinimal, {"imu.fore.mounting_random_deg=abc"})
                .find("--set imu.fore.mounting_random_deg: expected a number"),
            std::string::npos);
}

// --- whole runs ----------------------------------------------------------------------------------

Eigen::Quaterniond MountingOf(const Json& metrics, const char* imu) {
  const Json& a = metrics["imu"][imu]["mounting_true_wxyz"];
  return Eigen::Quaterniond(a[0].get<double>(), a[1].get<double>(), a[2].get<double>(),
                            a[3].get<double>());
}

double AngleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Quaterniond d = a.normalized().conjugate() * b.normalized();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w())) / kRad;
}

TEST(CalibrationPostureRun, MountingIsInjectedReportedAndRecovered) {
  const std::vector<std::string> set = {
      "motion.calibration_posture=true", "imu.upper.mounting_random_deg=10",
      "imu.fore.mounting_random_deg=15", "imu.fore.mounting_deg=[0, 0, 5]"};
  const Scenario sc = LoadScenario(testing::SourcePath("scenarios/paper_elbow_flexion.yaml"), set);
  const RunResult run = RunScenario(sc);
  const Eigen::Quaterniond q_upper = MountingOf(run.metrics, "upper");
  const Eigen::Quaterniond q_fore = MountingOf(run.metrics, "fore");
  EXPECT_NEAR(AngleDeg(q_upper, Eigen::Quaterniond::Identity()), 10.0, 1e-9);
  EXPECT_GE(q_upper.w(), 0.0);
  // fore: Rz(5°) · Rot(axis, 15°)
  const Eigen::Quaterniond rz(Eigen::AngleAxisd(5.0 * kRad, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(AngleDeg(rz.conjugate() * q_fore, Eigen::Quaterniond::Identity()), 15.0, 1e-9);
  // the truth's sensor orientation is the segment's rotated by that mounting
  for (const TruthSample& t : run.truth) {
    ASSERT_LT(AngleDeg(t.q_world_imu_upper, t.q_world_upper * q_upper), 1e-6);
    ASSERT_LT(AngleDeg(t.q_world_imu_fore, t.q_world_fore * q_fore), 1e-6);
    ASSERT_LT(AngleDeg(tracker::SegmentOrientation(t.q_world_imu_fore, q_fore), t.q_world_fore),
              1e-6);
  }
  // the prelude is not scored
  const std::size_t prelude = static_cast<std::size_t>(7.0 * 25.0);
  EXPECT_EQ(run.metrics["samples"]["scored"].get<std::size_t>(), run.truth.size() - prelude);
  // ideal sensors: the posture gives the mounting back almost exactly
  for (auto [samples, q_true] : {std::pair{&run.upper, q_upper}, std::pair{&run.fore, q_fore}}) {
    const tracker::MountingEstimate est = tracker::EstimateMounting(*samples);
    ASSERT_TRUE(est.valid) << est.message;
    EXPECT_LT(AngleDeg(est.q_segment_sensor, q_true), 0.05) << est.message;
    EXPECT_LE(est.end_s, 5.6);
  }
  // a different seed, a different axis (and each IMU its own)
  const RunResult other = RunScenario(sc, 2);
  EXPECT_GT(AngleDeg(MountingOf(other.metrics, "upper"), q_upper), 1.0);
  EXPECT_NEAR(AngleDeg(MountingOf(other.metrics, "upper"), Eigen::Quaterniond::Identity()), 10.0,
              1e-9);
  const Scenario same_angle =
      LoadScenario(testing::SourcePath("scenarios/paper_elbow_flexion.yaml"),
                   {"imu.upper.mounting_random_deg=10", "imu.fore.mounting_random_deg=10"});
  const RunResult both = RunScenario(same_angle);
  EXPECT_GT(AngleDeg(MountingOf(both.metrics, "upper"), MountingOf(both.metrics, "fore")), 1.0);
  // the random axis does not depend on the posture or on other keys
  EXPECT_LT(AngleDeg(MountingOf(both.metrics, "upper"), q_upper), 1e-12);
}

// alignment.*.error_segment_deg is error_deg as a rotation vector, in the segment frame: without
// alignment the tracker's segment is the sensor, so the error is the injected mounting itself
Eigen::Vector3d ErrorVectorOf(const Json& metrics, const char* imu) {
  const Json& e = metrics["alignment"][imu]["error_segment_deg"];
  return {e[0].get<double>(), e[1].get<double>(), e[2].get<double>()};
}

TEST(CalibrationPostureRun, MountingErrorPerAxis) {
  const std::vector<std::string> set = {"motion.calibration_posture=true",
                                        "imu.fore.mounting_deg=[0, 0, 5]"};
  const Scenario sc = LoadScenario(testing::SourcePath("scenarios/paper_elbow_flexion.yaml"), set);
  // sensor = segment: the reported forearm is the true one ⊗ Rz(5°), the sensor's own orientation
  const RunResult off = RunScenario(sc);
  EXPECT_LT((ErrorVectorOf(off.metrics, "fore") - Eigen::Vector3d(0, 0, 5)).norm(), 1e-9);
  EXPECT_LT(ErrorVectorOf(off.metrics, "upper").norm(), 1e-12);
  // with the posture alignment: what is left, its norm the angle error_deg reports
  std::vector<std::string> aligned = set;
  aligned.push_back("tracker.alignment=posture");
  const RunResult on =
      RunScenario(LoadScenario(testing::SourcePath("scenarios/paper_elbow_flexion.yaml"), aligned));
  for (const char* imu : {"upper", "fore"}) {
    const double angle = on.metrics["alignment"][imu]["error_deg"].get<double>();
    EXPECT_NEAR(ErrorVectorOf(on.metrics, imu).norm(), angle, 1e-9) << imu;
    EXPECT_LT(angle, 0.5) << imu;
  }
}

TEST(CalibrationPostureRun, NoMountingReportsIdentity) {
  const Scenario sc = LoadScenario(testing::SourcePath("scenarios/paper_elbow_flexion.yaml"));
  const RunResult run = RunScenario(sc);
  EXPECT_LT(AngleDeg(MountingOf(run.metrics, "upper"), Eigen::Quaterniond::Identity()), 1e-12);
  EXPECT_LT(AngleDeg(MountingOf(run.metrics, "fore"), Eigen::Quaterniond::Identity()), 1e-12);
  EXPECT_EQ(run.metrics["samples"]["scored"].get<std::size_t>(), run.truth.size());
}

}  // namespace
}  // namespace armsim::sim
