#include "sim/io/csv_format.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>

namespace armsim::sim {
namespace {

constexpr std::uint64_t kPow10[] = {1ull,         10ull,         100ull,        1000ull,
                                    10000ull,     100000ull,     1000000ull,    10000000ull,
                                    100000000ull, 1000000000ull, 10000000000ull};

// "00" … "99"
constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// v as exactly n digits, zero-padded on the left (v < 10^n)
char* WriteDigits(char* p, std::uint64_t v, int n) {
  char* const end = p + n;
  char* q = end;
  for (; n >= 2; n -= 2) {
    q -= 2;
    std::memcpy(q, kDigitPairs + 2 * (v % 100), 2);
    v /= 100;
  }
  if (n == 1) *--q = static_cast<char>('0' + v);
  return end;
}

}  // namespace

char* WriteNonFinite(char* p, double x) {
  const char* s = std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
  while (*s != '\0') *p++ = *s++;
  return p;
}

char* WriteShortest(char* p, double x) {
  if (!std::isfinite(x)) return WriteNonFinite(p, x);
  return std::to_chars(p, p + kMaxCsvField, x).ptr;
}

char* WriteFixed(char* p, double x, int decimals) {
  if (!std::isfinite(x)) return WriteNonFinite(p, x);
  const double scaled = std::abs(x) * static_cast<double>(kPow10[decimals]);
  if (!(scaled < 1e15)) return WriteShortest(p, x);
  const std::uint64_t n = static_cast<std::uint64_t>(scaled + 0.5);
  if (x < 0.0 && n != 0) *p++ = '-';
  const std::uint64_t whole = n / kPow10[decimals];
  if (whole < 10)
    *p++ = static_cast<char>('0' + whole);
  else
    p = std::to_chars(p, p + 20, whole).ptr;
  if (decimals > 0) {
    *p++ = '.';
    p = WriteDigits(p, n % kPow10[decimals], decimals);
  }
  return p;
}

char* WriteText(char* p, std::string_view s) {
  std::copy(s.begin(), s.end(), p);
  return p + s.size();
}

char* WriteQuatWxyz(char* p, const Eigen::Quaterniond& q) {
  const double sign = q.w() < 0.0 ? -1.0 : 1.0;
  const double c[4] = {q.w(), q.x(), q.y(), q.z()};
  for (int k = 0; k < 4; ++k) {
    *p++ = ',';
    p = WriteFixed(p, sign * c[k], 9);
  }
  return p;
}

}  // namespace armsim::sim
