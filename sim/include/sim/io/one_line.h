#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace armsim::sim {

/// `text` with its control characters written out (\n, \r, \t, other bytes below 0x20 and DEL as
/// \xNN), so that an error message quoting the input (a key, a column name, a YAML parser's
/// "unknown escape character") stays one line whatever the file held. Bytes from 0x80 up (UTF-8)
/// are kept.
inline std::string OneLine(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c != 0x7f) {
      out += ch;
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
  return out;
}

/// `v` for a message, printf-style (`fmt` holds one floating-point conversion; default: 4
/// significant digits, e.g. "0.04", "1.2e+04").
inline std::string FormatNumber(double v, const char* fmt = "%.4g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace armsim::sim
