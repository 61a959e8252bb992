#include "render/figure.h"

#include <gtest/gtest.h>

#include <cmath>

namespace armsim::render {
namespace {

TEST(FigureTest, NiceRangeHasRoundEndsAndSteps) {
  NiceAxis a = NiceRange(0.0, 23.0, 5);
  EXPECT_DOUBLE_EQ(a.lo, 0.0);
  EXPECT_DOUBLE_EQ(a.hi, 25.0);
  EXPECT_DOUBLE_EQ(a.step, 5.0);
  EXPECT_EQ(a.gridsize, 6);
  a = NiceRange(0.0, 0.137, 4);
  EXPECT_NEAR(a.step, 0.05, 1e-12);
  EXPECT_NEAR(a.hi, 0.15, 1e-12);
  EXPECT_EQ(a.gridsize, 4);
  a = NiceRange(-7.3, 7.3, 5);
  EXPECT_LE(a.lo, -7.3);
  EXPECT_GE(a.hi, 7.3);
  EXPECT_NEAR(std::remainder(a.lo, a.step), 0.0, 1e-9);
  // degenerate ranges still give a usable axis
  a = NiceRange(2.0, 2.0, 5);
  EXPECT_LT(a.lo, a.hi);
}

TEST(FigureTest, LongSeriesKeepTheirPeaks) {
  auto fig = MakeFigure();
  std::vector<double> x(5000), y(5000, 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.01 * i;
  y[3217] = 42.0;  // one spike
  y[100] = std::nan("");
  const int n = SetFigureLine(*fig, 0, x, y, "spiky", {1, 0, 0});
  EXPECT_LE(n, mjMAXLINEPNT);
  EXPECT_EQ(fig->linepnt[0], n);
  float top = 0.0f, last_x = -1.0f;
  for (int i = 0; i < n; ++i) {
    top = std::max(top, fig->linedata[0][2 * i + 1]);
    EXPECT_GE(fig->linedata[0][2 * i], last_x);  // time order kept
    last_x = fig->linedata[0][2 * i];
  }
  EXPECT_FLOAT_EQ(top, 42.0f);
  EXPECT_STREQ(fig->linename[0], "spiky");
}

TEST(FigureTest, ShortSeriesAreCopiedAsIs) {
  auto fig = MakeFigure();
  const int n = SetFigureLine(*fig, 3, {0, 1, 2}, {5, 6, 7}, "a", {0, 1, 0});
  EXPECT_EQ(n, 3);
  EXPECT_FLOAT_EQ(fig->linedata[3][5], 7.0f);
}

}  // namespace
}  // namespace armsim::render
