// Two IMUs' recordings through the arm tracker (sim/track/arm_recording.h): LoadImuRecording's
// samples, file lines and warnings; TrackArmRecording writes <dir>/arm.csv with kArmCsvHeader and
// one row per upper-arm sample (the straight, level arm of two static sensors); a forearm with
// no sample or no valid sample, and a recording with no finite row, are InputErrors.
#include "sim/track/arm_recording.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sim/io/errors.h"
#include "test_util.h"
#include "tracker/variants.h"

namespace armsim::sim {
namespace {

using testing::Contains;
using testing::ReadLines;
using testing::Split;

namespace fs = std::filesystem;

constexpr int kRows = 100;   // 25 Hz, 4 s of samples
constexpr int kStep_cs = 4;  // the step, 1/100 s

constexpr double kPositionTol_m = 1e-6;  // ideal static input; 6 printed decimals
constexpr double kAngleTol_deg = 1e-4;   // ideal static input; 4 printed decimals
constexpr double kQuatTol = 1e-8;        // ideal static input; 9 printed decimals

const char* const kImuHeader =
    "t_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2,mag_x_uT,mag_y_uT,"
    "mag_z_uT\n";

std::string TimeText(int cs) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%d.%02d", cs / 100, cs % 100);
  return buf;
}

double Parse(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

// A level sensor facing north at rest (NED): the segment frame's identity, X north, Y east,
// Z down. `nan_from`: rows from there on read nan on acc_x.
std::string StaticImuCsv(int nan_from = kRows) {
  std::string s = kImuHeader;
  for (int k = 0; k < kRows; ++k) {
    s += TimeText(k * kStep_cs) + ",0,0,0," + (k >= nan_from ? "nan" : "0") +
         ",0,-9.80665,27.6,0,44.1\n";
  }
  return s;
}

tracker::ArmTrackerParams TiltCompensated() {
  const std::optional<tracker::ArmTrackerParams> p = tracker::ArmTrackerVariant("tilt_compensated");
  EXPECT_TRUE(p.has_value());
  return p.value_or(tracker::ArmTrackerParams{});
}

class ArmRecordingTest : public testing::ScratchTest {
 protected:
  template <typename F>
  static std::string InputErrorOf(F&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no InputError";
    return "";
  }
};

TEST_F(ArmRecordingTest, LoadReturnsTheSamplesAndNoWarnings) {
  const std::string path = Write("upper.csv", StaticImuCsv());
  const ImuRecording r = LoadImuRecording(path, "");
  EXPECT_EQ(r.path, path);
  ASSERT_EQ(r.samples.size(), static_cast<std::size_t>(kRows));
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  EXPECT_EQ(r.report.nonfinite_rows, 0u);
  ASSERT_EQ(r.report.lines.size(), static_cast<std::size_t>(kRows));
  EXPECT_EQ(r.report.lines.front(), 2u);  // line 1 is the header
  EXPECT_EQ(r.report.lines.back(), static_cast<std::uint32_t>(kRows + 1));
  for (int k = 0; k < kRows; ++k) {
    const tracker::ImuSample& s = r.samples[static_cast<std::size_t>(k)];
    EXPECT_EQ(s.t_s, Parse(TimeText(k * kStep_cs))) << k;
    EXPECT_TRUE(s.gyr_radps == Eigen::Vector3d::Zero()) << k;
    EXPECT_TRUE(s.acc_mps2 == Eigen::Vector3d(0.0, 0.0, -9.80665)) << k;
    EXPECT_TRUE(s.mag_uT == Eigen::Vector3d(27.6, 0.0, 44.1)) << k;
  }
}

TEST_F(ArmRecordingTest, LoadWarnsOfANaNRow) {
  std::string text = StaticImuCsv();
  // row 10 (line 12): acc_x nan
  const std::string row = TimeText(10 * kStep_cs) + ",0,0,0,0,";
  const std::size_t at = text.find("\n" + row);
  ASSERT_NE(at, std::string::npos);
  text.replace(at + 1, row.size(), TimeText(10 * kStep_cs) + ",0,0,0,nan,");
  const std::string path = Write("nan.csv", text);
  const ImuRecording r = LoadImuRecording(path, "");
  EXPECT_EQ(r.samples.size(), static_cast<std::size_t>(kRows));  // kept, not dropped
  EXPECT_TRUE(std::isnan(r.samples[10].acc_mps2.x()));
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0].rfind(path + ":12: 1 row with NaN/Inf values", 0), 0u) << r.warnings[0];
}

TEST_F(ArmRecordingTest, LoadRefusesARecordingWithNoFiniteRow) {
  const std::string path = Write("dead.csv", StaticImuCsv(0));
  const std::string what = InputErrorOf([&] { LoadImuRecording(path, ""); });
  EXPECT_TRUE(Contains(what, path + ": every row has a NaN/Inf value (first at line 2)")) << what;
}

TEST_F(ArmRecordingTest, TracksTwoStaticRecordingsIntoArmCsv) {
  const ImuRecording upper = LoadImuRecording(Write("upper.csv", StaticImuCsv()), "");
  const ImuRecording fore = LoadImuRecording(Write("fore.csv", StaticImuCsv()), "");
  const tracker::ArmTrackerParams params = TiltCompensated();
  const fs::path out_dir = dir_ / "out" / "arm";  // created when missing
  const std::string path = TrackArmRecording(upper, fore, params, out_dir.string());
  EXPECT_EQ(path, (out_dir / "arm.csv").string());
  ASSERT_TRUE(fs::exists(path));

  const std::vector<std::string> lines = ReadLines(path);
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kRows + 1));
  EXPECT_EQ(lines[0] + "\n", kArmCsvHeader);
  const std::size_t columns = Split(lines[0]).size();
  EXPECT_EQ(columns, 18u);

  // both segments level and facing north: the arm stretched north, eqs. (14)–(15)
  const double l1 = params.geometry.upper_length_m, l2 = params.geometry.fore_length_m;
  const double expected[] = {l1, 0.0, 0.0, l1 + l2, 0.0, 0.0};
  for (int k = 0; k < kRows; ++k) {
    const std::vector<std::string> r = Split(lines[static_cast<std::size_t>(k) + 1]);
    ASSERT_EQ(r.size(), columns) << k;
    EXPECT_EQ(Parse(r[0]), Parse(TimeText(k * kStep_cs))) << k;
    for (std::size_t c = 0; c < 6; ++c)
      EXPECT_NEAR(Parse(r[1 + c]), expected[c], kPositionTol_m) << k << " column " << 1 + c;
    for (std::size_t c = 7; c <= 9; ++c)  // flexion, carrying, pronation
      EXPECT_NEAR(Parse(r[c]), 0.0, kAngleTol_deg) << k << " column " << c;
    for (const std::size_t w : {std::size_t{10}, std::size_t{14}}) {  // identity quaternions
      EXPECT_NEAR(Parse(r[w]), 1.0, kQuatTol) << k;
      for (std::size_t c = w + 1; c < w + 4; ++c) EXPECT_NEAR(Parse(r[c]), 0.0, kQuatTol) << k;
    }
  }
}

// ArmColumns names kArmCsvHeader's columns; AppendArmValues gives one value per column in that
// order: degrees for the angles, quaternions with w ≥ 0 (q and −q are one rotation).
TEST(ArmColumns, OneValuePerHeaderColumnInItsOrderAndUnits) {
  std::string joined;
  for (const std::string& c : ArmColumns()) joined += (joined.empty() ? "" : ","), joined += c;
  EXPECT_EQ(joined + "\n", kArmCsvHeader);
  tracker::ArmEstimate e;
  e.t_s = 1.5;
  e.pose.elbow_m = {0.1, 0.2, 0.3};
  e.pose.wrist_m = {0.4, 0.5, 0.6};
  e.angles.flexion_rad = M_PI / 2, e.angles.carrying_rad = -M_PI / 18,
  e.angles.pronation_rad = M_PI;
  e.q_world_upper = Eigen::Quaterniond(-0.5, 0.5, -0.5, 0.5);  // w < 0: written as −q
  e.q_world_fore = Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5);
  std::vector<double> v;
  AppendArmValues(e, v);
  const std::vector<double> expected = {1.5,   0.1, 0.2,  0.3, 0.4,  0.5, 0.6, 90.0, -10.0,
                                        180.0, 0.5, -0.5, 0.5, -0.5, 0.5, 0.5, 0.5,  0.5};
  ASSERT_EQ(v.size(), ArmColumns().size());
  for (std::size_t i = 0; i < v.size(); ++i)
    EXPECT_NEAR(v[i], expected[i], 1e-12) << ArmColumns()[i];
}

TEST_F(ArmRecordingTest, ForearmWithNoValidSampleIsAnInputError) {
  const ImuRecording upper = LoadImuRecording(Write("upper.csv", StaticImuCsv()), "");
  ImuRecording fore;
  fore.path = "fore.csv";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < kRows; ++k) {
    tracker::ImuSample s;
    s.t_s = 0.04 * k;
    s.acc_mps2 = Eigen::Vector3d(nan, 0.0, -9.80665);
    fore.samples.push_back(s);
  }
  const fs::path out_dir = dir_ / "out";
  const std::string what =
      InputErrorOf([&] { TrackArmRecording(upper, fore, TiltCompensated(), out_dir.string()); });
  EXPECT_EQ(what, "tracking the arm: fore stream has no valid sample");
  EXPECT_FALSE(fs::exists(out_dir / "arm.csv"));
}

TEST_F(ArmRecordingTest, EmptyForearmIsAnInputError) {
  const ImuRecording upper = LoadImuRecording(Write("upper.csv", StaticImuCsv()), "");
  const ImuRecording fore{};  // no sample at all
  const fs::path out_dir = dir_ / "out";
  const std::string what =
      InputErrorOf([&] { TrackArmRecording(upper, fore, TiltCompensated(), out_dir.string()); });
  EXPECT_EQ(what, "tracking the arm: fore stream is empty");
  EXPECT_FALSE(fs::exists(out_dir / "arm.csv"));
}

TEST_F(ArmRecordingTest, InvalidParamsAreAnInputError) {
  const ImuRecording upper = LoadImuRecording(Write("upper.csv", StaticImuCsv()), "");
  tracker::ArmTrackerParams params = TiltCompensated();
  params.smoothing_s = -1.0;  // ParamError, a std::invalid_argument
  const std::string what =
      InputErrorOf([&] { TrackArmRecording(upper, upper, params, (dir_ / "out").string()); });
  EXPECT_EQ(what, "tracking the arm: ArmTrackerParams.smoothing_s must be in [0, 10] s (got -1)");
  EXPECT_FALSE(fs::exists(dir_ / "out"));  // refused before the folder is made
}

}  // namespace
}  // namespace armsim::sim
