#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

namespace armsim::sim {

/// The most bytes of an error message (OneLine's default cap): a message quotes its input in
/// pieces (Quoted), and no input, however large, makes a line longer than this.
inline constexpr std::size_t kMaxMessageBytes = 2048;
/// The most bytes of one quoted piece of input (Quoted).
inline constexpr std::size_t kMaxQuotedBytes = 80;

/// `text` with its control characters written out (\n, \r, \t, other bytes below 0x20 and DEL as
/// \xNN), so that an error message quoting the input (a key, a column name, a YAML parser's
/// "unknown escape character") stays one line whatever the file held. Bytes from 0x80 up (UTF-8)
/// are kept. Longer than `max_bytes` (as written out), it is cut there and says how much was cut.
inline std::string OneLine(std::string_view text, std::size_t max_bytes = kMaxMessageBytes) {
  std::string out;
  out.reserve(std::min(text.size(), max_bytes) + 32);
  std::size_t i = 0;
  for (; i < text.size() && out.size() < max_bytes; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c != 0x7f) {
      out += text[i];
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  if (i < text.size()) {
    // cut inside a UTF-8 character (the next byte continues it): drop its first bytes too
    if ((static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) {
      while (!out.empty() && (static_cast<unsigned char>(out.back()) & 0xC0) == 0x80)
        out.pop_back();
      if (!out.empty() && static_cast<unsigned char>(out.back()) >= 0xC0) out.pop_back();
    }
    out += "… (";
    out += std::to_string(text.size());
    out += " bytes in all)";
  }
  return out;
}

/// A piece of the input quoted in a message: 'text', at most kMaxQuotedBytes of it.
inline std::string Quoted(std::string_view text) {
  std::string q(1, '\'');  // appended piecewise: g++ 12 warns (-Wrestrict) on "'" + s + "'"
  q += OneLine(text, kMaxQuotedBytes);
  q += '\'';
  return q;
}

/// `v` for a message, printf-style (`fmt` holds one floating-point conversion; default: 4
/// significant digits, e.g. "0.04", "1.2e+04").
inline std::string FormatNumber(double v, const char* fmt = "%.4g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

/// `v` with `decimals` fixed decimals while that stays short (|v| < 1e9), else 4 significant
/// digits: a time or rate from a user's file may be 1e308, which "%.1f" writes with 300 digits.
inline std::string FormatFixed(double v, int decimals = 1) {
  char buf[64];
  if (std::abs(v) < 1e9)
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  else
    std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

}  // namespace armsim::sim
