#include "render/raster.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include "render/gl_context.h"  // RenderError (the class only: nothing here uses OpenGL)

namespace armsim::render {
namespace {

std::uint8_t Level(float c) {
  // NaN and out-of-range channels clamp rather than wrap
  const float v = std::clamp(std::isnan(c) ? 0.0f : c, 0.0f, 1.0f);
  return static_cast<std::uint8_t>(std::lround(255.0f * v));
}

/// ceil(v) and floor(v) limited to [lo, hi] before the conversion (a coordinate far off the image
/// would not fit an int).
int CeilWithin(double v, int lo, int hi) {
  return static_cast<int>(
      std::clamp(std::ceil(v), static_cast<double>(lo), static_cast<double>(hi)));
}
int FloorWithin(double v, int lo, int hi) {
  return static_cast<int>(
      std::clamp(std::floor(v), static_cast<double>(lo), static_cast<double>(hi)));
}

/// dst blended towards src by a / 255, rounded to nearest (a = 255 gives src exactly).
std::uint8_t Blend8(std::uint8_t dst, std::uint8_t src, int a) {
  return static_cast<std::uint8_t>((dst * (255 - a) + src * a + 127) / 255);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Raster

Raster::Raster(int width, int height, const Rgb& background) : width_(width), height_(height) {
  if (width < 1 || height < 1) {
    throw std::invalid_argument("raster: width and height must be at least 1 px, not " +
                                std::to_string(width) + " x " + std::to_string(height));
  }
  rgb_.resize(static_cast<std::size_t>(width) * height * 3);
  ResetClip();
  Fill(background);
}

std::array<std::uint8_t, 3> Raster::At(int i, int j) const {
  if (i < 0 || j < 0 || i >= width_ || j >= height_) return {0, 0, 0};
  const std::uint8_t* p =
      rgb_.data() + (static_cast<std::size_t>(height_ - 1 - j) * width_ + i) * 3;
  return {p[0], p[1], p[2]};
}

void Raster::SetClip(int left, int bottom, int right, int top) {
  clip_left_ = std::clamp(left, 0, width_);
  clip_right_ = std::clamp(right, clip_left_, width_);
  clip_bottom_ = std::clamp(bottom, 0, height_);
  clip_top_ = std::clamp(top, clip_bottom_, height_);
}

void Raster::ResetClip() { SetClip(0, 0, width_, height_); }

void Raster::Fill(const Rgb& rgb) {
  const std::uint8_t c[3] = {Level(rgb[0]), Level(rgb[1]), Level(rgb[2])};
  const std::size_t row = static_cast<std::size_t>(width_) * 3;
  for (std::size_t i = 0; i < row; i += 3) std::memcpy(rgb_.data() + i, c, 3);
  for (std::size_t at = row; at < rgb_.size(); at += row)
    std::memcpy(rgb_.data() + at, rgb_.data(), row);
}

void Raster::FillRect(int left, int bottom, int right, int top, const Rgb& rgb, float alpha) {
  if (!(alpha > 0.0f)) return;
  left = std::max(left, clip_left_), right = std::min(right, clip_right_);
  bottom = std::max(bottom, clip_bottom_), top = std::min(top, clip_top_);
  if (right <= left || top <= bottom) return;
  const std::uint8_t src[3] = {Level(rgb[0]), Level(rgb[1]), Level(rgb[2])};
  const std::size_t n = static_cast<std::size_t>(right - left) * 3;
  if (alpha >= 1.0f) {
    // opaque: write one row, copy it to the others
    std::uint8_t* first = Pixel(left, top - 1);
    for (std::size_t i = 0; i < n; i += 3) std::memcpy(first + i, src, 3);
    for (int j = bottom; j < top - 1; ++j) std::memcpy(Pixel(left, j), first, n);
    return;
  }
  const double a = alpha;
  for (int j = bottom; j < top; ++j) {
    std::uint8_t* p = Pixel(left, j);
    for (std::size_t i = 0; i < n; ++i) {
      const double v = p[i] + a * (src[i % 3] - p[i]);
      p[i] = static_cast<std::uint8_t>(std::floor(v + 0.5));
    }
  }
}

void Raster::Polyline(const std::vector<double>& x, const std::vector<double>& y, double width_px,
                      const Rgb& rgb) {
  if (!(width_px > 0.0) || clip_right_ <= clip_left_ || clip_top_ <= clip_bottom_) return;
  std::vector<std::array<double, 2>> pts;
  const std::size_t n = std::min(x.size(), y.size());
  for (std::size_t k = 0; k < n; ++k)
    if (std::isfinite(x[k]) && std::isfinite(y[k])) pts.push_back({x[k], y[k]});
  if (pts.empty()) return;
  if (pts.size() == 1) pts.push_back(pts.front());  // a dot: a segment of length 0

  // coverage ≈ the part of a pixel within width/2 of the line: r_out − distance of its centre
  const double r_out = 0.5 * width_px + 0.5;
  // the pixels whose centres may lie within r_out of some point, within the clip rectangle
  double min_x = pts[0][0], max_x = min_x, min_y = pts[0][1], max_y = min_y;
  for (const auto& p : pts) {
    min_x = std::min(min_x, p[0]), max_x = std::max(max_x, p[0]);
    min_y = std::min(min_y, p[1]), max_y = std::max(max_y, p[1]);
  }
  const int bx0 = CeilWithin(min_x - r_out - 0.5, clip_left_, clip_right_);
  const int bx1 = FloorWithin(max_x + r_out - 0.5, clip_left_ - 1, clip_right_ - 1);
  const int by0 = CeilWithin(min_y - r_out - 0.5, clip_bottom_, clip_top_);
  const int by1 = FloorWithin(max_y + r_out - 0.5, clip_bottom_ - 1, clip_top_ - 1);
  if (bx1 < bx0 || by1 < by0) return;
  // the scratch covers that box only (a plot's line spans a panel, not the page); it is all
  // zeros between calls, so it only grows
  const std::size_t box_w = static_cast<std::size_t>(bx1 - bx0 + 1);
  const std::size_t box_size = box_w * static_cast<std::size_t>(by1 - by0 + 1);
  if (cover_.size() < box_size) cover_.assign(box_size, 0);
  const auto cover_row = [&](int j) {
    return cover_.data() + static_cast<std::size_t>(j - by0) * box_w - bx0;
  };

  int touched_l = bx1 + 1, touched_r = bx0 - 1, touched_b = by1 + 1, touched_t = by0 - 1;
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    const double x0 = pts[k][0], y0 = pts[k][1], x1 = pts[k + 1][0], y1 = pts[k + 1][1];
    const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy, len = std::sqrt(len2);
    const int j0 = CeilWithin(std::min(y0, y1) - r_out - 0.5, by0, by1 + 1);
    const int j1 = FloorWithin(std::max(y0, y1) + r_out - 0.5, by0 - 1, by1);
    // per row only the columns of the strip within r_out of the segment's line (a long diagonal
    // would otherwise scan its whole bounding box)
    const double nx = len > 0.0 ? -dy / len : 0.0, ny = len > 0.0 ? dx / len : 0.0;
    for (int j = j0; j <= j1; ++j) {
      const double yc = j + 0.5;
      double xa = std::min(x0, x1) - r_out, xb = std::max(x0, x1) + r_out;
      if (std::abs(nx) > 1e-12) {
        const double e = ny * (yc - y0);
        double s0 = x0 + (-r_out - e) / nx, s1 = x0 + (r_out - e) / nx;
        if (s0 > s1) std::swap(s0, s1);
        xa = std::max(xa, s0), xb = std::min(xb, s1);
      }
      const int i0 = CeilWithin(xa - 0.5, bx0, bx1 + 1);
      const int i1 = FloorWithin(xb - 0.5, bx0 - 1, bx1);
      if (i1 < i0) continue;
      std::uint8_t* row = cover_row(j);
      for (int i = i0; i <= i1; ++i) {
        const double px = i + 0.5 - x0, py = yc - y0;
        const double t = len2 > 0.0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
        const double ex = px - t * dx, ey = py - t * dy;
        const double cov = r_out - std::sqrt(ex * ex + ey * ey);
        if (cov <= 0.0) continue;
        const int c8 = cov >= 1.0 ? 255 : static_cast<int>(cov * 255.0 + 0.5);
        if (c8 > row[i]) row[i] = static_cast<std::uint8_t>(c8);
      }
      touched_l = std::min(touched_l, i0), touched_r = std::max(touched_r, i1);
      touched_b = std::min(touched_b, j), touched_t = std::max(touched_t, j);
    }
  }
  // one blend per pixel, then the scratch goes back to all zeros
  const std::uint8_t src[3] = {Level(rgb[0]), Level(rgb[1]), Level(rgb[2])};
  for (int j = touched_b; j <= touched_t; ++j) {
    std::uint8_t* row = cover_row(j);
    std::uint8_t* p = Pixel(0, j);
    for (int i = touched_l; i <= touched_r; ++i) {
      const int a = row[i];
      if (a == 0) continue;
      row[i] = 0;
      for (int ch = 0; ch < 3; ++ch) p[3 * i + ch] = Blend8(p[3 * i + ch], src[ch], a);
    }
  }
}

void Raster::BlendMask(int left, int top, int w, int h, const std::uint8_t* mask, int pitch,
                       const Rgb& ink) {
  const std::uint8_t src[3] = {Level(ink[0]), Level(ink[1]), Level(ink[2])};
  // mask row r is pixel row top − 1 − r
  const int r0 = std::max(0, top - clip_top_), r1 = std::min(h, top - clip_bottom_);
  const int c0 = std::max(0, clip_left_ - left), c1 = std::min(w, clip_right_ - left);
  for (int r = r0; r < r1; ++r) {
    const std::uint8_t* m = mask + static_cast<std::ptrdiff_t>(r) * pitch;
    std::uint8_t* p = Pixel(left, top - 1 - r);
    for (int c = c0; c < c1; ++c) {
      const int a = m[c];
      if (a == 0) continue;
      for (int ch = 0; ch < 3; ++ch) p[3 * c + ch] = Blend8(p[3 * c + ch], src[ch], a);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Font

const std::vector<std::string>& DefaultFontPaths() {
  static const std::vector<std::string> paths = {
      "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",  // Debian, Ubuntu: fonts-dejavu-core
      "/usr/share/fonts/TTF/DejaVuSans.ttf",              // Arch
      "/usr/share/fonts/dejavu/DejaVuSans.ttf",           // Fedora, Alpine
      "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
      "/usr/local/share/fonts/dejavu/DejaVuSans.ttf",  // FreeBSD
  };
  return paths;
}

namespace {

constexpr const char* kFontPackage = "fonts-dejavu-core";

struct Glyph {
  std::vector<std::uint8_t> coverage;  // w × h, top row first
  int w = 0, h = 0;
  int left = 0;     // ink's left edge from the pen position, px
  int top = 0;      // ink's top edge above the baseline, px
  int advance = 0;  // pen step, px
};

/// The next code point of UTF-8 text at i (advanced past it); U+FFFD for a malformed sequence.
char32_t NextCodePoint(const std::string& s, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b0 = byte(i++);
  if (b0 < 0x80) return b0;
  const int extra = b0 >= 0xF0 ? 3 : b0 >= 0xE0 ? 2 : b0 >= 0xC0 ? 1 : -1;
  if (extra < 0 || b0 >= 0xF8) return 0xFFFD;
  char32_t cp = b0 & (0x3F >> extra);
  for (int k = 0; k < extra; ++k) {
    if (i >= s.size() || (byte(i) & 0xC0) != 0x80) return 0xFFFD;
    cp = (cp << 6) | (byte(i++) & 0x3F);
  }
  return cp;
}

}  // namespace

struct Font::Impl {
  std::string path;
  int size_px = 0, ascent = 0, height = 0;
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  // printable ASCII (nearly all plot text) without hashing, the rest by code point
  std::array<std::optional<Glyph>, 128> ascii;
  std::unordered_map<char32_t, Glyph> other;

  ~Impl() {
    if (face != nullptr) FT_Done_Face(face);
    if (library != nullptr) FT_Done_FreeType(library);
  }

  void Open(const std::string& file, int size) {
    path = file, size_px = size;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) {
      throw RenderError("font not found: " + file + " (install the Debian package " + kFontPackage +
                        ")");
    }
    if (size < 4) throw RenderError("font size must be at least 4 px, not " + std::to_string(size));
    if (FT_Init_FreeType(&library) != 0) throw RenderError("FreeType cannot start");
    if (const FT_Error e = FT_New_Face(library, file.c_str(), 0, &face); e != 0) {
      face = nullptr;
      throw RenderError("FreeType cannot read the font " + file + " (error " + std::to_string(e) +
                        "; install the Debian package " + kFontPackage + ")");
    }
    if (FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(size)) != 0)
      throw RenderError("FreeType cannot size the font " + file + " to " + std::to_string(size));
    // 26.6 fixed point, rounded outwards to whole pixels
    const FT_Size_Metrics& m = face->size->metrics;
    ascent = static_cast<int>((m.ascender + 63) >> 6);
    int descent = static_cast<int>((-m.descender + 63) >> 6);
    // the line box also holds every printable ASCII glyph (at 16 px DejaVu's '_' reaches a row
    // below the face's descent): nearly all plot text is ASCII, so those glyphs are rendered into
    // the cache now (~1 ms) and only rarer ones can be cut
    for (char32_t c = 32; c < 127; ++c) {
      const Glyph& g = Get(c);
      if (g.h > 0) ascent = std::max(ascent, g.top), descent = std::max(descent, g.h - g.top);
    }
    height = ascent + descent;
  }

  const Glyph& Get(char32_t cp) {
    if (cp < 128 && ascii[cp]) return *ascii[cp];
    if (cp >= 128)
      if (auto it = other.find(cp); it != other.end()) return it->second;
    Glyph g;
    if (FT_Load_Char(face, cp, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) == 0) {
      const FT_GlyphSlot slot = face->glyph;
      const FT_Bitmap& b = slot->bitmap;
      g.advance = static_cast<int>((slot->advance.x + 32) >> 6);
      g.left = slot->bitmap_left;
      g.top = slot->bitmap_top;
      if (b.pixel_mode == FT_PIXEL_MODE_GRAY && b.width > 0 && b.rows > 0) {
        g.w = static_cast<int>(b.width), g.h = static_cast<int>(b.rows);
        g.coverage.resize(static_cast<std::size_t>(g.w) * g.h);
        for (int r = 0; r < g.h; ++r) {
          const unsigned char* src = b.buffer + static_cast<std::ptrdiff_t>(r) * b.pitch;
          std::memcpy(g.coverage.data() + static_cast<std::size_t>(r) * g.w, src, g.w);
        }
      }
    }  // a glyph FreeType cannot load draws nothing and takes no room
    if (cp < 128) return *(ascii[cp] = std::move(g));
    return other.emplace(cp, std::move(g)).first->second;
  }

  /// Calls fn(glyph, pen_x) for each glyph of text; returns {ink-or-pen min x, max x}.
  template <typename Fn>
  std::array<int, 2> Layout(const std::string& text, Fn fn) {
    int pen = 0, lo = 0, hi = 0;
    for (std::size_t i = 0; i < text.size();) {
      const Glyph& g = Get(NextCodePoint(text, i));
      fn(g, pen);
      if (g.w > 0) lo = std::min(lo, pen + g.left), hi = std::max(hi, pen + g.left + g.w);
      pen += g.advance;
      hi = std::max(hi, pen);
    }
    return {lo, hi};
  }
};

Font::Font(int size_px) : impl_(std::make_unique<Impl>()) {
  const std::vector<std::string>& paths = DefaultFontPaths();
  std::error_code ec;
  for (const std::string& p : paths) {
    if (!std::filesystem::is_regular_file(p, ec)) continue;
    impl_->Open(p, size_px);
    return;
  }
  std::string others;
  for (std::size_t k = 1; k < paths.size(); ++k) others += (k > 1 ? ", " : "") + paths[k];
  throw RenderError("font not found: " + paths.front() + " (nor " + others +
                    "): install the Debian package " + kFontPackage);
}

Font::Font(const std::string& path, int size_px) : impl_(std::make_unique<Impl>()) {
  impl_->Open(path, size_px);
}

Font::~Font() = default;

const std::string& Font::path() const { return impl_->path; }
int Font::size_px() const { return impl_->size_px; }
int Font::height() const { return impl_->height; }
int Font::ascent() const { return impl_->ascent; }

int Font::TextWidth(const std::string& text) const {
  const auto [lo, hi] = impl_->Layout(text, [](const Glyph&, int) {});
  return hi - lo;
}

void Font::Draw(Raster& raster, int left, int bottom, const std::string& text,
                const Rgb& ink) const {
  if (text.empty()) return;
  const int lo = impl_->Layout(text, [](const Glyph&, int) {})[0];
  const int baseline = bottom + impl_->height - impl_->ascent;
  const int box_top = bottom + impl_->height;
  impl_->Layout(text, [&](const Glyph& g, int pen) {
    if (g.w == 0) return;
    // mask row r lands on pixel row top − 1 − r: keep the rows inside the line box
    const int top = baseline + g.top;
    const int r0 = std::max(0, top - box_top), r1 = std::min(g.h, top - bottom);
    if (r1 <= r0) return;
    raster.BlendMask(left - lo + pen + g.left, top - r0, g.w, r1 - r0,
                     g.coverage.data() + static_cast<std::size_t>(r0) * g.w, g.w, ink);
  });
}

}  // namespace armsim::render
