#include "tracker/static_detector.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <vector>

#include "calib_synthetic.h"
#include "tracker/calib_solvers.h"

namespace armsim::tracker {
namespace {

constexpr double kGravity_mps2 = 9.80665;
constexpr double kRate_hz = 100.0;
constexpr double kAccNoise_mps2 = 0.03;  // σ per axis per sample
constexpr double kGyrNoise_radps = 0.005;
constexpr double kHold_s = 5.0;
constexpr double kTurn_s = 2.0;
// a pose mean over ≥ 3 s at 100 Hz has σ/√300 ≈ 0.0017 m/s²; 5σ of that
constexpr double kMeanTol_mps2 = 5.0 * kAccNoise_mps2 / std::sqrt(300.0);

// hold `poses` orientations kHold_s each, turning between them for kTurn_s (slerp, smooth).
std::vector<ImuSample> Recording(const std::vector<Eigen::Quaterniond>& poses, std::uint64_t seed,
                                 std::vector<Eigen::Vector3d>* truth_acc) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<ImuSample> out;
  const Eigen::Vector3d g_world(0.0, 0.0, kGravity_mps2);  // specific force at rest, z up
  double t = 0.0;
  auto emit = [&](const Eigen::Quaterniond& q_world_sensor, const Eigen::Vector3d& gyr) {
    ImuSample s;
    s.t_s = t;
    s.acc_mps2 = q_world_sensor.conjugate() * g_world +
                 kAccNoise_mps2 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    s.gyr_radps = gyr + kGyrNoise_radps * Eigen::Vector3d(n(rng), n(rng), n(rng));
    out.push_back(s);
    t += 1.0 / kRate_hz;
  };
  for (std::size_t p = 0; p < poses.size(); ++p) {
    truth_acc->push_back(poses[p].conjugate() * g_world);
    for (int i = 0; i < static_cast<int>(kHold_s * kRate_hz); ++i)
      emit(poses[p], Eigen::Vector3d::Zero());
    if (p + 1 == poses.size()) break;
    const int steps = static_cast<int>(kTurn_s * kRate_hz);
    const Eigen::AngleAxisd delta(poses[p].conjugate() * poses[p + 1]);
    for (int i = 0; i < steps; ++i) {
      const double u = (i + 0.5) / steps;
      const double s = 0.5 - 0.5 * std::cos(M_PI * u);  // smooth start and stop
      const double rate = delta.angle() * 0.5 * M_PI * std::sin(M_PI * u) / kTurn_s;
      emit(poses[p].slerp(s, poses[p + 1]), rate * delta.axis());
    }
  }
  return out;
}

std::vector<Eigen::Quaterniond> Poses(int n) {
  // Eigen's UnitRandom draws from std::rand(): each test seeds it with std::srand
  std::vector<Eigen::Quaterniond> out;
  for (int i = 0; i < n; ++i) out.push_back(Eigen::Quaterniond::UnitRandom());
  return out;
}

TEST(StaticDetectorTest, FindsEveryHeldPoseAndItsMean) {
  std::srand(5);  // Eigen's UnitRandom uses rand(): fixed seed
  const auto poses = Poses(12);
  std::vector<Eigen::Vector3d> truth;
  const auto rec = Recording(poses, 1, &truth);
  StaticDetectorParams params;
  params.acc_noise_mps2 = kAccNoise_mps2;
  const auto intervals = DetectStatic(rec, params);
  ASSERT_EQ(intervals.size(), poses.size());
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    const double hold_begin_s = i * (kHold_s + kTurn_s);
    EXPECT_GE(intervals[i].t_begin_s, hold_begin_s - 1e-9) << i;
    EXPECT_LE(intervals[i].t_end_s, hold_begin_s + kHold_s) << i;
    EXPECT_GE(intervals[i].t_end_s - intervals[i].t_begin_s, 3.0) << i;
    EXPECT_LT((intervals[i].acc_mean_mps2 - truth[i]).norm(), kMeanTol_mps2) << i;
    EXPECT_LT(intervals[i].gyr_mean_radps.norm(), 0.01);
  }
  const auto g = PoseAveragesG(intervals);
  ASSERT_EQ(g.size(), intervals.size());
  EXPECT_NEAR(g[0].norm(), 1.0, 0.01);
}

TEST(StaticDetectorTest, GyroTestAlsoSeparatesPoses) {
  std::srand(6);
  const auto poses = Poses(6);
  std::vector<Eigen::Vector3d> truth;
  const auto rec = Recording(poses, 2, &truth);
  StaticDetectorParams params;
  params.acc_noise_mps2 = kAccNoise_mps2;
  params.gyr_noise_radps = kGyrNoise_radps;
  EXPECT_EQ(DetectStatic(rec, params).size(), poses.size());
}

TEST(StaticDetectorTest, AllStaticIsOneIntervalAndShortHoldsAreDropped) {
  std::vector<Eigen::Vector3d> truth;
  const auto rec = Recording({Eigen::Quaterniond::Identity()}, 3, &truth);
  StaticDetectorParams params;
  params.acc_noise_mps2 = kAccNoise_mps2;
  const auto one = DetectStatic(rec, params);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].samples, static_cast<int>(rec.size()));
  params.min_interval_s = 10.0;  // longer than the recording
  EXPECT_TRUE(DetectStatic(rec, params).empty());
  EXPECT_TRUE(DetectStatic({}, params).empty());
}

TEST(StaticDetectorTest, NonFiniteSampleSplitsAnIntervalAndTheSamePoseIsMerged) {
  std::vector<Eigen::Vector3d> truth;
  auto rec = Recording({Eigen::Quaterniond::Identity()}, 4, &truth);
  rec[rec.size() / 2].acc_mps2.x() = std::nan("");
  StaticDetectorParams params;
  params.acc_noise_mps2 = kAccNoise_mps2;
  params.min_interval_s = 1.0;
  params.merge_angle_rad = 0.0;  // not merged: the NaN splits the hold in two
  const auto parts = DetectStatic(rec, params);
  ASSERT_EQ(parts.size(), 2u);
  for (const auto& p : parts) EXPECT_TRUE(p.acc_mean_mps2.allFinite());
  params.merge_angle_rad = StaticDetectorParams{}.merge_angle_rad;  // the default: one pose
  const auto merged = DetectStatic(rec, params);
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_EQ(merged[0].samples, parts[0].samples + parts[1].samples);
  EXPECT_EQ(merged[0].t_begin_s, parts[0].t_begin_s);
  EXPECT_EQ(merged[0].t_end_s, parts[1].t_end_s);
  const Eigen::Vector3d weighted =
      (parts[0].samples * parts[0].acc_mean_mps2 + parts[1].samples * parts[1].acc_mean_mps2) /
      (parts[0].samples + parts[1].samples);
  EXPECT_LE((merged[0].acc_mean_mps2 - weighted).norm(), 1e-12);
}

TEST(StaticDetectorTest, ADisturbedHoldIsOnePoseButDistinctPosesStayApart) {
  // a tap in the middle of a hold (0.3 s of 1 m/s² shaking) splits it; the two pieces point the
  // same way and are merged. Two held poses 5° apart stay two.
  std::vector<Eigen::Vector3d> truth;
  const Eigen::Quaterniond a = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond b(Eigen::AngleAxisd(5.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()));
  auto rec = Recording({a, b}, 6, &truth);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 200; i < 230; ++i) rec[i].acc_mps2 += Eigen::Vector3d(n(rng), n(rng), n(rng));
  StaticDetectorParams params;
  params.acc_noise_mps2 = kAccNoise_mps2;
  params.window_s = 0.5;
  params.min_interval_s = 0.5;
  const auto found = DetectStatic(rec, params);
  ASSERT_EQ(found.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k)
    EXPECT_LE((found[k].acc_mean_mps2 - truth[k]).norm(), kMeanTol_mps2) << k;
  params.merge_angle_rad = 0.0;
  EXPECT_EQ(DetectStatic(rec, params).size(), 3u);  // the tapped hold in two pieces
}

TEST(StaticDetectorTest, InitialRestGivesTheNoiseAndTheQuantum) {
  constexpr double kSigmaTol = 0.15;  // σ from 300 samples × 3 axes: ±5 % is 1σ; 3σ
  std::vector<Eigen::Vector3d> truth;
  std::srand(11);
  const auto rec = Recording(Poses(4), 7, &truth);
  const InitialRest rest = MeasureInitialRest(rec, 3.0, 0.5);
  EXPECT_EQ(rest.samples, 301u);  // t = 0 … 3 s at 100 Hz
  EXPECT_NEAR(rest.sigma_mps2, kAccNoise_mps2, kSigmaTol * kAccNoise_mps2);
  EXPECT_LT(rest.quantum_mps2, 0.01 * kAccNoise_mps2);  // not quantised: steps far below σ
  EXPECT_NEAR(rest.DetectorSigma(), rest.sigma_mps2, 1e-4 * kAccNoise_mps2);
  EXPECT_LT(rest.quiet_ratio, 2.0);  // at rest: like the recording's quietest tenth

  // quantised to an LSB of 0.04 m/s² (an ADXL345's 3.9 mg): the step is the LSB, and the
  // detector's σ grows by its q²/4
  constexpr double kLsb = 0.04;
  std::vector<ImuSample> q = rec;
  for (auto& s : q)
    for (int k = 0; k < 3; ++k) s.acc_mps2[k] = kLsb * std::round(s.acc_mps2[k] / kLsb);
  const InitialRest qr = MeasureInitialRest(q, 3.0, 0.5);
  EXPECT_NEAR(qr.quantum_mps2, kLsb, 1e-12);
  EXPECT_NEAR(qr.DetectorSigma(), std::hypot(qr.sigma_mps2, 0.5 * kLsb), 1e-15);

  // starting in the middle of a turn: far livelier than the quiet stretches
  const std::vector<ImuSample> moving(rec.begin() + 520, rec.end());  // 5.2 s: in the first turn
  EXPECT_GT(MeasureInitialRest(moving, 1.0, 0.5).quiet_ratio, 10.0);
  // too short to say anything
  const InitialRest none = MeasureInitialRest({rec[0], rec[1]}, 1.0, 0.5);
  EXPECT_EQ(none.samples, 2u);
  EXPECT_TRUE(std::isnan(none.sigma_mps2));
}

// the chain the harness will run: recording of a miscalibrated sensor → static intervals → pose
// averages in g → LM → CᵀC and b of the truth.
TEST(StaticDetectorTest, RecordingToCalibrationRecoversTheTruth) {
  const AccelCalibration truth = calib_synthetic::DrawTruth(77);
  std::vector<Eigen::Quaterniond> poses;
  for (const Eigen::Vector3d& down : calib_synthetic::FibonacciSphere(30)) {
    // a sensor orientation whose specific force at rest points along `down` (sensor frame)
    poses.push_back(Eigen::Quaterniond::FromTwoVectors(down, Eigen::Vector3d::UnitZ()));
  }
  std::vector<Eigen::Vector3d> truth_acc;
  auto rec = Recording(poses, 8, &truth_acc);
  for (ImuSample& s : rec) s.acc_mps2 = truth.K * s.acc_mps2 + truth.b_g * kGravity_mps2;
  StaticDetectorParams params;
  params.acc_noise_mps2 = kAccNoise_mps2 * 1.1;  // K scales the noise by up to 10 %
  const auto intervals = DetectStatic(rec, params);
  ASSERT_EQ(intervals.size(), poses.size());
  const CalibrationResult fit = FitLm(PoseAveragesG(intervals, kGravity_mps2));
  ASSERT_EQ(fit.status, CalibStatus::kConverged) << fit.message;
  // pose averages carry σ ≈ 0.03/√300 m/s² ≈ 1.8e-4 g: parameters to ≈ 1e-4, 1e-3 leaves 5×
  constexpr double kChainTol = 1e-3;
  const Eigen::Matrix3d dM =
      fit.calibration.C.transpose() * fit.calibration.C - truth.C.transpose() * truth.C;
  EXPECT_LT(dM.cwiseAbs().maxCoeff(), kChainTol);
  EXPECT_LT((fit.calibration.b_g - truth.b_g).cwiseAbs().maxCoeff(), kChainTol);
}

TEST(StaticDetectorTest, ValidateNamesTheField) {
  StaticDetectorParams p;
  p.window_s = 0.0;
  try {
    p.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("window_s"), std::string::npos);
  }
}

}  // namespace
}  // namespace armsim::tracker
