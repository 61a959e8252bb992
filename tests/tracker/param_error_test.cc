// ParamError (tracker/param_error.h): the one what() format "<Params>.<field> <requirement>
// (got <value>)", Within() and leaf() for nested fields, and each ParamCheck check's accepted
// values, rejected values and requirement text, Nested() included.
#include "tracker/param_error.h"

#include <gtest/gtest.h>

#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace armsim::tracker {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The ParamError `f` throws (a failure, and a default one, when it throws none).
template <typename F>
ParamError Thrown(F&& f) {
  try {
    f();
  } catch (const ParamError& e) {
    return e;
  }
  ADD_FAILURE() << "no ParamError thrown";
  return ParamError("none", "none", "none");
}

// A small member struct and one that holds two of them, validated the way the library's
// `…Params::Validate()` are.
struct InnerParams {
  double noise_rad = 0.1;
  void Validate() const {
    const ParamCheck check("InnerParams");
    check.Positive("noise_rad", noise_rad);
  }
};

struct OuterParams {
  InnerParams upper, fore;
  int count = 3;
  void Validate() const {
    const ParamCheck check("OuterParams");
    check.Nested("upper", upper);
    check.Nested("fore", fore);
    check.AtLeast("count", count, 1);
  }
};

struct RootParams {
  OuterParams arm;
  void Validate() const {
    const ParamCheck check("RootParams");
    check.Nested("arm", arm);
  }
};

// ---- ParamError itself ----

TEST(ParamErrorTest, WhatWithGot) {
  const ParamError e("QuatFilterParams", "mag_norm_tol", "must be in (0, 1)", 1.5);
  EXPECT_STREQ(e.what(), "QuatFilterParams.mag_norm_tol must be in (0, 1) (got 1.5)");
  EXPECT_EQ(e.params(), "QuatFilterParams");
  EXPECT_EQ(e.field(), "mag_norm_tol");
  EXPECT_EQ(e.requirement(), "must be in (0, 1)");
  ASSERT_TRUE(e.got().has_value());
  EXPECT_EQ(*e.got(), 1.5);
}

TEST(ParamErrorTest, WhatWithoutGot) {
  const ParamError e("EulerKfParams", "heading", "must be kPaper or kTiltCompensated");
  EXPECT_STREQ(e.what(), "EulerKfParams.heading must be kPaper or kTiltCompensated");
  EXPECT_FALSE(e.got().has_value());
}

TEST(ParamErrorTest, GotZeroNegativeAndNonFiniteAreQuoted) {
  EXPECT_STREQ(ParamError("P", "f", "must be > 0", 0.0).what(), "P.f must be > 0 (got 0)");
  EXPECT_STREQ(ParamError("P", "f", "must be > 0", -1.0).what(), "P.f must be > 0 (got -1)");
  EXPECT_STREQ(ParamError("P", "f", "must be finite", kInf).what(), "P.f must be finite (got inf)");
  EXPECT_STREQ(ParamError("P", "f", "must be > 0", kNaN).what(), "P.f must be > 0 (got nan)");
}

TEST(ParamErrorTest, GotKeepsTheExactValueWhileWhatRoundsIt) {
  // the message quotes 6 significant digits (an ostream's default); got() is the value itself
  const double value = 0.12345678901;
  const ParamError e("P", "f", "must be in [0, 0.1]", value);
  EXPECT_STREQ(e.what(), "P.f must be in [0, 0.1] (got 0.123457)");
  EXPECT_EQ(*e.got(), value);
}

TEST(ParamErrorTest, IsAnInvalidArgument) {
  bool caught = false;
  try {
    throw ParamError("P", "f", "must be > 0", 0.0);
  } catch (const std::invalid_argument& e) {
    caught = true;
    EXPECT_STREQ(e.what(), "P.f must be > 0 (got 0)");
  }
  EXPECT_TRUE(caught);
}

TEST(ParamErrorTest, WithinPrefixesTheMemberAndTakesTheOuterName) {
  const ParamError inner("EulerKfParams", "tilt_noise_rad", "must be > 0", 0.0);
  const ParamError outer = inner.Within("ArmTrackerParams", "upper");
  EXPECT_EQ(outer.params(), "ArmTrackerParams");
  EXPECT_EQ(outer.field(), "upper.tilt_noise_rad");
  EXPECT_EQ(outer.requirement(), "must be > 0");
  ASSERT_TRUE(outer.got().has_value());
  EXPECT_EQ(*outer.got(), 0.0);
  EXPECT_STREQ(outer.what(), "ArmTrackerParams.upper.tilt_noise_rad must be > 0 (got 0)");
  // the original is unchanged
  EXPECT_EQ(inner.field(), "tilt_noise_rad");
  EXPECT_STREQ(inner.what(), "EulerKfParams.tilt_noise_rad must be > 0 (got 0)");
}

TEST(ParamErrorTest, WithinTwiceBuildsTheDottedPath) {
  const ParamError e = ParamError("A", "x", "must be finite").Within("B", "b").Within("C", "c");
  EXPECT_EQ(e.params(), "C");
  EXPECT_EQ(e.field(), "c.b.x");
  EXPECT_STREQ(e.what(), "C.c.b.x must be finite");
  EXPECT_FALSE(e.got().has_value());
}

TEST(ParamErrorTest, LeafIsTheLastComponent) {
  EXPECT_EQ(ParamError("P", "tilt_noise_rad", "r").leaf(), "tilt_noise_rad");
  EXPECT_EQ(ParamError("P", "upper.tilt_noise_rad", "r").leaf(), "tilt_noise_rad");
  EXPECT_EQ(ParamError("P", "a.b.c", "r").leaf(), "c");
}

// ---- ParamCheck ----

TEST(ParamCheckTest, RequireThrowsOnlyWhenNotOk) {
  const ParamCheck check("P");
  EXPECT_NO_THROW(check.Require(true, "f", "must hold", 2.0));
  const ParamError e = Thrown([&] { check.Require(false, "f", "must hold", 2.0); });
  EXPECT_STREQ(e.what(), "P.f must hold (got 2)");
  const ParamError bare = Thrown([&] { check.Require(false, "g", "must hold"); });
  EXPECT_STREQ(bare.what(), "P.g must hold");
  EXPECT_FALSE(bare.got().has_value());
}

TEST(ParamCheckTest, PositiveAcceptsFinitePositiveValues) {
  const ParamCheck check("P");
  EXPECT_NO_THROW(check.Positive("f", 1e-300));
  EXPECT_NO_THROW(check.Positive("f", 1.0));
  EXPECT_NO_THROW(check.Positive("f", 1e300));
}

TEST(ParamCheckTest, PositiveRejectsZeroNegativeNaNAndInfinity) {
  const ParamCheck check("P");
  const ParamError zero = Thrown([&] { check.Positive("f", 0.0); });
  EXPECT_EQ(zero.requirement(), "must be > 0");
  EXPECT_STREQ(zero.what(), "P.f must be > 0 (got 0)");
  const ParamError negative = Thrown([&] { check.Positive("f", -1.0); });
  EXPECT_EQ(negative.requirement(), "must be > 0");
  EXPECT_STREQ(negative.what(), "P.f must be > 0 (got -1)");
  const ParamError nan = Thrown([&] { check.Positive("f", kNaN); });
  EXPECT_EQ(nan.requirement(), "must be > 0");
  EXPECT_STREQ(nan.what(), "P.f must be > 0 (got nan)");
  // +inf is > 0: it fails the finiteness check instead
  const ParamError inf = Thrown([&] { check.Positive("f", kInf); });
  EXPECT_EQ(inf.requirement(), "must be finite");
  EXPECT_STREQ(inf.what(), "P.f must be finite (got inf)");
  const ParamError minus_inf = Thrown([&] { check.Positive("f", -kInf); });
  EXPECT_EQ(minus_inf.requirement(), "must be > 0");
}

TEST(ParamCheckTest, NonNegativeAcceptsZero) {
  const ParamCheck check("P");
  EXPECT_NO_THROW(check.NonNegative("f", 0.0));
  EXPECT_NO_THROW(check.NonNegative("f", -0.0));
  EXPECT_NO_THROW(check.NonNegative("f", 3.0));
  const ParamError negative = Thrown([&] { check.NonNegative("f", -1e-300); });
  EXPECT_EQ(negative.requirement(), "must be >= 0");
  EXPECT_EQ(negative.field(), "f");
  EXPECT_EQ(*negative.got(), -1e-300);
  EXPECT_EQ(Thrown([&] { check.NonNegative("f", kNaN); }).requirement(), "must be >= 0");
  EXPECT_EQ(Thrown([&] { check.NonNegative("f", kInf); }).requirement(), "must be finite");
  EXPECT_EQ(Thrown([&] { check.NonNegative("f", -kInf); }).requirement(), "must be >= 0");
}

TEST(ParamCheckTest, FiniteRejectsNaNAndBothInfinities) {
  const ParamCheck check("P");
  EXPECT_NO_THROW(check.Finite("f", 0.0));
  EXPECT_NO_THROW(check.Finite("f", -1e300));
  for (const double bad : {kNaN, kInf, -kInf}) {
    const ParamError e = Thrown([&] { check.Finite("f", bad); });
    EXPECT_EQ(e.requirement(), "must be finite") << bad;
    EXPECT_EQ(e.params(), "P");
  }
  EXPECT_STREQ(Thrown([&] { check.Finite("f", -kInf); }).what(), "P.f must be finite (got -inf)");
}

TEST(ParamCheckTest, NotNaNAcceptsInfinitiesAndQuotesNoValue) {
  const ParamCheck check("P");
  EXPECT_NO_THROW(check.NotNaN("f", kInf));
  EXPECT_NO_THROW(check.NotNaN("f", -kInf));
  EXPECT_NO_THROW(check.NotNaN("f", -2.0));
  const ParamError e = Thrown([&] { check.NotNaN("f", kNaN); });
  EXPECT_EQ(e.requirement(), "must not be NaN");
  EXPECT_FALSE(e.got().has_value());
  EXPECT_STREQ(e.what(), "P.f must not be NaN");
}

TEST(ParamCheckTest, InOpenExcludesBothBounds) {
  const ParamCheck check("QuatFilterParams");
  EXPECT_NO_THROW(check.InOpen("mag_norm_tol", 0.5, 0.0, 1.0, "(0, 1)"));
  EXPECT_NO_THROW(check.InOpen("mag_norm_tol", 1e-12, 0.0, 1.0, "(0, 1)"));
  for (const double bad : {0.0, 1.0, -0.1, 1.5, kNaN}) {
    const ParamError e = Thrown([&] { check.InOpen("mag_norm_tol", bad, 0.0, 1.0, "(0, 1)"); });
    EXPECT_EQ(e.requirement(), "must be in (0, 1)") << bad;
  }
  EXPECT_STREQ(Thrown([&] { check.InOpen("mag_norm_tol", 1.5, 0.0, 1.0, "(0, 1)"); }).what(),
               "QuatFilterParams.mag_norm_tol must be in (0, 1) (got 1.5)");
}

TEST(ParamCheckTest, InClosedIncludesBothBounds) {
  const ParamCheck check("P");
  EXPECT_NO_THROW(check.InClosed("f", 0.0, 0.0, 10.0, "[0, 10] s"));
  EXPECT_NO_THROW(check.InClosed("f", 10.0, 0.0, 10.0, "[0, 10] s"));
  EXPECT_NO_THROW(check.InClosed("f", 5.0, 0.0, 10.0, "[0, 10] s"));
  for (const double bad : {-1e-12, 10.000001, kNaN, kInf}) {
    const ParamError e = Thrown([&] { check.InClosed("f", bad, 0.0, 10.0, "[0, 10] s"); });
    EXPECT_EQ(e.requirement(), "must be in [0, 10] s") << bad;
  }
  EXPECT_STREQ(Thrown([&] { check.InClosed("f", 11.0, 0.0, 10.0, "[0, 10] s"); }).what(),
               "P.f must be in [0, 10] s (got 11)");
}

TEST(ParamCheckTest, AtLeastForCounts) {
  const ParamCheck check("SampleHealthParams");
  EXPECT_NO_THROW(check.AtLeast("frozen_samples", 2, 2));
  EXPECT_NO_THROW(check.AtLeast("frozen_samples", 100, 2));
  const ParamError e = Thrown([&] { check.AtLeast("frozen_samples", 1, 2); });
  EXPECT_EQ(e.requirement(), "must be >= 2");
  ASSERT_TRUE(e.got().has_value());
  EXPECT_EQ(*e.got(), 1.0);
  EXPECT_STREQ(e.what(), "SampleHealthParams.frozen_samples must be >= 2 (got 1)");
  EXPECT_EQ(Thrown([&] { check.AtLeast("n", -5, -3); }).requirement(), "must be >= -3");
}

TEST(ParamCheckTest, NestedRethrowsAsTheOuterStructsField) {
  OuterParams p;
  EXPECT_NO_THROW(p.Validate());
  p.fore.noise_rad = 0.0;
  const ParamError e = Thrown([&] { p.Validate(); });
  EXPECT_EQ(e.params(), "OuterParams");
  EXPECT_EQ(e.field(), "fore.noise_rad");
  EXPECT_EQ(e.leaf(), "noise_rad");
  EXPECT_EQ(e.requirement(), "must be > 0");
  EXPECT_STREQ(e.what(), "OuterParams.fore.noise_rad must be > 0 (got 0)");
}

TEST(ParamCheckTest, NestedReportsTheFirstFailingMember) {
  OuterParams p;
  p.upper.noise_rad = -1.0;
  p.fore.noise_rad = 0.0;
  p.count = 0;
  EXPECT_EQ(Thrown([&] { p.Validate(); }).field(), "upper.noise_rad");
  p.upper.noise_rad = p.fore.noise_rad = 0.1;
  const ParamError own = Thrown([&] { p.Validate(); });
  EXPECT_EQ(own.field(), "count");  // the outer struct's own field: no prefix
  EXPECT_STREQ(own.what(), "OuterParams.count must be >= 1 (got 0)");
}

TEST(ParamCheckTest, NestedTwiceIsAPathFromTheOutermost) {
  RootParams p;
  EXPECT_NO_THROW(p.Validate());
  p.arm.upper.noise_rad = kInf;
  const ParamError e = Thrown([&] { p.Validate(); });
  EXPECT_EQ(e.params(), "RootParams");
  EXPECT_EQ(e.field(), "arm.upper.noise_rad");
  EXPECT_EQ(e.leaf(), "noise_rad");
  EXPECT_STREQ(e.what(), "RootParams.arm.upper.noise_rad must be finite (got inf)");
}

}  // namespace
}  // namespace armsim::tracker
