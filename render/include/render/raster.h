#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/theme.h"

/// CPU drawing for PNG figures that need no OpenGL context (the sweep plots, render/sweep_plot.h):
/// an 8-bit RGB image with filled rectangles, thick polylines and FreeType text. A 1400 × 900
/// sweep page costs about a millisecond here and nothing to set up, where an OSMesa context costs
/// ~0.1 s to make and llvmpipe compiles its shaders over the first pages (20-40 ms a page).
///
/// Coordinates are pixels from the bottom-left corner of the image, as in MuJoCo's mjrRect (so
/// plot code ported from mjr_* keeps its arithmetic): pixel (i, j) is the unit square
/// [i, i + 1) × [j, j + 1), column i from the left, row j from the bottom, its centre at
/// (i + 0.5, j + 0.5). Integer rectangles are half-open: [left, right) × [bottom, top).
namespace armsim::render {

// Colours are render/theme.h's Rgb (red, green, blue in 0 … 1): a channel c is drawn as the
// 8-bit level round(255 · c).

/// An RGB image, 8 bits a channel, stored top row first (the layout WritePng in render/ffmpeg.h
/// takes). Every drawing call is clipped to the clip rectangle, which is always inside the image:
/// nothing is ever written out of bounds, whatever the coordinates.
class Raster {
 public:
  /// width, height ≥ 1 px, filled with `background`. Throws std::invalid_argument otherwise.
  Raster(int width, int height, const Rgb& background = {1.0f, 1.0f, 1.0f});

  int width() const { return width_; }
  int height() const { return height_; }
  /// width · height · 3 bytes, top row first: row j (from the bottom) starts at byte
  /// (height − 1 − j) · width · 3.
  const std::uint8_t* data() const { return rgb_.data(); }
  const std::vector<std::uint8_t>& rgb() const { return rgb_; }
  /// The 8-bit colour of pixel (i, j); {0, 0, 0} outside the image.
  std::array<std::uint8_t, 3> At(int i, int j) const;

  /// Limits drawing to [left, right) × [bottom, top) within the image (empty when it misses it)
  /// until the next SetClip or ResetClip.
  void SetClip(int left, int bottom, int right, int top);
  /// Drawing anywhere in the image again.
  void ResetClip();

  /// The whole image in one colour (ignores the clip rectangle).
  void Fill(const Rgb& rgb);
  /// [left, right) × [bottom, top) in `rgb` at opacity `alpha` over what is there ("source
  /// over"): each channel becomes round(dst + alpha · (src − dst)), src the colour's 8-bit
  /// level; alpha ≥ 1 writes src exactly, alpha ≤ 0 (or NaN) changes nothing.
  void FillRect(int left, int bottom, int right, int top, const Rgb& rgb, float alpha = 1.0f);

  /// A polyline through the points (x[k], y[k]) (continuous pixel coordinates), width_px wide,
  /// with round joins and ends; one point is a round dot. Antialiased by distance: a pixel whose
  /// centre lies within width_px / 2 − 0.5 of the line is the line colour exactly, one within
  /// width_px / 2 + 0.5 is blended by the fraction of it covered (approximately); each pixel is
  /// blended once, however many segments reach it, so joints are not darker. Points with a
  /// non-finite coordinate are skipped; x and y are read up to the shorter one's length.
  void Polyline(const std::vector<double>& x, const std::vector<double>& y, double width_px,
                const Rgb& rgb);

  /// Blends `ink` through an 8-bit coverage mask (255: ink exactly, 0: nothing) of w × h
  /// pixels, mask row 0 on top, whose top-left pixel lands on (left, top − 1); rows are `pitch`
  /// bytes apart. Font::Draw puts its glyphs on the image with it.
  void BlendMask(int left, int top, int w, int h, const std::uint8_t* mask, int pitch,
                 const Rgb& ink);

 private:
  std::uint8_t* Pixel(int i, int j) {
    return rgb_.data() + (static_cast<std::size_t>(height_ - 1 - j) * width_ + i) * 3;
  }

  int width_, height_;
  int clip_left_, clip_bottom_, clip_right_, clip_top_;
  std::vector<std::uint8_t> rgb_;
  /// Polyline's coverage per pixel of the line's bounding box, all 0 between calls
  std::vector<std::uint8_t> cover_;
};

/// Where DejaVu Sans is looked for, in this order: Debian's fonts-dejavu-core path first, then
/// where other distributions put it.
const std::vector<std::string>& DefaultFontPaths();

/// A FreeType face at one pixel size, grayscale antialiased (light hinting: vertical only, so
/// shapes stay true), its glyphs rendered once and cached (printable ASCII when it is loaded, the
/// rest on first use). Text is UTF-8 and drawn on one line (no rotation, no kerning). Not
/// thread-safe: use each Font from one thread at a time.
class Font {
 public:
  /// DejaVu Sans from the first of DefaultFontPaths() that exists, size_px the em (pixels per
  /// em, ≥ 4). Throws RenderError (render/gl_context.h) naming the Debian path and the package
  /// (fonts-dejavu-core) when none exists, or when FreeType cannot read it.
  explicit Font(int size_px);
  /// The face in the file at `path`; throws RenderError naming the path when it is missing or
  /// not a font.
  Font(const std::string& path, int size_px);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  const std::string& path() const;
  int size_px() const;
  /// The line box, px: ascent above the baseline plus descent below it (the face's own, rounded
  /// out to whole pixels, grown to hold every printable ASCII glyph).
  int height() const;
  int ascent() const;
  int descent() const { return height() - ascent(); }

  /// The width of the box Draw fills with `text`, px: from the leftmost ink or pen position to
  /// the rightmost (0 for "").
  int TextWidth(const std::string& text) const;
  /// Draws `text` in `ink` with the bottom-left corner of its box at (left, bottom); all its ink
  /// lies in [left, left + TextWidth(text)) × [bottom, bottom + height()) (what a rare glyph would
  /// put above or below the line box is cut), blended by the glyphs' coverage.
  void Draw(Raster& raster, int left, int bottom, const std::string& text, const Rgb& ink) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace armsim::render
