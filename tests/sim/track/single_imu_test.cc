// One IMU's recording through a filter (sim/track/single_imu.h): a synthetic static recording
// with one NaN row and one time gap gives one output row per input row, flag 1 on the NaN row
// (which holds the last estimate), flag 2 after the gap, the level orientation, the counts and
// warnings; an unknown filter and a reference of another length are refused; the reference
// reader's refusals and counts; and BroadScore's RMSE.
#include "sim/track/single_imu.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "sim/io/errors.h"
#include "sim/io/recording_checks.h"
#include "test_util.h"
#include "tracker/rotation.h"

namespace armsim::sim {
namespace {

using testing::Contains;
using testing::ReadLines;
using testing::Split;

namespace fs = std::filesystem;

constexpr int kRows = 300;          // 100 Hz, 3 s of samples
constexpr int kNanRow = 50;         // acc_x is nan on this row (file line kNanRow + 2)
constexpr int kGapRow = 150;        // 0.5 s are missing before this row
constexpr int kGapMissing_cs = 50;  // the gap's missing time, 1/100 s

constexpr double kStepTol_s = 1e-9;     // steps between times parsed from two-decimal text
constexpr double kQuatTol = 1e-6;       // ideal static input; 9 printed decimals
constexpr double kScoreTol_deg = 1e-3;  // ideal static input: the estimate is the truth
constexpr double kRmseTol_deg = 1e-12;  // one division, one sqrt and one product

const char* const kImuHeader =
    "t_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2,mag_x_uT,mag_y_uT,"
    "mag_z_uT\n";

// row k's time in 1/100 s: 100 Hz with the gap before kGapRow
int TimeCs(int k) { return k + (k >= kGapRow ? kGapMissing_cs : 0); }

std::string TimeText(int cs) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%d.%02d", cs / 100, cs % 100);
  return buf;
}

double Parse(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

// A level sensor facing north at rest, NED: no rotation, specific force up (−z), the field north
// and down.
std::string StaticImuCsv() {
  std::string s = kImuHeader;
  for (int k = 0; k < kRows; ++k) {
    s += TimeText(TimeCs(k)) + ",0,0,0," + (k == kNanRow ? "nan" : "0") +
         ",0,-9.80665,27.6,0,44.1\n";
  }
  return s;
}

// The same orientation in ENU (what the reference holds): a half turn about (1, 1, 0)/√2.
const char* const kEnuLevelWxyz = "0,0.7071067811865476,0.7071067811865476,0";

// A reference for the first `rows` rows: movement = 1 from row `movement_from`, no quaternion on
// row `nan_row`.
std::string ReferenceText(int rows, int movement_from, int nan_row) {
  std::string s = "t,qw,qx,qy,qz,movement\n";
  for (int k = 0; k < rows; ++k) {
    s += TimeText(TimeCs(k)) + "," + (k == nan_row ? "nan,nan,nan,nan" : kEnuLevelWxyz) + "," +
         (k >= movement_from ? "1" : "0") + "\n";
  }
  return s;
}

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

class SingleImuTest : public testing::ScratchTest {
 protected:
  void SetUp() override {
    ScratchTest::SetUp();
    imu_ = Write("rec.csv", StaticImuCsv());
  }

  SingleImuOptions Options(const std::string& filter, const std::string& out_name) const {
    SingleImuOptions o;
    o.imu_path = imu_;
    o.out_path = (dir_ / out_name).string();
    o.filter = filter;
    return o;
  }
  // InputError's message from `f`, "" (and a failure) when it throws none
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

  fs::path dir_;
  std::string imu_;
};

// The whole run of one filter on the static recording, NED output.
void CheckStaticRun(const SingleImuOptions& o) {
  const SingleImuResult res = TrackSingleImu(o);
  EXPECT_EQ(res.rows, static_cast<std::size_t>(kRows));
  EXPECT_EQ(res.t_first_s, 0.0);
  EXPECT_EQ(res.t_last_s, Parse(TimeText(TimeCs(kRows - 1))));
  EXPECT_NEAR(res.median_step_s, 0.01, kStepTol_s);
  EXPECT_EQ(res.gaps.count, 1u);
  EXPECT_EQ(res.gaps.first_line, static_cast<std::size_t>(kGapRow + 2));
  EXPECT_NEAR(res.gaps.first_s, 0.51, kStepTol_s);
  EXPECT_NEAR(res.gaps.largest_s, 0.51, kStepTol_s);
  EXPECT_EQ(res.report.nonfinite_rows, 1u);
  EXPECT_EQ(res.report.first_nonfinite_line, static_cast<std::size_t>(kNanRow + 2));
  EXPECT_EQ(res.report.first_nonfinite_column, "acc_x_mps2");
  EXPECT_EQ(res.faults.count[0] + res.faults.count[1] + res.faults.count[2], 0u);
  EXPECT_EQ(res.score.scored, 0u);

  ASSERT_TRUE(fs::exists(o.out_path));
  EXPECT_EQ(res.bytes, fs::file_size(o.out_path));
  const std::vector<std::string> lines = ReadLines(o.out_path);
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kRows + 1));
  EXPECT_EQ(lines[0], "t_s,qw,qx,qy,qz,flags");
  std::vector<std::vector<std::string>> rows;
  for (int k = 0; k < kRows; ++k) {
    rows.push_back(Split(lines[static_cast<std::size_t>(k) + 1]));
    ASSERT_EQ(rows.back().size(), 6u) << lines[static_cast<std::size_t>(k) + 1];
  }
  for (int k = 0; k < kRows; ++k) {
    const std::vector<std::string>& r = rows[static_cast<std::size_t>(k)];
    EXPECT_EQ(Parse(r[0]), Parse(TimeText(TimeCs(k)))) << k;
    const unsigned flags = static_cast<unsigned>(std::stoul(r[5]));
    EXPECT_EQ((flags & kFlagGap) != 0u, k == kGapRow) << k << ": " << flags;
    EXPECT_EQ((flags & kFlagNotFinite) != 0u, k == kNanRow) << k << ": " << flags;
    EXPECT_EQ(flags & kFlagNotInitialised, 0u) << k;
    // a level sensor facing north: the identity in NED
    EXPECT_NEAR(Parse(r[1]), 1.0, kQuatTol) << k;
    for (std::size_t c = 2; c <= 4; ++c) EXPECT_NEAR(Parse(r[c]), 0.0, kQuatTol) << k;
  }
  EXPECT_NE(std::stoul(rows[0][5]) & kFlagInitialised, 0u);
  // the NaN row: flag 1 alone, the last estimate held
  EXPECT_EQ(std::stoul(rows[kNanRow][5]), static_cast<unsigned long>(kFlagNotFinite));
  for (int c = 1; c <= 4; ++c) {
    EXPECT_EQ(rows[kNanRow][static_cast<std::size_t>(c)],
              rows[kNanRow - 1][static_cast<std::size_t>(c)]);
  }

  const std::vector<std::string> w = res.Warnings("rec.csv");
  ASSERT_EQ(w.size(), 2u);
  EXPECT_TRUE(StartsWith(w[0],
                         "rec.csv:52: 1 row with NaN/Inf values (first here, column "
                         "'acc_x_mps2')"))
      << w[0];
  EXPECT_TRUE(StartsWith(w[1], "rec.csv:152: 1 gap in time (step > 5 × the median 0.01 s")) << w[1];
}

TEST_F(SingleImuTest, FilterNames) {
  EXPECT_EQ(SingleImuFilterNames(), (std::vector<std::string>{"quat", "euler", "euler_paper"}));
}

TEST_F(SingleImuTest, EulerStaticRecordingWithNaNRowAndGap) {
  SingleImuOptions o = Options("euler", "euler.csv");
  o.enu = false;
  CheckStaticRun(o);
}

TEST_F(SingleImuTest, QuatStaticRecordingWithNaNRowAndGap) {
  SingleImuOptions o = Options("quat", "quat.csv");
  o.enu = false;
  CheckStaticRun(o);
}

TEST_F(SingleImuTest, EulerPaperRunsToo) {
  SingleImuOptions o = Options("euler_paper", "paper.csv");
  o.enu = false;
  CheckStaticRun(o);
}

TEST_F(SingleImuTest, EnuOutputIsTheHalfTurnAboutNorthEast) {
  const SingleImuOptions o = Options("quat", "enu.csv");  // enu is the default
  ASSERT_TRUE(o.enu);
  TrackSingleImu(o);
  const std::vector<std::string> lines = ReadLines(o.out_path);
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kRows + 1));
  const double h = std::sqrt(0.5);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> r = Split(lines[i]);
    ASSERT_EQ(r.size(), 6u);
    const double w = Parse(r[1]), x = Parse(r[2]), y = Parse(r[3]), z = Parse(r[4]);
    EXPECT_NEAR(w, 0.0, kQuatTol) << lines[i];
    // w ≈ 0 leaves the overall sign to rounding: x and y agree either way
    EXPECT_NEAR(std::abs(x), h, kQuatTol) << lines[i];
    EXPECT_NEAR(y, x, kQuatTol) << lines[i];
    EXPECT_NEAR(z, 0.0, kQuatTol) << lines[i];
  }
}

TEST_F(SingleImuTest, UnknownFilterThrowsInputError) {
  const SingleImuOptions o = Options("kalman", "x.csv");
  const std::string what = InputErrorOf([&] { TrackSingleImu(o); });
  EXPECT_TRUE(Contains(what, "kalman")) << what;
  EXPECT_TRUE(Contains(what, "unknown")) << what;
  EXPECT_FALSE(fs::exists(o.out_path));
}

TEST_F(SingleImuTest, ScoredAgainstTheTrueOrientation) {
  const OrientationReference ref =
      LoadOrientationReference(Write("ref.csv", ReferenceText(kRows, 100, 120)));
  EXPECT_EQ(ref.movement, 200u);
  EXPECT_EQ(ref.scorable, 199u);
  for (const char* filter : {"quat", "euler"}) {
    SingleImuOptions o = Options(filter, std::string(filter) + "_scored.csv");
    o.reference = &ref;
    const SingleImuResult res = TrackSingleImu(o);
    EXPECT_EQ(res.score.scored, 199u) << filter;
    EXPECT_EQ(res.score.no_estimate, 0u) << filter;
    EXPECT_LE(res.score.Rmse(res.score.sum_total), kScoreTol_deg) << filter;
    EXPECT_LE(res.score.Rmse(res.score.sum_heading), kScoreTol_deg) << filter;
    EXPECT_LE(res.score.Rmse(res.score.sum_inclination), kScoreTol_deg) << filter;
  }
}

TEST_F(SingleImuTest, ReferenceWithAnotherRowCountThrowsInputError) {
  const OrientationReference ref =
      LoadOrientationReference(Write("ref.csv", ReferenceText(10, 0, -1)));
  ASSERT_EQ(ref.csv.rows.size(), 10u);
  SingleImuOptions o = Options("quat", "short_ref.csv");
  o.reference = &ref;
  const std::string what = InputErrorOf([&] { TrackSingleImu(o); });
  EXPECT_TRUE(Contains(what, "10 rows, but")) << what;
  EXPECT_TRUE(Contains(what, "has 300")) << what;
  EXPECT_FALSE(fs::exists(o.out_path));  // nothing is written for bad input
}

// ---- LoadOrientationReference ----

TEST_F(SingleImuTest, ReferenceCountsMovementAndScorableRowsAndNormalises) {
  const OrientationReference ref =
      LoadOrientationReference(Write("ref.csv",
                                     "t,qw,qx,qy,qz,movement\n"
                                     "0.00,1.2,0,0,0,1\n"  // norm 1.2: usable, normalised
                                     "0.01,2,0,0,0,1\n"    // norm 2: not usable
                                     "0.02,nan,nan,nan,nan,1\n"
                                     "0.03,0,1,0,0,0\n"));
  EXPECT_EQ(ref.csv.rows.size(), 4u);
  EXPECT_EQ(ref.movement, 3u);
  EXPECT_EQ(ref.scorable, 1u);
  ASSERT_EQ(ref.q.size(), 4u);
  EXPECT_EQ(ref.q[0].w(), 1.0);
  EXPECT_EQ(ref.q[0].x(), 0.0);
  EXPECT_TRUE(std::isnan(ref.q[1].w()));
  EXPECT_TRUE(std::isnan(ref.q[2].w()));
  EXPECT_EQ(ref.q[3].x(), 1.0);
}

TEST_F(SingleImuTest, ReferenceWithNoMovementRowIsRefused) {
  const std::string path = Write("ref.csv", ReferenceText(10, 10, -1));  // movement 0 throughout
  const std::string what = InputErrorOf([&] { LoadOrientationReference(path); });
  EXPECT_TRUE(StartsWith(what, path + ": no row with movement = 1")) << what;
  EXPECT_TRUE(Contains(what, "(0 with movement = 1)")) << what;
}

TEST_F(SingleImuTest, ReferenceWhoseMovementRowsHaveNoQuaternionIsRefused) {
  const std::string path = Write("ref.csv",
                                 "t,qw,qx,qy,qz,movement\n"
                                 "0.00,1,0,0,0,0\n"
                                 "0.01,nan,nan,nan,nan,1\n"
                                 "0.02,nan,nan,nan,nan,1\n");
  const std::string what = InputErrorOf([&] { LoadOrientationReference(path); });
  EXPECT_TRUE(Contains(what, "(2 with movement = 1)")) << what;
}

TEST_F(SingleImuTest, ReferenceWithABadMovementValueIsAnInputError) {
  const std::string path = Write("ref.csv", "t,qw,qx,qy,qz,movement\n0.00,1,0,0,0,2\n");
  const std::string what = InputErrorOf([&] { LoadOrientationReference(path); });
  EXPECT_TRUE(Contains(what, "must be 0 or 1")) << what;
}

// ---- BroadScore ----

TEST(BroadScoreTest, RmseIsNaNWhenNothingWasScored) {
  const BroadScore s;
  EXPECT_TRUE(std::isnan(s.Rmse(0.0)));
  EXPECT_TRUE(std::isnan(s.Rmse(1.0)));
}

TEST(BroadScoreTest, RmseIsTheRootMeanSquareInDegrees) {
  BroadScore s;
  s.scored = 4;
  EXPECT_EQ(s.Rmse(0.0), 0.0);
  // four errors of 0.01 rad: 0.01 rad = 0.5729577951308232°
  EXPECT_NEAR(s.Rmse(4 * 0.01 * 0.01), 0.01 * tracker::kDegPerRad, kRmseTol_deg);
  // errors 0.1 and 0.3 rad over 2 rows: sqrt(0.05) rad
  s.scored = 2;
  EXPECT_NEAR(s.Rmse(0.1 * 0.1 + 0.3 * 0.3), std::sqrt(0.05) * tracker::kDegPerRad, kRmseTol_deg);
}

}  // namespace
}  // namespace armsim::sim
