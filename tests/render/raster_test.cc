#include "render/raster.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/gl_context.h"  // RenderError

namespace armsim::render {
namespace {

using Pixel = std::array<std::uint8_t, 3>;

constexpr Rgb kWhite{1.0f, 1.0f, 1.0f};
constexpr Pixel kWhite8{255, 255, 255};
// 0.2, 0.4, 0.8 → 8-bit levels 51, 102, 204 (round(255 · c))
constexpr Rgb kBlue{0.2f, 0.4f, 0.8f};
constexpr Pixel kBlue8{51, 102, 204};
// antialiased edges: the coverage is quantised to 1/255 and each channel rounded once
constexpr int kEdgeTolLevels = 1;

std::string Describe(const Pixel& p) {
  return "(" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " + std::to_string(p[2]) +
         ")";
}

/// Every pixel of the image outside [left, right) × [bottom, top) equals `outside`.
int CountChangedOutside(const Raster& r, int left, int bottom, int right, int top,
                        const Pixel& outside) {
  int n = 0;
  for (int j = 0; j < r.height(); ++j)
    for (int i = 0; i < r.width(); ++i)
      if ((i < left || i >= right || j < bottom || j >= top) && r.At(i, j) != outside) ++n;
  return n;
}

TEST(RasterTest, StartsFilledAndStoresTheTopRowFirst) {
  Raster r(4, 3, kBlue);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i) EXPECT_EQ(r.At(i, j), kBlue8) << i << ", " << j;
  ASSERT_EQ(r.rgb().size(), 4u * 3u * 3u);
  // the bottom row (j = 0) is the last in memory, as WritePng wants the rows from the top
  r.FillRect(0, 0, 4, 1, kWhite);
  for (std::size_t b = 0; b < r.rgb().size(); ++b)
    EXPECT_EQ(r.rgb()[b], b >= 2 * 4 * 3 ? 255 : kBlue8[b % 3]) << "byte " << b;
  EXPECT_EQ(r.data(), r.rgb().data());
  EXPECT_EQ(r.At(-1, 0), (Pixel{0, 0, 0}));  // outside: no pixel
  EXPECT_THROW(Raster(0, 3), std::invalid_argument);
  EXPECT_THROW(Raster(3, -1), std::invalid_argument);
}

TEST(RasterTest, OpaqueRectangleCoversItsHalfOpenPixelsExactly) {
  Raster r(20, 10);
  r.FillRect(3, 2, 8, 6, kBlue);
  for (int j = 0; j < 10; ++j) {
    for (int i = 0; i < 20; ++i) {
      const bool inside = i >= 3 && i < 8 && j >= 2 && j < 6;
      EXPECT_EQ(r.At(i, j), inside ? kBlue8 : kWhite8) << i << ", " << j;
    }
  }
  // empty and reversed rectangles draw nothing
  r.FillRect(10, 2, 10, 6, kBlue);
  r.FillRect(15, 6, 12, 2, kBlue);
  EXPECT_EQ(CountChangedOutside(r, 3, 2, 8, 6, kWhite8), 0);
}

TEST(RasterTest, TranslucentRectangleBlendsSourceOver) {
  // each channel: round(dst + alpha · (src − dst)), src the colour's 8-bit level
  Raster r(10, 10);
  r.FillRect(0, 0, 10, 10, Rgb{0.0f, 0.0f, 0.0f}, 0.28f);  // 255 − 0.28 · 255 = 183.6
  EXPECT_EQ(r.At(5, 5), (Pixel{184, 184, 184}));
  r.FillRect(0, 0, 5, 10, Rgb{0.0f, 0.0f, 0.0f}, 0.28f);  // 184 · 0.72 = 132.48
  EXPECT_EQ(r.At(2, 5), (Pixel{132, 132, 132}));
  EXPECT_EQ(r.At(7, 5), (Pixel{184, 184, 184}));

  Raster c(4, 4, Rgb{200.0f / 255, 100.0f / 255, 40.0f / 255});
  // src levels 0, 153, 255 at 0.25: 200 − 50 = 150; 100 + 13.25 = 113.25; 40 + 53.75 = 93.75
  c.FillRect(0, 0, 4, 4, Rgb{0.0f, 0.6f, 1.0f}, 0.25f);
  EXPECT_EQ(c.At(1, 1), (Pixel{150, 113, 94}));
  // opacity 1 (or more) writes the colour, 0 (or NaN) nothing
  c.FillRect(0, 0, 2, 4, kBlue, 1.5f);
  EXPECT_EQ(c.At(1, 1), kBlue8);
  c.FillRect(0, 0, 4, 4, kWhite, 0.0f);
  c.FillRect(0, 0, 4, 4, kWhite, std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(c.At(1, 1), kBlue8);
  EXPECT_EQ(c.At(3, 1), (Pixel{150, 113, 94}));
}

/// Distance from (px, py) to the polyline through pts.
double DistanceTo(const std::vector<std::array<double, 2>>& pts, double px, double py) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    const double ax = pts[k][0], ay = pts[k][1], bx = pts[k + 1][0], by = pts[k + 1][1];
    const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
    const double t =
        len2 > 0.0 ? std::clamp(((px - ax) * dx + (py - ay) * dy) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(px - ax - t * dx, py - ay - t * dy));
  }
  return best;
}

/// Draws the polyline in kBlue on white and checks every pixel against its distance d from the
/// line (pixel centres): d ≤ width/2 − 0.5 is the colour exactly, d ≥ width/2 + 0.5 untouched,
/// in between the colour blended once by the covered fraction width/2 + 0.5 − d. Returns the
/// number of exact pixels.
int CheckLine(std::vector<std::array<double, 2>> pts, double width_px) {
  Raster r(60, 40);
  std::vector<double> x, y;
  for (const auto& p : pts) x.push_back(p[0]), y.push_back(p[1]);
  r.Polyline(x, y, width_px, kBlue);
  if (pts.size() == 1) pts.push_back(pts.front());
  int exact = 0;
  for (int j = 0; j < r.height(); ++j) {
    for (int i = 0; i < r.width(); ++i) {
      const double d = DistanceTo(pts, i + 0.5, j + 0.5);
      const double cover = std::clamp(0.5 * width_px + 0.5 - d, 0.0, 1.0);
      const Pixel got = r.At(i, j);
      for (int ch = 0; ch < 3; ++ch) {
        const double want = 255.0 + cover * (kBlue8[ch] - 255.0);
        EXPECT_LE(std::abs(got[ch] - want), kEdgeTolLevels + 0.5)
            << "pixel " << i << ", " << j << " at " << d << " px from the line: " << Describe(got);
      }
      exact += got == kBlue8;
    }
  }
  return exact;
}

TEST(RasterTest, HorizontalLineCoversItsRowsWithExactCentre) {
  // 3 px wide along the centres of rows 9 … 11, x from 5.5 to 30.5: rows 9 … 11 exact over
  // columns 5 … 30 (the round ends add the centre row's columns 4 and 31)
  EXPECT_EQ(CheckLine({{5.5, 10.5}, {30.5, 10.5}}, 3.0), 3 * 26 + 2);
  Raster r(60, 40);
  r.Polyline({5.5, 30.5}, {10.5, 10.5}, 3.0, kBlue);
  for (int i = 5; i <= 30; ++i) {
    for (int j : {9, 10, 11}) EXPECT_EQ(r.At(i, j), kBlue8) << i << ", " << j;
    for (int j : {7, 8, 12, 13}) EXPECT_EQ(r.At(i, j), kWhite8) << i << ", " << j;
  }
}

TEST(RasterTest, VerticalLineCoversItsColumnsWithExactCentre) {
  // 3 px wide on the edge between columns 19 and 20: both exact, their neighbours half covered
  EXPECT_EQ(CheckLine({{20.0, 5.5}, {20.0, 25.5}}, 3.0), 2 * 21);
  Raster r(60, 40);
  r.Polyline({20.0, 20.0}, {5.5, 25.5}, 3.0, kBlue);
  for (int j = 5; j <= 25; ++j) {
    EXPECT_EQ(r.At(19, j), kBlue8);
    EXPECT_EQ(r.At(20, j), kBlue8);
    // coverage 0.5 → 128 / 255 of the way from white: (255 · 127 + level · 128 + 127) / 255
    EXPECT_EQ(r.At(18, j), (Pixel{153, 178, 229})) << Describe(r.At(18, j));
    EXPECT_EQ(r.At(21, j), (Pixel{153, 178, 229})) << Describe(r.At(21, j));
    EXPECT_EQ(r.At(17, j), kWhite8);
    EXPECT_EQ(r.At(22, j), kWhite8);
  }
}

TEST(RasterTest, DiagonalLineHasAnExactPixelInEveryColumn) {
  const int exact = CheckLine({{5.5, 5.5}, {35.5, 35.5}}, 2.0);
  EXPECT_GE(exact, 31);
  Raster r(60, 40);
  r.Polyline({5.5, 35.5}, {5.5, 35.5}, 2.0, kBlue);
  for (int i = 5; i <= 35; ++i) EXPECT_EQ(r.At(i, i), kBlue8) << "on the diagonal at " << i;
  EXPECT_EQ(r.At(30, 10), kWhite8);
}

TEST(RasterTest, JointsAreBlendedOnceAndDotsAreRound) {
  // a sharp V and a zigzag: where segments overlap, each pixel still shows one blend of the
  // nearest segment's coverage (CheckLine), not a darker double one
  CheckLine({{5.0, 30.0}, {20.0, 5.0}, {35.0, 30.0}}, 2.5);
  CheckLine({{5.0, 10.0}, {15.0, 20.0}, {25.0, 10.0}, {35.0, 20.0}, {45.0, 10.0}}, 4.0);
  // one point: a round dot of the line's width
  EXPECT_GT(CheckLine({{30.5, 20.5}}, 5.0), 9);
  // non-finite points are skipped: the line joins its neighbours
  Raster r(60, 40);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.Polyline({5.5, nan, 30.5}, {10.5, 3.0, 10.5}, 3.0, kBlue);
  EXPECT_EQ(r.At(18, 10), kBlue8);
  EXPECT_EQ(r.At(18, 3), kWhite8);
}

TEST(RasterTest, DrawingIsClippedToTheClipRectangle) {
  Raster r(50, 40);
  r.SetClip(10, 5, 30, 25);
  r.FillRect(-100, -100, 1000, 1000, kBlue);
  r.Polyline({-50.0, 100.0}, {-20.0, 60.0}, 6.0, Rgb{1.0f, 0.0f, 0.0f});
  EXPECT_EQ(CountChangedOutside(r, 10, 5, 30, 25, kWhite8), 0);
  EXPECT_EQ(r.At(10, 5), kBlue8);
  EXPECT_EQ(r.At(29, 24), (Pixel{255, 0, 0})) << "the line crosses the clip's top right corner";
  // a clip rectangle is kept within the image, and one off the image draws nothing
  r.ResetClip();
  r.SetClip(-10, -10, 5, 5);
  r.FillRect(0, 0, 50, 40, kWhite);
  EXPECT_EQ(r.At(4, 4), kWhite8);
  EXPECT_EQ(r.At(10, 5), kBlue8);
  r.SetClip(100, 100, 200, 200);
  r.FillRect(0, 0, 50, 40, kWhite);
  r.Polyline({0.0, 50.0}, {0.0, 40.0}, 3.0, kWhite);
  EXPECT_EQ(r.At(10, 5), kBlue8);
}

TEST(RasterTest, ShapesAcrossTheImageEdgesStayInside) {
  // every edge and corner crossed (an out-of-bounds write would also show under ASan:
  // `make test-asan`); the pixels just inside each edge are drawn
  Raster r(30, 20);
  // the text first: the checks below look at the shapes' pixels
  Font font(12);
  font.Draw(r, -7, -6, "Edge", Rgb{0.0f, 0.0f, 0.0f});
  font.Draw(r, 25, 15, "Edge", Rgb{0.0f, 0.0f, 0.0f});
  font.Draw(r, -100000, 100000, "far away", Rgb{0.0f, 0.0f, 0.0f});
  r.FillRect(-5, -5, 3, 3, kBlue);
  r.FillRect(27, 17, 40, 40, kBlue);
  r.FillRect(-1000000, 8, 1000000, 9, kBlue);
  r.Polyline({-10.0, 40.0}, {15.0, 15.0}, 4.0, kBlue);
  r.Polyline({15.0, 15.0}, {-10.0, 40.0}, 4.0, kBlue);
  r.Polyline({-1e9, 1e9}, {-1e9, 1e9}, 3.0, kBlue);
  ASSERT_EQ(r.rgb().size(), 30u * 20u * 3u);
  EXPECT_EQ(r.At(0, 8), kBlue8);
  EXPECT_EQ(r.At(29, 8), kBlue8);
  EXPECT_EQ(r.At(15, 0), kBlue8);
  EXPECT_EQ(r.At(15, 19), kBlue8);
  EXPECT_EQ(r.At(29, 19), kBlue8);
}

/// The darkest pixel of an image drawn on white, and how many are not white.
struct Ink {
  int count = 0, darkest = 255;
  int left = std::numeric_limits<int>::max(), right = -1, bottom = left, top = -1;
};

Ink InkOf(const Raster& r) {
  Ink ink;
  for (int j = 0; j < r.height(); ++j) {
    for (int i = 0; i < r.width(); ++i) {
      const Pixel p = r.At(i, j);
      if (p == kWhite8) continue;
      ++ink.count;
      ink.darkest = std::min({ink.darkest, int{p[0]}, int{p[1]}, int{p[2]}});
      ink.left = std::min(ink.left, i), ink.right = std::max(ink.right, i + 1);
      ink.bottom = std::min(ink.bottom, j), ink.top = std::max(ink.top, j + 1);
    }
  }
  return ink;
}

TEST(RasterTest, TextInksInsideItsBoxAndNowhereElse) {
  constexpr int kSizePx = 16;
  const Font font(kSizePx);
  EXPECT_EQ(font.size_px(), kSizePx);
  // DejaVu Sans: ascent 0.93 em, descent 0.24 em, rounded out
  EXPECT_GE(font.height(), kSizePx);
  EXPECT_LE(font.height(), kSizePx * 3 / 2);
  EXPECT_GT(font.ascent(), font.descent());
  EXPECT_EQ(font.TextWidth(""), 0);
  for (const std::string text : {"Hello, sweep 1e-3", "gjpqy_|([", "W", "j", "(x 1e-3)", "a_b"}) {
    Raster r(300, 60);
    const int left = 40, bottom = 20, w = font.TextWidth(text);
    EXPECT_GT(w, 0) << text;
    font.Draw(r, left, bottom, text, Rgb{0.0f, 0.0f, 0.0f});
    const Ink ink = InkOf(r);
    EXPECT_GT(ink.count, 10) << text;
    EXPECT_LT(ink.darkest, 60) << text << ": antialiased, but stems reach nearly full ink";
    EXPECT_EQ(CountChangedOutside(r, left, bottom, left + w, bottom + font.height(), kWhite8), 0)
        << text;
    // the box is tight: ink reaches near both of its ends
    EXPECT_LE(ink.left - left, 2) << text;
    EXPECT_GE(ink.right, left + w - 3) << text;  // a right side bearing ends the pen
  }
  // wider text is wider; a space takes room but has no ink
  EXPECT_GT(font.TextWidth("0.000"), font.TextWidth("0.0"));
  EXPECT_GT(font.TextWidth("a b"), font.TextWidth("ab"));
  Raster blank(100, 40);
  font.Draw(blank, 10, 10, "   ", Rgb{0.0f, 0.0f, 0.0f});
  EXPECT_EQ(InkOf(blank).count, 0);
  // non-ASCII UTF-8 (and a malformed byte) draws and measures without failing
  EXPECT_GT(font.TextWidth("\xc2\xb5T \xe2\x80\xa6"), 0);
  EXPECT_GT(font.TextWidth("bad \xff byte"), 0);
}

TEST(RasterTest, TextIsBlendedInItsInkColour) {
  const Font font(18);
  Raster r(200, 50, Rgb{0.0f, 0.0f, 0.0f});
  const Rgb orange{0.902f, 0.624f, 0.0f};
  font.Draw(r, 10, 10, "HIM", orange);
  // every pixel is black, the ink, or a mix of the two by one coverage
  int full = 0;
  for (int j = 0; j < r.height(); ++j) {
    for (int i = 0; i < r.width(); ++i) {
      const Pixel p = r.At(i, j);
      EXPECT_EQ(p[2], 0);
      const double t = p[0] / 230.0;  // red's level: round(255 · 0.902)
      EXPECT_NEAR(p[1], t * 159.0, kEdgeTolLevels + 0.5) << i << ", " << j;
      full += p == Pixel{230, 159, 0};
    }
  }
  EXPECT_GT(full, 20) << "the H's and I's stems are drawn in the ink exactly";
  // a glyph cached on first use (not ASCII) draws the same the second time
  Raster once(100, 50), twice(100, 50);
  font.Draw(once, 10, 10, "\xc3\x85\xc3\xa9", orange);  // Åé
  font.Draw(twice, 10, 10, "\xc3\x85\xc3\xa9", orange);
  EXPECT_EQ(once.rgb(), twice.rgb());
  EXPECT_NE(once.rgb(), Raster(100, 50).rgb());
}

TEST(RasterTest, MissingFontIsARenderErrorNamingThePathAndPackage) {
  const std::string missing = "/nonexistent/fonts/DejaVuSans.ttf";
  try {
    Font font(missing, 12);
    ADD_FAILURE() << "expected RenderError";
  } catch (const RenderError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(missing), std::string::npos) << what;
    EXPECT_NE(what.find("fonts-dejavu-core"), std::string::npos) << what;
  }
  // a file that is not a font
  const std::filesystem::path junk =
      std::filesystem::temp_directory_path() / ("armsim_raster_test_" + std::to_string(::getpid()));
  std::ofstream(junk) << "not a font\n";
  try {
    Font font(junk.string(), 12);
    ADD_FAILURE() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find(junk.string()), std::string::npos) << e.what();
  }
  std::filesystem::remove(junk);
  // the default font is Debian's fonts-dejavu-core, listed first
  ASSERT_FALSE(DefaultFontPaths().empty());
  EXPECT_EQ(DefaultFontPaths().front(), "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf");
  EXPECT_EQ(Font(12).path(), DefaultFontPaths().front());
}

}  // namespace
}  // namespace armsim::render
