#include "sim/calibration/calibration_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "test_util.h"

namespace armsim::sim {
namespace {

std::string Write(const std::string& name, const Json& j) {
  const std::string p = (std::filesystem::path(::testing::TempDir()) / name).string();
  std::ofstream(p) << j.dump();
  return p;
}

/// The one-line message of what f() throws ("" when it does not throw).
template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

Json Version1() {
  return Json{{"K", {{1.1, 0.0, 0.0}, {0.0, 0.9, 0.0}, {0.0, 0.0, 1.0}}}, {"b_g", {0.1, 0.0, 0.0}}};
}

Json Version2() {
  Json j = Version1();
  AddCalibrationFileHeader(j);
  j["gyro"] = Json{{"status", "converged"},
                   {"bias_radps", {0.01, 0.0, 0.0}},
                   {"T", {{2.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}}};
  j["mag"] = Json{
      {"status", "converged"},
      {"norm", 50.0},
      {"K", {{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 0.5}}},
      {"b", {0.2, 0.0, 0.0}},
      {"alignment",
       {{"status", "converged"}, {"R_A_M", {{0.0, -1.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}}}}}};
  return j;
}

TEST(CalibrationFile, AVersion1FileCorrectsTheAccelerometerOnly) {
  const CalibrationFile f = LoadCalibrationFile(Write("v1.json", Version1()));
  EXPECT_EQ(f.version, 1);
  EXPECT_FALSE(f.gyro);
  EXPECT_FALSE(f.mag);
  EXPECT_EQ(f.Describe(), "accelerometer");
  tracker::ImuSample s;
  s.acc_mps2 = Eigen::Vector3d(0.0, 0.0, 9.80665);
  s.gyr_radps = Eigen::Vector3d(1.0, 2.0, 3.0);
  s.mag_uT = Eigen::Vector3d(4.0, 5.0, 6.0);
  f.Correct(s);
  // a = g·C·(a_m/g − b): x = (0 − 0.1)/1.1 g
  EXPECT_NEAR(s.acc_mps2.x(), -0.1 / 1.1 * 9.80665, 1e-12);
  EXPECT_EQ(s.gyr_radps, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(s.mag_uT, Eigen::Vector3d(4.0, 5.0, 6.0));
}

TEST(CalibrationFile, AVersion2FileCorrectsAllThreeSensors) {
  const CalibrationFile f = LoadCalibrationFile(Write("v2.json", Version2()));
  EXPECT_EQ(f.version, kCalibrationVersion);
  EXPECT_EQ(f.Describe(), "accelerometer, gyroscope and magnetometer");
  tracker::ImuSample s;
  s.gyr_radps = Eigen::Vector3d(0.51, 0.0, 0.0);
  s.mag_uT = Eigen::Vector3d(60.0, 0.0, 50.0);
  f.Correct(s);
  EXPECT_NEAR(s.gyr_radps.x(), 2.0 * 0.5, 1e-12);  // T·(ω − b)
  // C = K⁻¹ = diag(1, 1, 2): (60/50 − 0.2, 0, 1)·(1, 1, 2) = (1, 0, 2), turned 90° about z, ×50
  EXPECT_NEAR(s.mag_uT.x(), 0.0, 1e-12);
  EXPECT_NEAR(s.mag_uT.y(), 50.0, 1e-12);
  EXPECT_NEAR(s.mag_uT.z(), 100.0, 1e-12);
  tracker::ImuSample no_mag;  // a recording without a magnetometer: (0, 0, 0) stays
  f.Correct(no_mag);
  EXPECT_EQ(no_mag.mag_uT, Eigen::Vector3d::Zero());
}

TEST(CalibrationFile, AFailedBlockIsKeptInTheFileButNotApplied) {
  Json j = Version2();
  j["gyro"]["status"] = "ill_conditioned";
  j["mag"]["alignment"]["status"] = "ill_conditioned";
  const CalibrationFile f = LoadCalibrationFile(Write("failed.json", j));
  EXPECT_FALSE(f.gyro);
  ASSERT_TRUE(f.mag);
  EXPECT_EQ(f.mag->R_A_M, Eigen::Matrix3d::Identity());
}

TEST(CalibrationFile, BadFilesAreOneLineErrors) {
  Json j = Version2();
  j["version"] = kCalibrationVersion + 1;
  EXPECT_PRED2(testing::Contains, ErrorOf([&] { LoadCalibrationFile(Write("v3.json", j)); }),
               "is not one this build reads");
  j = Version2();
  j["format"] = "something";
  EXPECT_PRED2(testing::Contains, ErrorOf([&] { LoadCalibrationFile(Write("fmt.json", j)); }),
               "format must be");
  j = Version2();
  j["gyro"]["T"] = Json{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  EXPECT_PRED2(testing::Contains, ErrorOf([&] { LoadCalibrationFile(Write("sing.json", j)); }),
               "T must be finite and invertible");
  EXPECT_PRED2(testing::Contains,
               ErrorOf([&] { LoadCalibrationFile(::testing::TempDir() + "/absent.json"); }),
               "cannot open");
}

}  // namespace
}  // namespace armsim::sim
