#include "sim/calibration/mag_calibration.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "../tracker/gyro_synthetic.h"
#include "calibration/json_matrix.h"
#include "tracker/rotation.h"
#include "tracker/static_detector.h"

namespace armsim::sim {
namespace {

using testing::MatrixOf;
using tracker::ImuSample;

constexpr double kG = 9.80665, kRateHz = 50.0;
constexpr double kFieldNoise = 0.3;     // counts per sample, against a field of ≈ 1000 counts
constexpr double kNoiseFloorTol = 0.3;  // the corrected |m| spread within ±30 % of the noise's
constexpr double kAlignTol = 1e-3;  // ‖R·C·K·|B|/norm − I‖: noise 3e-4 of the field per sample,
                                    // ≈ 1e-4 over 26 poses of ≈ 125 samples; 10×

// the harness's world field (NED, µT) in counts of a part with 19.2 counts per µT
const Eigen::Vector3d kField = 19.2 * Eigen::Vector3d(27.56, 0.0, 44.10);

Eigen::Matrix3d TrueK() {  // soft iron and the part's gains, with a 1.5° rotation against the
                           // accelerometer
  Eigen::Matrix3d S;
  S << 1.06, 0.03, -0.01, 0.03, 0.95, 0.02, -0.01, 0.02, 1.01;
  return tracker::QuatFromRotationVector(Eigen::Vector3d(0.02, -0.01, 0.012)).toRotationMatrix() *
         S;
}
const Eigen::Vector3d kHardIron(120.0, -75.0, 40.0);  // counts

/// Holds of 3 s and 1.5 s moves through 26 poses; an ideal accelerometer (its frame is the
/// sensor's), the field K·(Rᵀ·B) + h + noise.
std::vector<ImuSample> Session(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const auto poses = tracker::gyro_synthetic::Poses(26);
  const Eigen::Vector3d up = tracker::gyro_synthetic::kUp;
  std::vector<ImuSample> out;
  double t = 0.0;
  auto emit = [&](const Eigen::Quaterniond& q) {
    ImuSample s;
    s.t_s = t;
    s.acc_mps2 = kG * (q.inverse() * up);
    s.mag_uT = TrueK() * (q.inverse() * kField) + kHardIron +
               kFieldNoise * Eigen::Vector3d(n(rng), n(rng), n(rng));
    out.push_back(s);
    t += 1.0 / kRateHz;
  };
  for (std::size_t i = 0; i < poses.size(); ++i) {
    for (int k = 0; k < 3 * kRateHz; ++k) emit(poses[i]);
    if (i + 1 == poses.size()) break;
    const Eigen::Vector3d phi =
        tracker::RotationVectorFromQuat((poses[i].inverse() * poses[i + 1]).normalized());
    for (int k = 0; k < 1.5 * kRateHz; ++k)
      emit(poses[i] * tracker::QuatFromRotationVector((k + 0.5) / (1.5 * kRateHz) * phi));
  }
  return out;
}

std::vector<tracker::StaticInterval> Detect(const std::vector<ImuSample>& s) {
  tracker::StaticDetectorParams p;
  p.window_s = 0.5;
  p.acc_noise_mps2 = 0.01;
  p.min_interval_s = 0.5;
  return tracker::DetectStatic(s, p);
}

TEST(RunMagCalibration, RemovesHardAndSoftIronAndAlignsToTheAccelerometer) {
  const std::vector<ImuSample> s = Session(1);
  const auto iv = Detect(s);
  ASSERT_EQ(iv.size(), 26u);
  const Json j = RunMagCalibration(s, iv, tracker::AccelCalibration{}, 5);
  ASSERT_EQ(j["status"], "converged") << j.dump();
  const double norm = j["norm"].get<double>();
  // the corrected magnitude spreads only by the noise along the field, σ/|B| of the normalised
  const double floor = kFieldNoise / norm;
  EXPECT_GT(j["raw"]["std"].get<double>(), 20.0 * floor);
  EXPECT_NEAR(j["corrected"]["std"].get<double>(), floor, kNoiseFloorTol * floor);
  EXPECT_NEAR(j["heldout"]["std"].get<double>(), floor, 2.0 * kNoiseFloorTol * floor);
  // the whole chain undoes the field's distortion up to the magnitude: R·C·K·|B|/norm = I
  const Json& a = j["alignment"];
  ASSERT_EQ(a["status"], "converged") << a.dump();
  const Eigen::Matrix3d chain =
      MatrixOf(a["R_A_M"]) * MatrixOf(j["C"]) * TrueK() * (kField.norm() / norm);
  std::printf("corrected std / noise floor %.3f, held-out %.3f; ‖R·C·K·|B|/norm − I‖ %.2e\n",
              j["corrected"]["std"].get<double>() / floor,
              j["heldout"]["std"].get<double>() / floor,
              (chain - Eigen::Matrix3d::Identity()).norm());
  EXPECT_LT((chain - Eigen::Matrix3d::Identity()).norm(), kAlignTol) << chain;
  // the world's dip, 58.0°
  EXPECT_NEAR(a["dip_deg"].get<double>(), 58.0, 0.05);
  // and the hard iron: b·norm is the offset in counts, seen through nothing else
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(j["b"][k].get<double>() * norm, kHardIron[k], 1.0) << k;
}

TEST(RunMagCalibration, NoFieldOrOneDirectionIsNotACalibration) {
  std::vector<ImuSample> s = Session(2);
  std::vector<ImuSample> flat(s.begin(), s.begin() + 140);  // the first hold only
  const Json one = RunMagCalibration(flat, Detect(flat), tracker::AccelCalibration{}, 5);
  EXPECT_EQ(one["status"], "ill_conditioned") << one.dump();
  EXPECT_FALSE(one.contains("K"));
  for (auto& x : s) x.mag_uT = Eigen::Vector3d::Constant(NAN);
  const Json none = RunMagCalibration(s, Detect(s), tracker::AccelCalibration{}, 5);
  EXPECT_EQ(none["status"], "ill_conditioned");
}

}  // namespace
}  // namespace armsim::sim
