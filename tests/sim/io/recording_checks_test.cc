// The checks on a user's recording (sim/io/recording_checks.h): FaultStats and GapStats count
// and keep the first line, MedianInPlace picks the element at size/2, CheckSomeFinite refuses a
// recording with no finite row, and the warnings are empty for nothing and one line naming
// path:line otherwise.
#include "sim/io/recording_checks.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <string>
#include <vector>

#include "sim/io/errors.h"
#include "sim/io/imu_csv.h"
#include "tracker/sample_health.h"

namespace armsim::sim {
namespace {

bool OneLineText(const std::string& s) { return s.find('\n') == std::string::npos; }

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// ---- TrackFlag ----

TEST(TrackFlagTest, BitsAreDistinctPowersOfTwo) {
  const unsigned flags[] = {kFlagNotFinite,    kFlagGap,        kFlagNotInitialised,
                            kFlagInitialised,  kFlagAccSkipped, kFlagHeadingSkipped,
                            kFlagMagDisturbed, kFlagAtRest,     kFlagSaturated,
                            kFlagFrozen,       kFlagAllZero};
  unsigned expected = 1u;
  for (const unsigned f : flags) {
    EXPECT_EQ(f, expected);
    expected <<= 1;
  }
}

// ---- FaultStats ----

TEST(FaultStatsTest, NoFaultCountsNothing) {
  FaultStats f;
  EXPECT_EQ(f.Add(tracker::kSampleOk, 2), 0u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(f.count[i], 0u);
    EXPECT_EQ(f.first_line[i], 0u);
  }
}

TEST(FaultStatsTest, EachFaultMapsToItsFlag) {
  FaultStats f;
  EXPECT_EQ(f.Add(tracker::kSaturated, 5), kFlagSaturated);
  EXPECT_EQ(f.Add(tracker::kFrozen, 6), kFlagFrozen);
  EXPECT_EQ(f.Add(tracker::kAllZero, 7), kFlagAllZero);
  EXPECT_EQ(f.count[0], 1u);
  EXPECT_EQ(f.count[1], 1u);
  EXPECT_EQ(f.count[2], 1u);
  EXPECT_EQ(f.first_line[0], 5u);
  EXPECT_EQ(f.first_line[1], 6u);
  EXPECT_EQ(f.first_line[2], 7u);
}

TEST(FaultStatsTest, CountsAndKeepsTheFirstLine) {
  FaultStats f;
  EXPECT_EQ(f.Add(tracker::kSaturated, 10), kFlagSaturated);
  EXPECT_EQ(f.Add(tracker::kSaturated | tracker::kAllZero, 12), kFlagSaturated | kFlagAllZero);
  EXPECT_EQ(f.Add(tracker::kSampleOk, 13), 0u);
  EXPECT_EQ(f.Add(tracker::kAllZero, 20), kFlagAllZero);
  EXPECT_EQ(f.count[0], 2u);
  EXPECT_EQ(f.first_line[0], 10u);
  EXPECT_EQ(f.count[1], 0u);
  EXPECT_EQ(f.first_line[1], 0u);
  EXPECT_EQ(f.count[2], 2u);
  EXPECT_EQ(f.first_line[2], 12u);
}

TEST(FaultStatsTest, AllThreeAtOnce) {
  FaultStats f;
  EXPECT_EQ(f.Add(tracker::kSaturated | tracker::kFrozen | tracker::kAllZero, 3),
            kFlagSaturated | kFlagFrozen | kFlagAllZero);
  EXPECT_EQ(f.count[0] + f.count[1] + f.count[2], 3u);
}

TEST(FaultStatsTest, OtherBitsAreIgnored) {
  FaultStats f;
  EXPECT_EQ(f.Add(8u | 16u, 4), 0u);
  EXPECT_EQ(f.count[0] + f.count[1] + f.count[2], 0u);
}

// ---- GapStats ----

TEST(GapStatsTest, EmptyByDefault) {
  const GapStats g;
  EXPECT_EQ(g.count, 0u);
  EXPECT_EQ(g.first_line, 0u);
  EXPECT_EQ(g.first_s, 0.0);
  EXPECT_EQ(g.largest_s, 0.0);
}

TEST(GapStatsTest, CountsFirstAndLargest) {
  GapStats g;
  g.Add(0.5, 10);
  EXPECT_EQ(g.count, 1u);
  EXPECT_EQ(g.first_line, 10u);
  EXPECT_EQ(g.first_s, 0.5);
  EXPECT_EQ(g.largest_s, 0.5);
  g.Add(2.0, 20);
  g.Add(1.0, 30);
  EXPECT_EQ(g.count, 3u);
  EXPECT_EQ(g.first_line, 10u);
  EXPECT_EQ(g.first_s, 0.5);
  EXPECT_EQ(g.largest_s, 2.0);
}

// ---- MedianInPlace ----

TEST(MedianInPlaceTest, EmptyIsZero) {
  std::vector<double> v;
  EXPECT_EQ(MedianInPlace(v), 0.0);
}

TEST(MedianInPlaceTest, SingleValue) {
  std::vector<double> v = {7.5};
  EXPECT_EQ(MedianInPlace(v), 7.5);
}

TEST(MedianInPlaceTest, OddSize) {
  std::vector<double> v = {3.0, 1.0, 2.0};
  EXPECT_EQ(MedianInPlace(v), 2.0);
  std::vector<double> w = {0.04, 0.04, 5.0, 0.04, 0.03};
  EXPECT_EQ(MedianInPlace(w), 0.04);
}

TEST(MedianInPlaceTest, EvenSizeGivesTheUpperMiddle) {
  // the element at index size/2 once sorted, not the mean of the two middle ones
  std::vector<double> v = {4.0, 1.0, 3.0, 2.0};
  EXPECT_EQ(MedianInPlace(v), 3.0);
  std::vector<double> w = {10.0, 20.0};
  EXPECT_EQ(MedianInPlace(w), 20.0);
}

TEST(MedianInPlaceTest, KeepsTheSameValues) {
  std::vector<double> v = {5.0, -1.0, 3.0, 9.0, 0.0};
  EXPECT_EQ(MedianInPlace(v), 3.0);
  ASSERT_EQ(v.size(), 5u);
  double sum = 0.0;
  for (const double x : v) sum += x;
  EXPECT_EQ(sum, 16.0);  // reordered, not changed
  EXPECT_EQ(v[2], 3.0);  // nth_element leaves the median at its place
}

// ---- CheckSomeFinite ----

TEST(CheckSomeFiniteTest, SomeFiniteRowsPass) {
  ImuCsvReport r;
  EXPECT_NO_THROW(CheckSomeFinite("rec.csv", r, 10));
  r.nonfinite_rows = 9;
  r.first_nonfinite_line = 2;
  EXPECT_NO_THROW(CheckSomeFinite("rec.csv", r, 10));
}

TEST(CheckSomeFiniteTest, EveryRowNonFiniteThrowsInputError) {
  ImuCsvReport r;
  r.nonfinite_rows = 10;
  r.first_nonfinite_line = 2;
  r.first_nonfinite_column = "gyr_x_radps";
  try {
    CheckSomeFinite("rec.csv", r, 10);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(StartsWith(what, "rec.csv: every row has a NaN/Inf value (first at line 2)"))
        << what;
    EXPECT_TRUE(OneLineText(what));
  }
}

// ---- warnings ----

TEST(NonFiniteWarningTest, EmptyWhenNone) {
  EXPECT_EQ(NonFiniteWarning("rec.csv", ImuCsvReport{}), "");
}

TEST(NonFiniteWarningTest, OneRowNamesPathLineAndColumn) {
  ImuCsvReport r;
  r.nonfinite_rows = 1;
  r.first_nonfinite_line = 7;
  r.first_nonfinite_column = "acc_x_mps2";
  const std::string w = NonFiniteWarning("dir/rec.csv", r);
  EXPECT_EQ(w,
            "dir/rec.csv:7: 1 row with NaN/Inf values (first here, column 'acc_x_mps2'): the "
            "filter ignores them; their output rows hold the last estimate (flag 1)");
  EXPECT_TRUE(OneLineText(w));
}

TEST(NonFiniteWarningTest, PluralForSeveralRows) {
  ImuCsvReport r;
  r.nonfinite_rows = 3;
  r.first_nonfinite_line = 12;
  r.first_nonfinite_column = "gx";
  const std::string w = NonFiniteWarning("rec.csv", r);
  EXPECT_TRUE(StartsWith(w, "rec.csv:12: 3 rows with NaN/Inf values (first here, column 'gx')"))
      << w;
  EXPECT_TRUE(EndsWith(w, "(flag 1)")) << w;
}

TEST(GapWarningTest, EmptyWhenNone) { EXPECT_EQ(GapWarning("rec.csv", GapStats{}, 0.01), ""); }

TEST(GapWarningTest, OneGapNamesPathLineAndTheSteps) {
  GapStats g;
  g.Add(0.51, 152);
  const std::string w = GapWarning("rec.csv", g, 0.01);
  EXPECT_EQ(w,
            "rec.csv:152: 1 gap in time (step > 5 × the median 0.01 s; the first 0.51 s before "
            "this line, the largest 0.51 s): the rows after them carry flag 2");
  EXPECT_TRUE(OneLineText(w));
}

TEST(GapWarningTest, SeveralGapsNameTheFirstAndTheLargest) {
  GapStats g;
  g.Add(0.2, 30);
  g.Add(1.5, 90);
  const std::string w = GapWarning("rec.csv", g, 0.04);
  EXPECT_TRUE(StartsWith(w, "rec.csv:30: 2 gaps in time (step > 5 × the median 0.04 s;")) << w;
  EXPECT_NE(w.find("the first 0.2 s before this line, the largest 1.5 s"), std::string::npos) << w;
}

TEST(FaultWarningsTest, EmptyWhenNone) { EXPECT_TRUE(FaultWarnings("rec.csv", {}).empty()); }

TEST(FaultWarningsTest, OneLinePerFaultInOrder) {
  FaultStats f;
  f.Add(tracker::kAllZero, 9);
  f.Add(tracker::kSaturated, 5);
  f.Add(tracker::kSaturated, 6);
  const std::vector<std::string> w = FaultWarnings("rec.csv", f);
  ASSERT_EQ(w.size(), 2u);
  // saturated, frozen, all zero: in that order whatever came first
  EXPECT_TRUE(StartsWith(w[0], "rec.csv:5: 2 rows at full scale")) << w[0];
  EXPECT_TRUE(EndsWith(w[0], "their output rows carry flag 256")) << w[0];
  EXPECT_TRUE(StartsWith(w[1], "rec.csv:9: 1 row all zero")) << w[1];
  EXPECT_TRUE(EndsWith(w[1], "their output rows carry flag 1024")) << w[1];
  for (const std::string& line : w) EXPECT_TRUE(OneLineText(line)) << line;
}

TEST(FaultWarningsTest, Frozen) {
  FaultStats f;
  f.Add(tracker::kFrozen, 44);
  const std::vector<std::string> w = FaultWarnings("rec.csv", f);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(StartsWith(w[0], "rec.csv:44: 1 row frozen (identical to the 3 rows before)"))
      << w[0];
  EXPECT_TRUE(EndsWith(w[0], "flag 512")) << w[0];
}

TEST(RecordingChecks, APlausibleStepAndTheUnitAMistakeLooksLike) {
  EXPECT_NO_THROW(CheckPlausibleStep("f.csv", 0.04, 1.0));
  EXPECT_NO_THROW(CheckPlausibleStep("f.csv", 1.0, 1.0));  // 1 Hz: the slowest accepted
  const auto message = [](double step, double unit) {
    try {
      CheckPlausibleStep("f.csv", step, unit);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message(40.0, 1.0).find("f.csv: the median time step is 40 s (0.025 Hz)"),
            std::string::npos);
  EXPECT_NE(message(40.0, 1.0).find("if they are milliseconds, give --time-unit ms"),
            std::string::npos);
  EXPECT_NE(message(4000.0, 1.0).find("--time-unit us"), std::string::npos);
  EXPECT_NE(message(4e7, 1.0).find("--time-unit ns"), std::string::npos);
  EXPECT_NE(message(40.0, 1e-3).find("not in the --time-unit given"), std::string::npos);
  double s = 0.0;
  EXPECT_TRUE(TimeUnitSeconds("ms", s));
  EXPECT_EQ(s, 1e-3);
  EXPECT_TRUE(TimeUnitSeconds("ns", s));
  EXPECT_EQ(s, 1e-9);
  EXPECT_FALSE(TimeUnitSeconds("h", s));
}

}  // namespace
}  // namespace armsim::sim
