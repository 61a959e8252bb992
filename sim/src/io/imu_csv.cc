#include "sim/io/imu_csv.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string_view>

#include "sim/io/chunked_reader.h"
#include "sim/io/errors.h"
#include "sim/io/one_line.h"

namespace armsim::sim {

namespace {

// one column a reader needs: armsim's name, BROAD's short name
struct Field {
  const char* name;
  const char* short_name;
  bool optional;                // may be missing from the header (the value is then 0)
  bool may_be_nonfinite;        // NaN/Inf accepted (counted) rather than an error
  const char* alias = nullptr;  // --columns: the header's own name for it (then the only one)
};
constexpr int kNoColumn = -1;

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(Trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

[[noreturn]] void Fail(const std::string& path, std::size_t line, const std::string& column,
                       const std::string& what) {
  std::string msg = path;
  if (line > 0) msg += ":" + std::to_string(line);
  msg += ": ";
  if (!column.empty()) msg += "column " + Quoted(column) + ": ";
  throw std::runtime_error(sim::OneLine(msg + what));
}

bool IsSpace(char c) { return c == ' ' || c == '\t'; }

// Eight ASCII digits (a little-endian load) as their value.
std::uint32_t EightDigits(std::uint64_t v) {
  v -= 0x3030303030303030ull;
  v = (v * 10) + (v >> 8);
  v = (((v & 0x000000FF000000FFull) * (100 + (1000000ull << 32))) +
       (((v >> 16) & 0x000000FF000000FFull) * (1 + (10000ull << 32)))) >>
      32;
  return static_cast<std::uint32_t>(v);
}

// 1, 10, …, 10^8
constexpr std::uint64_t kPow10Int[] = {1ull,      10ull,      100ull,      1000ull,     10000ull,
                                       100000ull, 1000000ull, 10000000ull, 100000000ull};

// The value of the n ≤ 8 ASCII digits at the start of the little-endian word v: the bytes after
// them are replaced by leading '0's, which do not change the value.
std::uint64_t FirstDigits(std::uint64_t v, int n) {
  if (n == 0) return 0;
  const int shift = 8 * (8 - n);
  if (shift > 0) v = (v << shift) | (0x3030303030303030ull >> (64 - shift));
  return EightDigits(v);
}

// Appends the digits at p to m; returns the end. Where 16 bytes can be read, the run is found
// with one SSE2 compare and converted eight digits at a time, without a branch per digit.
const char* ReadDigits(const char* p, const char* last, std::uint64_t& m) {
#if defined(__SSE2__)
  while (last - p >= 16) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
    const __m128i d = _mm_sub_epi8(v, _mm_set1_epi8('0'));
    const __m128i nine = _mm_set1_epi8(9);
    const __m128i is_digit = _mm_cmpeq_epi8(_mm_max_epu8(d, nine), nine);
    const unsigned not_digit = ~static_cast<unsigned>(_mm_movemask_epi8(is_digit)) & 0xFFFFu;
    const int n = not_digit == 0 ? 16 : __builtin_ctz(not_digit);
    std::uint64_t lo, hi;
    std::memcpy(&lo, p, 8);
    std::memcpy(&hi, p + 8, 8);
    if (n <= 8) {
      m = m * kPow10Int[n] + FirstDigits(lo, n);
    } else {
      m = (m * kPow10Int[8] + EightDigits(lo)) * kPow10Int[n - 8] + FirstDigits(hi, n - 8);
    }
    p += n;
    if (n < 16) return p;
  }
#endif
  while (p < last && static_cast<unsigned>(*p - '0') < 10u) {
    m = 10 * m + static_cast<unsigned>(*p - '0');
    ++p;
  }
  return p;
}

// std::from_chars(first, last, x) for the common CSV number, [-]digits[.digits] with at most 19
// digits: the digits as an integer m ≤ 2^53 and k ≤ 22 decimals give x = ±m / 10^k, one
// correctly rounded division of two exact doubles (Clinger's fast path), so the result is
// bit-identical to from_chars. Anything else (exponents, long mantissas, nan, inf, a lone '.')
// goes to from_chars itself.
std::from_chars_result ParseDouble(const char* first, const char* last, double& x) {
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                      1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                      1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const char* p = first;
  const bool negative = p < last && *p == '-';
  if (negative) ++p;
  std::uint64_t m = 0;
  const char* const int_begin = p;
  p = ReadDigits(p, last, m);
  const std::ptrdiff_t int_digits = p - int_begin;
  std::ptrdiff_t decimals = 0;
  if (p < last && *p == '.') {
    const char* const frac_begin = ++p;
    p = ReadDigits(p, last, m);
    decimals = p - frac_begin;
    if (decimals == 0) return std::from_chars(first, last, x);  // "1." : from_chars decides
  }
  if (int_digits == 0 || int_digits + decimals > 19 || decimals > 22 ||
      m > (std::uint64_t{1} << 53) || (p < last && (*p == 'e' || *p == 'E')))
    return std::from_chars(first, last, x);
  const double v = static_cast<double>(m) / kPow10[decimals];
  x = negative ? -v : v;
  return {p, std::errc()};
}

const char* FindComma(const char* s, const char* q) {
  const void* c = std::memchr(s, ',', static_cast<std::size_t>(q - s));
  return c != nullptr ? static_cast<const char*>(c) : q;
}

// What a data row's problem was, kept until the column count is known (a wrong count is reported
// first, as the row is then not the header's shape at all).
enum class CellProblem { kNone, kEmpty, kNotNumber, kOutOfRange, kNotFinite };

// The parser shared by the readers: header by name, rows into the fields' doubles. `on_row(v,
// line, first_nonfinite_field)` receives each data row (time increasing is checked here: field 0 is
// the time); `on_reserve(rows)` an estimate of the row count before the first row.
//
// Each row is first tried on a fast path (cells straight through std::from_chars up to the
// comma or line end); a row it does not accept as it stands — a blank line, an odd cell, a wrong
// column count — goes through the careful path that finds the reason and names it.
template <std::size_t N, class OnReserve, class OnRow>
void ParseCsv(const std::string& path, const std::array<Field, N>& fields, const char* empty_hint,
              bool* short_style_out, OnReserve&& on_reserve, OnRow&& on_row) {
  // read in bounded windows of whole lines (ChunkedReader): the header is checked before more
  // than a chunk is read, and memory does not grow with the input
  ChunkedReader in(path);
  const char* p = nullptr;
  const char* end = nullptr;
  std::size_t line_no = 0;
  std::string_view prev_time_text;  // a view into the window, or into prev_time_store
  std::string prev_time_store;
  std::string header_store;
  const auto more = [&]() {  // true while there are lines: the next window once this one is read
    if (p < end) return true;
    if (prev_time_text.data() != prev_time_store.data()) {  // about to be overwritten
      prev_time_store.assign(prev_time_text);
      prev_time_text = prev_time_store;
    }
    const std::string_view w = in.Next(line_no + 1);
    p = w.data(), end = w.data() + w.size();
    return p < end;
  };

  // header: the first non-blank line
  std::string_view header_line;
  while (more()) {
    const char* nl =
        static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    const char* le = nl != nullptr ? nl : end;
    ++line_no;
    const std::string_view line(p, static_cast<std::size_t>(le - p));
    p = nl != nullptr ? nl + 1 : end;
    if (!Trim(line).empty()) {
      header_store.assign(line);  // the window moves on; the names are kept
      header_line = header_store;
      break;
    }
  }
  if (header_line.empty())
    Fail(path, 1, "", std::string("empty file: expected a header line (") + empty_hint + ")");
  if (header_line.substr(0, 3) == "\xEF\xBB\xBF") header_line.remove_prefix(3);  // UTF-8 BOM
  const std::vector<std::string_view> header = Split(header_line);
  const std::size_t header_line_no = line_no;

  // the column of each field; short names when the file uses them (for messages)
  std::array<int, N> col;
  col.fill(kNoColumn);
  bool short_style = false;
  for (std::size_t f = 0; f < N; ++f) {
    for (std::size_t c = 0; c < header.size(); ++c) {
      const bool is_alias = fields[f].alias != nullptr && header[c] == fields[f].alias;
      const bool is_long = fields[f].alias == nullptr && header[c] == fields[f].name;
      const bool is_short = fields[f].alias == nullptr && header[c] == fields[f].short_name;
      if (!is_alias && !is_long && !is_short) continue;
      if (col[f] != kNoColumn) {
        Fail(path, header_line_no, std::string(header[c]),
             "appears twice in the header (columns " + std::to_string(col[f] + 1) + " and " +
                 std::to_string(c + 1) + ")");
      }
      col[f] = static_cast<int>(c);
      if (f == 0) short_style = is_short;
    }
  }
  if (short_style_out != nullptr) *short_style_out = short_style;
  auto name_of = [&](std::size_t f) {
    if (fields[f].alias != nullptr) return std::string(fields[f].alias);
    return std::string(short_style ? fields[f].short_name : fields[f].name);
  };
  for (std::size_t f = 0; f < N; ++f) {
    if (col[f] != kNoColumn || fields[f].optional) continue;
    if (fields[f].alias != nullptr)
      Fail(path, header_line_no, fields[f].alias,
           std::string("missing from the header (--columns ") + fields[f].name + "=" +
               fields[f].alias + ")");
    std::string names, short_names;
    for (std::size_t g = 0; g < N; ++g) {
      if (fields[g].optional) continue;
      if (!names.empty()) names += ',', short_names += ',';
      names += fields[g].name;
      short_names += fields[g].short_name;
    }
    const std::string needs = names == short_names ? names : names + " or " + short_names;
    // one column: perhaps another separator (a spreadsheet's ';', a tab)
    std::string hint;
    if (header.size() == 1)
      for (const char sep : {';', '\t', '|'})
        if (header_line.find(sep) != std::string_view::npos) {
          hint = std::string("; the header has no ',' but has ") +
                 (sep == '\t' ? "tabs" : std::string("'") + sep + "'") +
                 ": the columns must be separated by commas";
          break;
        }
    if (hint.empty()) hint = "; a file with its own names: map them with --columns COLUMN=NAME,...";
    Fail(path, header_line_no, name_of(f), "missing from the header (needs " + needs + ")" + hint);
  }
  // header column → field (or none)
  const std::size_t ncols = header.size();
  std::vector<int> field_of_col(ncols, kNoColumn);
  for (std::size_t f = 0; f < N; ++f)
    if (col[f] != kNoColumn) field_of_col[static_cast<std::size_t>(col[f])] = static_cast<int>(f);
  std::array<bool, N> lenient{};
  for (std::size_t f = 0; f < N; ++f) lenient[f] = fields[f].may_be_nonfinite;
  const bool lenient_anywhere = std::find(lenient.begin(), lenient.end(), true) != lenient.end();

  // rows: an upper estimate from the first data line's length (half of it per row), for the
  // caller's reserve(): address space the rows do not use is never touched, a reallocation would
  // copy everything read so far
  if (in.file_size() && more()) {  // a stream has no size: its rows are not estimated
    const char* nl =
        static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    const std::size_t first_len = nl != nullptr ? static_cast<std::size_t>(nl - p) + 1 : 0;
    const std::size_t left = *in.file_size();  // an upper bound of what is left
    if (first_len > 0) on_reserve(left / std::max<std::size_t>(first_len / 2, 8) + 16);
  }

  std::array<double, N> v{};
  std::size_t rows = 0;
  std::size_t prev_line = 0;
  double prev_time = 0.0;
  while (more()) {
    ++line_no;
    int first_nonfinite = -1;
    std::string_view time_text;
    const char* next = nullptr;  // start of the next line once this one is parsed

    // fast path
    {
      // the file's pages come from the page cache, not the CPU's: ask for the rows ahead early
      // (a row is about two cache lines; without this the parser waits on memory)
      __builtin_prefetch(p + 1024);
      __builtin_prefetch(p + 1024 + 64);
      const char* s = p;
      std::size_t c = 0;
      for (;; ++c) {
        if (c >= ncols) break;
        const int f = field_of_col[c];
        const char* b = s;
        if (f == kNoColumn) {
          while (b < end && *b != ',' && *b != '\n') ++b;
        } else {
          const char* a = s;
          while (a < end && IsSpace(*a)) ++a;
          const char* digits = a < end && *a == '+' ? a + 1 : a;
          double x = 0.0;
          const auto res = ParseDouble(digits, end, x);
          if (res.ec != std::errc()) break;
          const std::size_t fi = static_cast<std::size_t>(f);
          if (!std::isfinite(x)) {
            if (!lenient[fi]) break;
            if (first_nonfinite < 0) first_nonfinite = f;
          }
          v[fi] = x;
          if (f == 0) time_text = std::string_view(a, static_cast<std::size_t>(res.ptr - a));
          b = res.ptr;
          while (b < end && IsSpace(*b)) ++b;
        }
        if (b < end && *b == ',') {
          s = b + 1;
          continue;
        }
        if (c + 1 != ncols) break;
        if (b == end) {
          next = end;
        } else if (*b == '\n') {
          next = b + 1;
        } else if (*b == '\r' && (b + 1 == end || b[1] == '\n')) {
          next = b + 1 == end ? end : b + 2;
        }
        break;
      }
    }

    if (next == nullptr) {  // the careful path: one line, every problem named
      const char* nl =
          static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
      const char* q = nl != nullptr ? nl : end;  // line end
      next = nl != nullptr ? nl + 1 : end;
      if (q > p && q[-1] == '\r') --q;
      {  // blank line?
        const char* s = p;
        while (s < q && IsSpace(*s)) ++s;
        if (s == q) {
          p = next;
          continue;
        }
      }
      CellProblem problem = CellProblem::kNone;
      std::size_t problem_field = 0;
      std::string_view problem_cell;
      first_nonfinite = -1;
      std::size_t c = 0;
      const char* s = p;
      for (;;) {
        const int f = c < ncols ? field_of_col[c] : kNoColumn;
        const char* cell_end = FindComma(s, q);
        if (f != kNoColumn) {
          const std::size_t fi = static_cast<std::size_t>(f);
          const std::string_view cell =
              Trim(std::string_view(s, static_cast<std::size_t>(cell_end - s)));
          std::string_view digits = cell;
          if (digits.size() > 1 && digits.front() == '+') digits.remove_prefix(1);
          double x = 0.0;
          const auto res = std::from_chars(digits.data(), digits.data() + digits.size(), x);
          CellProblem here = CellProblem::kNone;
          if (cell.empty())
            here = CellProblem::kEmpty;
          else if (res.ec == std::errc::result_out_of_range)
            here = CellProblem::kOutOfRange;
          else if (res.ec != std::errc() || res.ptr != digits.data() + digits.size())
            here = CellProblem::kNotNumber;
          else if (!std::isfinite(x) && !lenient[fi])
            here = CellProblem::kNotFinite;
          if (here == CellProblem::kNone) {
            v[fi] = x;
            if (!std::isfinite(x) && first_nonfinite < 0) first_nonfinite = f;
            if (f == 0) time_text = cell;
          } else if (problem == CellProblem::kNone) {
            problem = here;
            problem_field = fi;
            problem_cell = cell;
          }
        }
        ++c;
        if (cell_end == q) break;
        s = cell_end + 1;
      }
      if (c != ncols) {
        Fail(path, line_no, "",
             "expected " + std::to_string(ncols) + " columns as in the header, found " +
                 std::to_string(c));
      }
      const std::string cell(problem_cell);
      switch (problem) {
        case CellProblem::kNone:
          break;
        case CellProblem::kEmpty:
          Fail(path, line_no, name_of(problem_field), "empty value");
        case CellProblem::kOutOfRange:
          Fail(path, line_no, name_of(problem_field), Quoted(cell) + " is out of range");
        case CellProblem::kNotNumber:
          Fail(path, line_no, name_of(problem_field), Quoted(cell) + " is not a number");
        case CellProblem::kNotFinite:
          Fail(path, line_no, name_of(problem_field),
               Quoted(cell) + " is not a finite number" +
                   (problem_field == 0 && lenient_anywhere ? " (a time must be finite)" : ""));
      }
    }

    for (std::size_t f = 0; f < N; ++f)
      if (col[f] == kNoColumn) v[f] = 0.0;
    if (rows > 0 && !(v[0] > prev_time)) {
      Fail(path, line_no, name_of(0),
           "time " + std::string(time_text) + " s does not increase (line " +
               std::to_string(prev_line) + " has " + std::string(prev_time_text) + " s)");
    }
    if (static_cast<std::size_t>(next - p) > ChunkedReader::kMaxLine + 2)
      Fail(path, line_no, "",
           "line longer than " + std::to_string(ChunkedReader::kMaxLine) + " bytes");
    on_row(v, line_no, first_nonfinite);
    ++rows;
    prev_time = v[0];
    prev_line = line_no;
    prev_time_text = time_text;
    p = next;
  }
  if (rows == 0) Fail(path, line_no + 1, "", "no data rows after the header");
}

constexpr std::array<Field, 10> kImuFields = {{{"t_s", "t", false, false},
                                               {"gyr_x_radps", "gx", false, false},
                                               {"gyr_y_radps", "gy", false, false},
                                               {"gyr_z_radps", "gz", false, false},
                                               {"acc_x_mps2", "ax", false, false},
                                               {"acc_y_mps2", "ay", false, false},
                                               {"acc_z_mps2", "az", false, false},
                                               {"mag_x_uT", "mx", false, false},
                                               {"mag_y_uT", "my", false, false},
                                               {"mag_z_uT", "mz", false, false}}};

constexpr std::array<Field, 6> kReferenceFields = {{{"t_s", "t", false, false},
                                                    {"qw", "qw", false, true},
                                                    {"qx", "qx", false, true},
                                                    {"qy", "qy", false, true},
                                                    {"qz", "qz", false, true},
                                                    {"movement", "movement", false, false}}};

}  // namespace

void AdviseHugePages(const void* data, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{1} << 21;
  if (bytes < 2 * kHuge) return;
  const std::uintptr_t a = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t lo = (a + kHuge - 1) & ~(kHuge - 1), hi = (a + bytes) & ~(kHuge - 1);
  if (hi > lo) ::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);  // a hint only
}

namespace {

// ReadImuCsv and ForEachImuSample: `on_sample(sample, line)` for each row; `on_reserve(rows)` an
// upper estimate of the row count first.
template <class OnReserve, class OnSample>
void ParseImuCsv(const std::string& path, const ImuCsvOptions& options, ImuCsvReport* report,
                 OnReserve&& on_reserve, OnSample&& on_sample) {
  std::array<Field, kImuFields.size()> fields = kImuFields;
  for (std::size_t f = 1; f < fields.size(); ++f)
    fields[f].may_be_nonfinite = options.allow_nonfinite;
  for (std::size_t f = 7; f < fields.size(); ++f) fields[f].optional = !options.require_mag;
  for (Field& f : fields)  // --columns: the file's own names (the strings outlive the parse)
    if (const auto it = options.format.columns.find(f.name); it != options.format.columns.end())
      f.alias = it->second.c_str();
  ImuCsvReport local;
  ImuCsvReport& r = report != nullptr ? *report : local;
  r = ImuCsvReport{};
  ParseCsv(path, fields, "t_s,gyr_x_radps,...,mag_z_uT or t,gx,...,mz", &r.short_names, on_reserve,
           [&](const std::array<double, 10>& v, std::size_t line, int first_nonfinite) {
             tracker::ImuSample s;
             s.t_s = v[0] * options.format.time_unit_s;
             s.gyr_radps = {v[1], v[2], v[3]};
             s.acc_mps2 = {v[4], v[5], v[6]};
             s.mag_uT = {v[7], v[8], v[9]};
             if (first_nonfinite >= 0 && r.nonfinite_rows++ == 0) {
               r.first_nonfinite_line = line;
               const Field& f = fields[static_cast<std::size_t>(first_nonfinite)];
               r.first_nonfinite_column = r.short_names ? f.short_name : f.name;
             }
             on_sample(s, line);
           });
}

}  // namespace

std::vector<tracker::ImuSample> ReadImuCsv(const std::string& path, const ImuCsvOptions& options,
                                           ImuCsvReport* report) {
  std::vector<tracker::ImuSample> samples;
  ParseImuCsv(
      path, options, report,
      [&](std::size_t rows) {
        samples.reserve(rows);
        AdviseHugePages(samples.data(), rows * sizeof(tracker::ImuSample));
        if (report != nullptr) report->lines.reserve(rows);
      },
      [&](const tracker::ImuSample& s, std::size_t line) {
        samples.push_back(s);
        if (report != nullptr) report->lines.push_back(static_cast<std::uint32_t>(line));
      });
  return samples;
}

void ForEachImuSample(const std::string& path, const ImuCsvOptions& options, ImuCsvReport* report,
                      const std::function<void(const tracker::ImuSample&, std::size_t)>& on_sample,
                      const std::function<void(std::size_t)>& on_reserve) {
  ParseImuCsv(
      path, options, report,
      [&](std::size_t rows) {
        if (on_reserve) on_reserve(rows);
      },
      on_sample);
}

std::map<std::string, std::string> ParseColumnMap(const std::string& spec) {
  std::map<std::string, std::string> out;
  std::string known, known_short;
  for (const Field& f : kImuFields) {
    known += known.empty() ? "" : ", ", known += f.name;
    known_short += known_short.empty() ? "" : ", ", known_short += f.short_name;
  }
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t comma = std::min(spec.find(',', start), spec.size());
    const std::string item = spec.substr(start, comma - start);
    start = comma + 1;
    if (item.empty()) continue;
    const std::size_t eq = item.find('=');
    const std::string key = std::string(Trim(item.substr(0, eq)));
    const std::string name =
        eq == std::string::npos ? "" : std::string(Trim(std::string_view(item).substr(eq + 1)));
    if (name.empty())
      throw InputError("--columns: " + Quoted(item) + ": expected COLUMN=HEADER_NAME");
    const Field* field = nullptr;
    for (const Field& f : kImuFields)
      if (key == f.name || key == f.short_name) field = &f;
    if (field == nullptr)
      throw InputError("--columns: " + Quoted(key) + " is not one of armsim's columns (" + known +
                       ", or " + known_short + ")");
    if (!out.emplace(field->name, name).second)
      throw InputError("--columns: " + Quoted(key) + " is given twice");
  }
  return out;
}

ReferenceCsv ReadReferenceCsv(const std::string& path) {
  ReferenceCsv ref;
  bool short_style = false;
  ParseCsv(
      path, kReferenceFields, "t,qw,qx,qy,qz,movement", &short_style,
      [&](std::size_t rows) {
        ref.rows.reserve(rows);
        ref.lines.reserve(rows);
      },
      [&](const std::array<double, 6>& v, std::size_t line, int) {
        if (v[5] != 0.0 && v[5] != 1.0) {
          char buf[32];
          const auto r = std::to_chars(buf, buf + sizeof buf, v[5]);
          Fail(path, line, "movement", "'" + std::string(buf, r.ptr) + "' must be 0 or 1");
        }
        ReferenceRow& row = ref.rows.emplace_back();
        row.t_s = v[0];
        for (int k = 0; k < 4; ++k) row.wxyz[k] = v[static_cast<std::size_t>(k) + 1];
        row.movement = v[5] == 1.0;
        ref.lines.push_back(static_cast<std::uint32_t>(line));
      });
  return ref;
}

double MedianRateHz(const std::vector<tracker::ImuSample>& samples) {
  if (samples.size() < 2) return 0.0;
  std::vector<double> dt(samples.size() - 1);
  for (std::size_t i = 0; i + 1 < samples.size(); ++i) dt[i] = samples[i + 1].t_s - samples[i].t_s;
  const auto mid = dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2);
  std::nth_element(dt.begin(), mid, dt.end());
  return *mid > 0.0 ? 1.0 / *mid : 0.0;
}

namespace {
constexpr double kDegPerSecondLimit_radps = 35.0;  // ≈ 2000°/s: no arm sustains it
constexpr double kSustained_s = 0.1;               // … for this long (and ≥ 3 samples)
constexpr double kAccMedianMin_mps2 = 5.0, kAccMedianMax_mps2 = 20.0;  // median |a| plausible
// The slow-turn check. A turn of the accelerometer's gravity direction by kTurnRad, with |a|
// within kQuasiStatic of its value at the start (little linear acceleration) and within
// kTurnWindow_s, is predicted from the gyro read as rad/s and read as deg/s; a reading whose
// prediction explains the turn (lands within half of it from the accelerometer's new direction)
// and lands at least twice as close as the other's gets the turn's vote. A recording whose votes
// go mostly (over kDegreesShare) to deg/s is refused.
constexpr double kTurnRad = 2.0 * 3.14159265358979323846 / 180.0;  // 2°: above accel noise
constexpr double kTurnWindow_s = 1.0, kMaxStep_s = 0.1, kQuasiStatic = 0.05;
constexpr double kDegreesShare = 2.0 / 3.0;
constexpr std::size_t kMinVotes = 10, kMaxTurns = 4096;
constexpr double kRadPerDegree = 3.14159265358979323846 / 180.0;

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

void ImuUnitsCheck::Turns(const tracker::ImuSample& s) {
  if (turns_ >= kMaxTurns) return;  // enough evidence: the rest of a long file costs nothing
  const double n = s.acc_mps2.norm();
  if (!std::isfinite(n) || !(n > 0.0) || !s.gyr_radps.allFinite()) {
    turn_open_ = false;
    return;
  }
  const Eigen::Vector3d dir = s.acc_mps2 / n;
  const double dt = s.t_s - turn_last_t_;
  turn_last_t_ = s.t_s;
  if (!turn_open_ || !(dt > 0.0) || dt > kMaxStep_s ||
      std::abs(n - turn_norm_) > kQuasiStatic * turn_norm_) {
    turn_open_ = true, turn_dir_ = dir, turn_norm_ = n, turn_t_ = s.t_s;
    turn_q_ = turn_q_deg_ = Eigen::Quaterniond::Identity();
    return;
  }
  const Eigen::Vector3d w = s.gyr_radps * dt;  // the sensor's turn over this step, as rad/s
  const double a = w.norm();
  if (a > 0.0) {
    const Eigen::Vector3d axis = w / a;
    turn_q_ = (turn_q_ * Eigen::Quaterniond(Eigen::AngleAxisd(a, axis))).normalized();
    turn_q_deg_ =
        (turn_q_deg_ * Eigen::Quaterniond(Eigen::AngleAxisd(a * kRadPerDegree, axis))).normalized();
  }
  if (const double turn = AngleBetween(turn_dir_, dir); turn >= kTurnRad) {
    // a direction fixed in the world, as the sensor turned by q sees it: q⁻¹ d q
    const double off_rad = AngleBetween(turn_q_.conjugate() * turn_dir_, dir);
    const double off_deg = AngleBetween(turn_q_deg_.conjugate() * turn_dir_, dir);
    ++turns_;
    // a reading votes when its prediction explains the turn (lands within half of it) and
    // lands at least twice as close as the other's
    if (off_deg < 0.5 * turn && off_deg < 0.5 * off_rad) ++votes_deg_;
    if (off_rad < 0.5 * turn && off_rad < 0.5 * off_deg) ++votes_rad_;
    turn_open_ = false;
  } else if (s.t_s - turn_t_ > kTurnWindow_s) {
    turn_open_ = false;  // too slow a turn to compare: start again
  }
}

void ImuUnitsCheck::Reserve(std::size_t rows) {
  norms2_.reserve(rows);
  AdviseHugePages(norms2_.data(), rows * sizeof(float));
}

void ImuUnitsCheck::Add(const tracker::ImuSample& s, std::size_t line) {
  const double w = s.gyr_radps.norm();
  if (std::isfinite(w) && w > kDegPerSecondLimit_radps) {
    if (run_ == 0) run_line_ = line, run_t_ = s.t_s, peak_ = 0.0;
    ++run_;
    peak_ = std::max(peak_, w);
    if (run_ >= 3 && s.t_s - run_t_ >= kSustained_s) {
      throw ImuUnitsError(path_ + ":" + std::to_string(run_line_) + ": columns " +
                          (*short_ ? "gx,gy,gz" : "gyr_x_radps,gyr_y_radps,gyr_z_radps") +
                          ": |angular rate| stays above " + FormatNumber(kDegPerSecondLimit_radps) +
                          " for " + FormatFixed(s.t_s - run_t_, 2) + " s from this line (up to " +
                          FormatNumber(peak_) +
                          "): expected rad/s; these look like deg/s (multiply by pi/180)");
    }
  } else {
    run_ = 0;
  }
  const double a2 = s.acc_mps2.squaredNorm();  // the median of |a|² is the median |a|, squared
  if (std::isfinite(a2)) norms2_.push_back(static_cast<float>(a2));
  Turns(s);
}

void ImuUnitsCheck::Finish() {
  FinishAccel();
  FinishTurns();
}

void ImuUnitsCheck::FinishAccel() {
  if (norms2_.empty()) return;
  const auto mid = norms2_.begin() + static_cast<std::ptrdiff_t>(norms2_.size() / 2);
  std::nth_element(norms2_.begin(), mid, norms2_.end());
  const double median = std::sqrt(static_cast<double>(*mid));
  std::vector<float>().swap(norms2_);  // the memory goes back before the caller goes on
  if (median >= kAccMedianMin_mps2 && median <= kAccMedianMax_mps2) return;
  std::string hint;
  if (median >= 0.5 && median <= 2.0) hint = "; these look like g (multiply by 9.80665)";
  if (median >= 500.0 && median <= 2000.0) hint = "; these look like mg (multiply by 0.00980665)";
  throw ImuUnitsError(
      path_ + ": columns " + (*short_ ? "ax,ay,az" : "acc_x_mps2,acc_y_mps2,acc_z_mps2") +
      ": the median |specific force| is " + FormatNumber(median) +
      ", expected m/s² (about 9.81 at rest; plausible " + FormatNumber(kAccMedianMin_mps2) + "–" +
      FormatNumber(kAccMedianMax_mps2) + ")" + hint);
}

void ImuUnitsCheck::FinishTurns() {
  const std::size_t votes = votes_deg_ + votes_rad_;
  if (votes < kMinVotes) return;  // too few slow turns to tell (a still or a fast recording)
  if (!(static_cast<double>(votes_deg_) > kDegreesShare * static_cast<double>(votes))) return;
  throw ImuUnitsError(path_ + ": columns " +
                      (*short_ ? "gx,gy,gz" : "gyr_x_radps,gyr_y_radps,gyr_z_radps") + ": in " +
                      std::to_string(votes_deg_) + " of " + std::to_string(votes) +
                      " slow turns the gyro read as deg/s predicts the accelerometer's gravity "
                      "direction better than read as rad/s: expected rad/s; these look like deg/s "
                      "(multiply by pi/180)");
}

void CheckImuUnits(const std::string& path, const std::vector<tracker::ImuSample>& samples,
                   const ImuCsvReport& report) {
  ImuUnitsCheck units(path, &report.short_names);
  units.Reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
    units.Add(samples[i], i < report.lines.size() ? report.lines[i] : i + 2);
  units.Finish();
}

}  // namespace armsim::sim
