// The CSV number writers (sim/io/csv_format.h): the shortest form reads back bit-exactly,
// non-finite values as nan/inf/-inf, fixed decimals with round-half-up on the magnitude (no
// "-0" for values that round to zero), the fall-back to the shortest form for large values, and
// quaternions written with w >= 0.
#include "sim/io/csv_format.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>

namespace armsim::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Shortest(double x) {
  char buf[256];
  const char* end = WriteShortest(buf, x);
  return std::string(static_cast<const char*>(buf), end);
}

std::string Fixed(double x, int decimals) {
  char buf[256];
  const char* end = WriteFixed(buf, x, decimals);
  return std::string(static_cast<const char*>(buf), end);
}

std::string Quat(const Eigen::Quaterniond& q) {
  char buf[256];
  const char* end = WriteQuatWxyz(buf, q);
  return std::string(static_cast<const char*>(buf), end);
}

std::uint64_t Bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// ---- WriteShortest ----

TEST(WriteShortestTest, ClosedFormValues) {
  EXPECT_EQ(Shortest(0.1), "0.1");
  EXPECT_EQ(Shortest(1e-300), "1e-300");
  EXPECT_EQ(Shortest(-2.5), "-2.5");
  EXPECT_EQ(Shortest(0.0), "0");
  EXPECT_EQ(Shortest(-0.0), "-0");
  EXPECT_EQ(Shortest(1.0), "1");
  EXPECT_EQ(Shortest(100.0), "100");
}

TEST(WriteShortestTest, ReadsBackBitExactly) {
  const double values[] = {0.1,
                           1e-300,
                           -2.5,
                           1.0 / 3.0,
                           -0.0,
                           0.04,
                           2.0 / 7.0 * 1e10,
                           std::numeric_limits<double>::max(),
                           -std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::min(),  // smallest normal
                           -std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::denorm_min(),
                           -std::numeric_limits<double>::denorm_min(),
                           9.80665,
                           123456789.123456789};
  for (const double x : values) {
    const std::string text = Shortest(x);
    char* parse_end = nullptr;
    const double back = std::strtod(text.c_str(), &parse_end);
    EXPECT_EQ(parse_end, text.c_str() + text.size()) << text;
    EXPECT_EQ(Bits(back), Bits(x)) << text;
    EXPECT_LE(text.size(), kMaxCsvField) << text;
  }
}

TEST(WriteShortestTest, NonFinite) {
  EXPECT_EQ(Shortest(kNaN), "nan");
  EXPECT_EQ(Shortest(kInf), "inf");
  EXPECT_EQ(Shortest(-kInf), "-inf");
}

TEST(WriteNonFiniteTest, Texts) {
  char buf[256];
  EXPECT_EQ(std::string(buf, WriteNonFinite(buf, kNaN)), "nan");
  EXPECT_EQ(std::string(buf, WriteNonFinite(buf, kInf)), "inf");
  EXPECT_EQ(std::string(buf, WriteNonFinite(buf, -kInf)), "-inf");
}

TEST(WriteTextTest, CopiesAndReturnsTheEnd) {
  char buf[256];
  char* end = WriteText(buf, "t_s,");
  end = WriteText(end, "");
  end = WriteText(end, "qw");
  EXPECT_EQ(std::string(buf, end), "t_s,qw");
}

TEST(WritersTest, AppendAtTheReturnedEnd) {
  char buf[256];
  char* p = WriteShortest(buf, 0.5);
  *p++ = ',';
  p = WriteFixed(p, 2.0, 3);
  *p++ = ',';
  p = WriteNonFinite(p, kNaN);
  EXPECT_EQ(std::string(buf, p), "0.5,2.000,nan");
}

// ---- WriteFixed ----

TEST(WriteFixedTest, ZeroDecimalsHasNoPoint) {
  EXPECT_EQ(Fixed(42.0, 0), "42");
  EXPECT_EQ(Fixed(0.0, 0), "0");
  EXPECT_EQ(Fixed(7.0, 0), "7");
  EXPECT_EQ(Fixed(-7.0, 0), "-7");
}

TEST(WriteFixedTest, ZeroDecimalsRoundsHalfUpOnTheMagnitude) {
  EXPECT_EQ(Fixed(0.5, 0), "1");
  EXPECT_EQ(Fixed(2.5, 0), "3");  // not to even
  EXPECT_EQ(Fixed(9.5, 0), "10");
  EXPECT_EQ(Fixed(-2.5, 0), "-3");
  EXPECT_EQ(Fixed(2.4999, 0), "2");
}

TEST(WriteFixedTest, SixDecimals) {
  EXPECT_EQ(Fixed(1.0, 6), "1.000000");
  EXPECT_EQ(Fixed(0.25, 6), "0.250000");
  EXPECT_EQ(Fixed(1.23456789, 6), "1.234568");
  EXPECT_EQ(Fixed(-1.23456789, 6), "-1.234568");
  EXPECT_EQ(Fixed(0.0000005, 6), "0.000001");  // 5e-7 · 1e6 is exactly 0.5: rounds up
  EXPECT_EQ(Fixed(-0.0000005, 6), "-0.000001");
  EXPECT_EQ(Fixed(0.0000015, 6), "0.000002");
  EXPECT_EQ(Fixed(0.9999995, 6), "1.000000");  // the carry reaches the whole part
  EXPECT_EQ(Fixed(99999.99999999, 6), "100000.000000");
  EXPECT_EQ(Fixed(123456789.125, 6), "123456789.125000");
}

TEST(WriteFixedTest, NineDecimals) {
  EXPECT_EQ(Fixed(0.70710678118654757, 9), "0.707106781");
  EXPECT_EQ(Fixed(-0.70710678118654757, 9), "-0.707106781");
  EXPECT_EQ(Fixed(0.1234567895, 9), "0.123456790");
  EXPECT_EQ(Fixed(5e-10, 9), "0.000000001");
  EXPECT_EQ(Fixed(1e-10, 9), "0.000000000");
  EXPECT_EQ(Fixed(3.0, 9), "3.000000000");
}

TEST(WriteFixedTest, TenDecimals) { EXPECT_EQ(Fixed(0.5, 10), "0.5000000000"); }

TEST(WriteFixedTest, ValuesThatRoundToZeroHaveNoMinus) {
  EXPECT_EQ(Fixed(-0.0, 6), "0.000000");
  EXPECT_EQ(Fixed(-4e-7, 6), "0.000000");
  EXPECT_EQ(Fixed(-1e-300, 9), "0.000000000");
  EXPECT_EQ(Fixed(-0.4, 0), "0");
  EXPECT_EQ(Fixed(-0.0, 0), "0");
}

TEST(WriteFixedTest, NonFinite) {
  EXPECT_EQ(Fixed(kNaN, 6), "nan");
  EXPECT_EQ(Fixed(kInf, 9), "inf");
  EXPECT_EQ(Fixed(-kInf, 0), "-inf");
}

TEST(WriteFixedTest, LargeValuesFallBackToTheShortestForm) {
  // |x|·10^6 = 1.2345678905e15 ≥ 1e15
  EXPECT_EQ(Fixed(1234567890.5, 6), "1234567890.5");
  EXPECT_EQ(Fixed(1234567890.5, 6), Shortest(1234567890.5));
  EXPECT_EQ(Fixed(-1234567890.5, 6), "-1234567890.5");
  // exactly 1e15 is not below the bound
  EXPECT_EQ(Fixed(1e15, 0), "1e+15");
  EXPECT_EQ(Fixed(1e9, 6), "1e+09");  // shortest: scientific beats "1000000000"
  EXPECT_EQ(Fixed(1e300, 9), "1e+300");
  // just below: fixed
  EXPECT_EQ(Fixed(999999999.5, 6), "999999999.500000");
}

TEST(WriteFixedTest, NoOutputLongerThanTheLimit) {
  for (const double x : {-99999999.999999, -999999999.5, -1234567890.5, -1e300,
                         -std::numeric_limits<double>::min(), -kInf, kNaN}) {
    for (const int d : {0, 6, 9, 10}) EXPECT_LE(Fixed(x, d).size(), kMaxCsvField) << x << " " << d;
  }
}

// ---- WriteQuatWxyz ----

TEST(WriteQuatWxyzTest, IdentityScalarFirstNineDecimals) {
  EXPECT_EQ(Quat(Eigen::Quaterniond::Identity()),
            ",1.000000000,0.000000000,0.000000000,0.000000000");
}

TEST(WriteQuatWxyzTest, KeepsAPositiveW) {
  EXPECT_EQ(Quat(Eigen::Quaterniond(0.5, -0.5, 0.5, -0.5)),
            ",0.500000000,-0.500000000,0.500000000,-0.500000000");
}

TEST(WriteQuatWxyzTest, FlipsTheSignSoThatWIsNonNegative) {
  // q and −q are the same rotation
  EXPECT_EQ(Quat(Eigen::Quaterniond(-0.5, 0.5, -0.5, 0.5)),
            ",0.500000000,-0.500000000,0.500000000,-0.500000000");
  const double h = 0.70710678118654757;
  EXPECT_EQ(Quat(Eigen::Quaterniond(-h, 0.0, 0.0, h)),
            ",0.707106781,0.000000000,0.000000000,-0.707106781");
}

TEST(WriteQuatWxyzTest, FlippedZerosHaveNoMinus) {
  // −1 · 0 is −0: written as 0
  EXPECT_EQ(Quat(Eigen::Quaterniond(-1.0, 0.0, 0.0, 0.0)),
            ",1.000000000,0.000000000,0.000000000,0.000000000");
}

TEST(WriteQuatWxyzTest, ZeroWIsNotFlipped) {
  EXPECT_EQ(Quat(Eigen::Quaterniond(0.0, -1.0, 0.0, 0.0)),
            ",0.000000000,-1.000000000,0.000000000,0.000000000");
}

TEST(WriteQuatWxyzTest, NaNQuaternion) {
  EXPECT_EQ(Quat(Eigen::Quaterniond(kNaN, kNaN, kNaN, kNaN)), ",nan,nan,nan,nan");
}

TEST(WriteQuatWxyzTest, WithinItsBudget) {
  // four fields and their commas, as the writers reserve (kMaxCsvField + 1 each)
  const std::string s = Quat(Eigen::Quaterniond(-0.1, -0.2, -0.3, -0.9));
  EXPECT_EQ(s, ",0.100000000,0.200000000,0.300000000,0.900000000");
  EXPECT_LE(s.size(), 4 * (kMaxCsvField + 1));
}

}  // namespace
}  // namespace armsim::sim
