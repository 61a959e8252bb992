#include "render/sweep_plot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "render/ffmpeg.h"
#include "render/raster.h"
#include "render/renderer.h"
#include "test_util.h"

namespace armsim::render {
namespace {

namespace fs = std::filesystem;

constexpr int kColorTol = 6;  // 8-bit levels: line centres and markers are drawn unblended
// LightTheme's pane, 8-bit: the band is blended over it
constexpr std::array<double, 3> kPane255{0.975 * 255, 0.975 * 255, 0.98 * 255};

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // top row first
};

/// The PNG's size from its IHDR chunk and its pixels decoded by ffmpeg (which wrote it).
Image ReadPng(const std::string& path) {
  Image img;
  std::ifstream in(path, std::ios::binary);
  unsigned char head[24] = {};
  in.read(reinterpret_cast<char*>(head), sizeof head);
  const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in || !std::equal(sig, sig + 8, head)) return img;
  const auto be32 = [&](int at) {
    return static_cast<int>(head[at] << 24 | head[at + 1] << 16 | head[at + 2] << 8 | head[at + 3]);
  };
  img.width = be32(16);
  img.height = be32(20);
  const std::string cmd = "'" + FindFfmpeg() + "' -v error -nostdin -i '" + path +
                          "' -f rawvideo -pix_fmt rgb24 - 2>/dev/null";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return img;
  img.rgb.resize(static_cast<std::size_t>(img.width) * img.height * 3);
  const std::size_t n = std::fread(img.rgb.data(), 1, img.rgb.size(), pipe);
  ::pclose(pipe);
  if (n != img.rgb.size()) img.rgb.clear();
  return img;
}

int Level(float c) { return static_cast<int>(std::lround(255.0f * c)); }

/// Pixels within kColorTol of `rgb` in every channel.
int CountColor(const Image& img, const Rgb& rgb) {
  int n = 0;
  for (std::size_t i = 0; i + 2 < img.rgb.size(); i += 3) {
    bool near = true;
    for (int ch = 0; ch < 3; ++ch)
      near = near && std::abs(img.rgb[i + ch] - Level(rgb[ch])) <= kColorTol;
    n += near;
  }
  return n;
}

/// Pixels that are a light tint of `rgb`: on the way from the pane to `rgb` by the same fraction
/// (12 … 50 %) in every channel — a translucent fill of that colour over the pane, whatever its
/// exact opacity.
int CountTint(const Image& img, const Rgb& rgb) {
  int n = 0;
  for (std::size_t i = 0; i + 2 < img.rgb.size(); i += 3) {
    double t_min = 1.0, t_max = 0.0;
    bool ok = true;
    for (int ch = 0; ch < 3 && ok; ++ch) {
      const double d = 255.0 * rgb[ch] - kPane255[ch];
      const double v = img.rgb[i + ch] - kPane255[ch];
      if (std::abs(d) < 60.0) {
        ok = std::abs(v) <= 0.5 * std::abs(d) + 4.0;  // a channel that hardly changes
        continue;
      }
      const double t = v / d;
      t_min = std::min(t_min, t), t_max = std::max(t_max, t);
    }
    n += ok && t_min >= 0.12 && t_max <= 0.5 && t_max - t_min <= 0.06;
  }
  return n;
}

/// A variant: centre a + b·u over u = 0 … 1 (u = i / (n − 1)), band ± half_band around it.
SweepSeries Variant(const std::string& name, int k, const std::vector<double>& x, double a,
                    double b, double half_band) {
  SweepSeries s;
  s.name = name;
  s.rgb = SweepColor(k);
  s.x = x;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double u = x.size() > 1 ? static_cast<double>(i) / (x.size() - 1) : 0.0;
    const double c = a + b * u;
    s.center.push_back(c);
    s.lo.push_back(c - half_band);
    s.hi.push_back(c + half_band);
  }
  return s;
}

SweepFigure TwoPanelsTwoVariants() {
  const std::vector<double> x{0.0, 0.5, 1.0, 1.5, 2.0};
  SweepFigure f;
  f.title = "position.wrist.rmse_3d_cm against imu.upper.accel.noise_density";
  f.x_label = "imu.upper.accel.noise_density";
  f.y_label = "position.wrist.rmse_3d_cm";
  for (const char* title : {"imu.fore.gyro.bias = 0", "imu.fore.gyro.bias = 0.01"}) {
    SweepPanel p;
    p.title = title;
    // apart in y so that their bands do not overlap (overlaps mix the tints)
    p.series.push_back(Variant("ekf", 0, x, 1.0, 1.0, 0.4));
    p.series.push_back(Variant("complementary", 1, x, 5.0, 1.5, 0.5));
    f.panels.push_back(p);
  }
  return f;
}

/// Writes `f` into the scratch folder and reads it back.
Image WriteAndRead(const SweepFigure& f, const std::string& name, int width, int height) {
  const std::string path = (testing::ScratchDir() / name).string();
  WriteSweepPlot(path, f, width, height);
  EXPECT_TRUE(fs::exists(path)) << path;
  return ReadPng(path);
}

/// A filled band covers far more pixels than a line: this many line widths across the page.
constexpr int kLineWidthsForFill = 6;

TEST(SweepPlotTest, LinearPanelsShowLinesAndFilledBands) {
  constexpr int kW = 900, kH = 600;
  const SweepFigure f = TwoPanelsTwoVariants();
  const Image img = WriteAndRead(f, "linear.png", kW, kH);
  EXPECT_EQ(img.width, kW);
  EXPECT_EQ(img.height, kH);
  ASSERT_EQ(img.rgb.size(), static_cast<std::size_t>(kW) * kH * 3) << "ffmpeg could not decode";
  // the control: without a spread there is no band, only line edges and legend swatches tinted
  SweepFigure no_spread = f;
  for (SweepPanel& p : no_spread.panels)
    for (SweepSeries& s : p.series) s.lo = s.hi = s.center;
  const Image flat = WriteAndRead(no_spread, "no_spread.png", kW, kH);
  ASSERT_FALSE(flat.rgb.empty());
  for (int k = 0; k < 2; ++k) {
    const Rgb rgb = SweepColor(k);
    // lines and markers over two panels (the legend's swatches hold ~200 such pixels), drawn
    // over the band: it covers none of them
    const int line = CountColor(img, rgb), line_alone = CountColor(flat, rgb);
    EXPECT_GT(line_alone, 800) << "variant " << k;
    EXPECT_GE(line, line_alone * 95 / 100) << "variant " << k;
    // a 1–2 px line across the page would tint a few thousand at most
    const int band = CountTint(img, rgb), none = CountTint(flat, rgb);
    EXPECT_GT(band, kLineWidthsForFill * 2 * kW) << "variant " << k;
    EXPECT_LT(none, 2 * kW) << "variant " << k;
    EXPECT_GT(band, 10 * none) << "variant " << k;
  }
}

TEST(SweepPlotTest, BandsStayUnderEveryLine) {
  constexpr int kW = 900, kH = 600;
  // the second variant's wide band lies across the first variant's line; a third line holds the
  // y range where it is with the band or without
  SweepFigure f = TwoPanelsTwoVariants();
  for (SweepPanel& p : f.panels) {
    p.series[1] = Variant("wide", 1, p.series[0].x, 1.5, 0.0, 1.5);
    p.series.push_back(Variant("range", 2, {0.0, 2.0}, 0.0, 3.0, 0.0));
  }
  SweepFigure no_spread = f;
  for (SweepPanel& p : no_spread.panels)
    for (SweepSeries& s : p.series) s.lo = s.hi = s.center;
  const Image img = WriteAndRead(f, "overlap.png", kW, kH);
  const Image flat = WriteAndRead(no_spread, "overlap_flat.png", kW, kH);
  ASSERT_FALSE(img.rgb.empty());
  ASSERT_FALSE(flat.rgb.empty());
  const int line_alone = CountColor(flat, SweepColor(0));
  EXPECT_GT(line_alone, 800);
  EXPECT_GE(CountColor(img, SweepColor(0)), line_alone * 95 / 100);
  EXPECT_GT(CountTint(img, SweepColor(1)), kLineWidthsForFill * 2 * kW);
}

/// Like Variant, with a band from centre / factor to centre · factor (even on a log axis).
SweepSeries RelativeVariant(const std::string& name, int k, const std::vector<double>& x, double a,
                            double b, double factor) {
  SweepSeries s = Variant(name, k, x, a, b, 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    s.lo[i] = s.center[i] / factor;
    s.hi[i] = s.center[i] * factor;
  }
  return s;
}

TEST(SweepPlotTest, LogAxesShowLinesAndFilledBands) {
  constexpr int kW = 1000, kH = 700;
  const std::vector<double> x{1e-4, 3e-4, 1e-3, 3e-3, 1e-2};
  SweepFigure f;
  f.title = "wrist error against accelerometer noise density";
  f.x_label = "imu.upper.accel.noise_density";
  f.y_label = "rmse (cm)";
  f.log_x = true;
  SweepPanel p;
  p.title = "imu.fore.gyro.bias = 0";
  p.series.push_back(Variant("ekf", 0, x, 1.0, 2.0, 0.5));
  p.series.push_back(Variant("vqf", 1, x, 6.0, 4.0, 0.8));
  f.panels.push_back(p);
  Image img = WriteAndRead(f, "log_x.png", kW, kH);
  ASSERT_EQ(img.width, kW);
  ASSERT_EQ(img.height, kH);
  ASSERT_FALSE(img.rgb.empty());
  for (int k = 0; k < 2; ++k) {
    EXPECT_GT(CountColor(img, SweepColor(k)), 600) << "variant " << k;
    EXPECT_GT(CountTint(img, SweepColor(k)), kLineWidthsForFill * 2 * kW) << "variant " << k;
  }
  // log y as well, bands a factor wide (as wide on a log axis at any height); a non-positive lower
  // edge only drops the band at that point
  f.log_y = true;
  f.panels[0].series = {RelativeVariant("ekf", 0, x, 0.1, 0.2, 1.6),
                        RelativeVariant("vqf", 1, x, 3.0, 5.0, 1.6)};
  f.panels[0].series[1].lo[0] = 0.0;
  img = WriteAndRead(f, "log_xy.png", kW, kH);
  ASSERT_FALSE(img.rgb.empty());
  for (int k = 0; k < 2; ++k) {
    EXPECT_GT(CountColor(img, SweepColor(k)), 600) << "variant " << k;
    EXPECT_GT(CountTint(img, SweepColor(k)), kLineWidthsForFill * kW) << "variant " << k;
  }
}

TEST(SweepPlotTest, TwelvePanelsFit) {
  SweepFigure f = TwoPanelsTwoVariants();
  while (f.panels.size() < 12) f.panels.push_back(f.panels.front());
  const Image img = WriteAndRead(f, "twelve.png", 1400, 900);
  EXPECT_EQ(img.width, 1400);
  ASSERT_FALSE(img.rgb.empty());
  EXPECT_GT(CountTint(img, SweepColor(0)), kLineWidthsForFill * 1400);
  // the smallest page leaves no room for plot areas at all: still a PNG, no crash
  const Image tiny = WriteAndRead(f, "twelve_tiny.png", 200, 200);
  EXPECT_EQ(tiny.width, 200);
  EXPECT_EQ(tiny.height, 200);
  EXPECT_FALSE(tiny.rgb.empty());
}

TEST(SweepPlotTest, NothingFiniteStillWritesAPng) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  SweepFigure f;
  f.title = "nothing converged";
  f.log_x = true;
  f.log_y = true;
  SweepPanel p;
  p.title = "all NaN";
  SweepSeries s;
  s.name = "ekf";
  s.rgb = SweepColor(0);
  s.x = {kNan, 1.0, -1.0};
  s.center = {kNan, kNan, 3.0};
  s.lo = {kNan, std::numeric_limits<double>::infinity(), 1.0};
  s.hi = {kNan, kNan, 4.0};
  p.series.push_back(s);
  f.panels.push_back(p);
  f.panels.push_back(SweepPanel{"no series at all", {}});
  const Image img = WriteAndRead(f, "nan.png", 400, 300);
  EXPECT_EQ(img.width, 400);
  EXPECT_EQ(img.height, 300);
  ASSERT_FALSE(img.rgb.empty());
  // on linear axes one point is usable: drawn as a marker (≥ 5 × 5 px) on a bar, not lost
  f.log_x = false;
  f.log_y = false;
  const Image one = WriteAndRead(f, "one_point.png", 400, 300);
  ASSERT_FALSE(one.rgb.empty());
  EXPECT_GE(CountColor(one, SweepColor(0)), CountColor(img, SweepColor(0)) + 25);
}

/// The plots' text colour (render/canvas.h's kInk, as `armsim plot` writes).
constexpr Rgb kTextInk{0.12f, 0.12f, 0.14f};

/// Whether `text`, as DejaVu Sans at some size from 10 to 28 px draws it in the text colour on
/// white (render/raster.h), appears pixel for pixel somewhere in the image: text that is really
/// there, not just ink. (Glyphs sit at whole pixels, so the drawing does not depend on where.)
bool FindText(const Image& img, const std::string& text) {
  for (int size = 10; size <= 28; ++size) {
    const Font font(size);
    const int w = font.TextWidth(text), h = font.height();
    Raster glyphs(std::max(1, w), h);
    font.Draw(glyphs, 0, 0, text, kTextInk);
    // the pixels of the ink's bounding box, top row first, inked ones first (they reject a
    // position soonest on a white page)
    struct Px {
      int dx, dy;
      std::array<std::uint8_t, 3> rgb;
    };
    std::vector<Px> inked, blank;
    int x0 = w, x1 = -1, y0 = h, y1 = -1;
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) {
        if (glyphs.At(i, j) == std::array<std::uint8_t, 3>{255, 255, 255}) continue;
        x0 = std::min(x0, i), x1 = std::max(x1, i), y0 = std::min(y0, j), y1 = std::max(y1, j);
      }
    }
    if (x1 < 0) return false;
    for (int j = y1; j >= y0; --j) {
      for (int i = x0; i <= x1; ++i) {
        const Px px{i - x0, y1 - j, glyphs.At(i, j)};
        (px.rgb == std::array<std::uint8_t, 3>{255, 255, 255} ? blank : inked).push_back(px);
      }
    }
    inked.insert(inked.end(), blank.begin(), blank.end());
    const int bw = x1 - x0 + 1, bh = y1 - y0 + 1;
    for (int top = 0; top + bh <= img.height; ++top) {
      for (int left = 0; left + bw <= img.width; ++left) {
        const bool match = std::all_of(inked.begin(), inked.end(), [&](const Px& px) {
          const std::size_t at =
              (static_cast<std::size_t>(top + px.dy) * img.width + left + px.dx) * 3;
          return img.rgb[at] == px.rgb[0] && img.rgb[at + 1] == px.rgb[1] &&
                 img.rgb[at + 2] == px.rgb[2];
        });
        if (match) return true;
      }
    }
  }
  return false;
}

// Text is really drawn: the title, a panel title, the legend and the axis labels, each found
// glyph for glyph.
TEST(SweepPlotTest, TitlesLegendsAndLabelsAreDrawnAsText) {
  constexpr int kW = 900, kH = 600;
  SweepFigure f = TwoPanelsTwoVariants();
  f.title = "wrist error";
  const Image img = WriteAndRead(f, "text.png", kW, kH);
  ASSERT_FALSE(img.rgb.empty());
  for (const char* text : {"wrist error", "imu.fore.gyro.bias = 0.01", "ekf", "complementary",
                           "imu.upper.accel.noise_density"})
    EXPECT_TRUE(FindText(img, text)) << "\"" << text << "\" not found";
  // the search can fail: no note on these panels, and no title on a page without one
  EXPECT_FALSE(FindText(img, "no finite values to plot"));
  SweepFigure untitled = f;
  untitled.title.clear();
  const Image plain = WriteAndRead(untitled, "untitled.png", kW, kH);
  ASSERT_FALSE(plain.rgb.empty());
  EXPECT_FALSE(FindText(plain, "wrist error"));
  EXPECT_TRUE(FindText(plain, "imu.fore.gyro.bias = 0.01"));
}

// Tick labels: whole decades as 1e-3 etc. on log axes; on a linear axis of small values the
// exponent moves into the axis label and the ticks keep few decimals.
TEST(SweepPlotTest, TickLabelsShowDecadesAndExponents) {
  constexpr int kW = 1000, kH = 700;
  SweepFigure f;
  f.title = "ticks";
  f.x_label = "noise";
  f.y_label = "rmse";
  f.log_x = true;
  f.log_y = true;
  SweepPanel p;
  p.title = "panel";
  p.series.push_back(RelativeVariant("ekf", 0, {1e-4, 1e-3, 1e-2}, 0.02, 50.0, 1.5));
  f.panels.push_back(p);
  const Image log = WriteAndRead(f, "log_ticks.png", kW, kH);
  ASSERT_FALSE(log.rgb.empty());
  for (const char* tick : {"1e-4", "1e-3", "1e-2", "1e0", "1e1"})
    EXPECT_TRUE(FindText(log, tick)) << tick;
  EXPECT_TRUE(FindText(log, "noise (log scale)"));
  // linear: x 0 … 2e-3 ticks at 0.5e-3: "0.0" … "2.0" with "(x 1e-3)" in the label
  f.log_x = false;
  f.log_y = false;
  f.panels[0].series[0] = Variant("ekf", 0, {0.0, 1e-3, 2e-3}, 1.0, 2.0, 0.2);
  const Image linear = WriteAndRead(f, "linear_ticks.png", kW, kH);
  ASSERT_FALSE(linear.rgb.empty());
  for (const char* tick : {"0.0", "1.0", "2.0"}) EXPECT_TRUE(FindText(linear, tick)) << tick;
  EXPECT_TRUE(FindText(linear, "noise (x 1e-3)"));
}

/// Expects OptionError whose message names `field`.
void ExpectRefused(const SweepFigure& f, int width, int height, const std::string& field) {
  try {
    WriteSweepPlot((testing::ScratchDir() / "refused.png").string(), f, width, height);
    ADD_FAILURE() << "expected OptionError naming " << field;
  } catch (const OptionError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(field), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(SweepPlotTest, BadOptionsAreRefusedByName) {
  const SweepFigure good = TwoPanelsTwoVariants();
  ExpectRefused(good, 199, 600, "width");
  ExpectRefused(good, 4097, 600, "width");
  ExpectRefused(good, 900, 100, "height");
  ExpectRefused(SweepFigure{}, 900, 600, "panels");
  SweepFigure many = good;
  while (many.panels.size() < 13) many.panels.push_back(good.panels.front());
  ExpectRefused(many, 900, 600, "panels");
  SweepFigure bad = good;
  bad.panels[1].series[0].lo.pop_back();
  ExpectRefused(bad, 900, 600, "panels[1].series[0].lo");
  bad = good;
  bad.panels[0].series[1].center.push_back(1.0);
  ExpectRefused(bad, 900, 600, "panels[0].series[1].center");
  bad = good;
  bad.panels[0].series[0].hi.clear();
  ExpectRefused(bad, 900, 600, "panels[0].series[0].hi");
  EXPECT_FALSE(fs::exists(testing::ScratchDir() / "refused.png"));
}

// A categorical x axis: each category's name is its tick label, the series are drawn (value i at
// x = i); an x that is not a category's index, a single category, or categories on a log axis
// are refused by name
TEST(SweepPlotTest, CategoricalAxesLabelTheirTicks) {
  constexpr int kW = 900, kH = 600;
  SweepFigure f = TwoPanelsTwoVariants();
  f.x_categories = {"square", "drinking", "reaches", "session", "other"};
  for (SweepPanel& p : f.panels)
    for (SweepSeries& s : p.series) s.x = {0, 1, 2, 3, 4};
  const Image img = WriteAndRead(f, "categories.png", kW, kH);
  ASSERT_FALSE(img.rgb.empty());
  for (const char* text : {"square", "drinking", "reaches", "session"})
    EXPECT_TRUE(FindText(img, text)) << "\"" << text << "\" not found";
  EXPECT_GT(CountColor(img, SweepColor(0)), 800);
  SweepFigure bad = f;
  bad.panels[1].series[0].x[2] = 2.5;
  ExpectRefused(bad, kW, kH, "panels[1].series[0].x");
  bad = f;
  bad.panels[0].series[0].x[4] = 5;
  ExpectRefused(bad, kW, kH, "panels[0].series[0].x");
  bad = f;
  bad.x_categories = {"one"};
  for (SweepPanel& p : bad.panels)
    for (SweepSeries& s : p.series) s.x.assign(s.x.size(), 0.0);
  ExpectRefused(bad, kW, kH, "x_categories");
  bad = f;
  bad.log_x = true;
  ExpectRefused(bad, kW, kH, "x_categories");
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The plotter's reused page buffers and glyph caches and its overlapped writing change nothing on
// the page: several figures through one SweepPlotter are byte for byte what WriteSweepPlot draws
// alone.
TEST(SweepPlotTest, WarmedUpPlotterDrawsTheSamePages) {
  SweepFigure log_page = TwoPanelsTwoVariants();
  log_page.log_y = true;
  const std::vector<std::pair<std::string, SweepFigure>> pages = {
      {(testing::ScratchDir() / "plotter_a.png").string(), TwoPanelsTwoVariants()},
      {(testing::ScratchDir() / "plotter_b.png").string(), log_page},
      {(testing::ScratchDir() / "plotter_c.png").string(), TwoPanelsTwoVariants()}};
  SweepPlotter plotter(900, 600);
  plotter.Write(pages);
  for (std::size_t k = 0; k < pages.size(); ++k) {
    const std::string alone =
        (testing::ScratchDir() / ("alone_" + std::to_string(k) + ".png")).string();
    WriteSweepPlot(alone, pages[k].second, 900, 600);
    const std::string a = FileBytes(pages[k].first), b = FileBytes(alone);
    EXPECT_FALSE(a.empty()) << pages[k].first;
    EXPECT_EQ(a, b) << pages[k].first << " differs from " << alone;
  }
}

// A page that cannot be written (its folder would be inside a file) is an OutputError from Write,
// though the PNG is written in a second thread; the pages before it are written.
TEST(SweepPlotTest, PlotterReportsAPageItCannotWrite) {
  const std::string good = (testing::ScratchDir() / "plotter_ok.png").string();
  const std::string bad = (testing::ScratchDir() / "plotter_ok.png" / "page.png").string();
  SweepPlotter plotter(600, 400);
  EXPECT_THROW(plotter.Write({{good, TwoPanelsTwoVariants()}, {bad, TwoPanelsTwoVariants()}}),
               OutputError);
  EXPECT_TRUE(fs::exists(good));
  EXPECT_FALSE(fs::exists(bad));
  EXPECT_THROW(SweepPlotter(100, 400), OptionError);
}

TEST(SweepPlotTest, PaletteIsFixedDistinctAndCycles) {
  constexpr int kPaletteSize = 7;  // Okabe–Ito without yellow
  for (int a = 0; a < kPaletteSize; ++a) {
    for (int b = a + 1; b < kPaletteSize; ++b) EXPECT_NE(SweepColor(a), SweepColor(b)) << a << b;
    EXPECT_EQ(SweepColor(a), SweepColor(a + kPaletteSize));
  }
  EXPECT_EQ(SweepColor(-1), SweepColor(kPaletteSize - 1));
  EXPECT_EQ(SweepColor(0), (Rgb{0.000f, 0.447f, 0.698f}));  // Okabe–Ito blue comes first
}

}  // namespace
}  // namespace armsim::render
