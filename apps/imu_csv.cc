#include "imu_csv.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string_view>

namespace armsim::apps {

namespace {

// one column the reader needs: armsim's name, BROAD's short name
struct Field {
  const char* name;
  const char* short_name;
  bool mag;
};
constexpr std::array<Field, 10> kFields = {{{"t_s", "t", false},
                                            {"gyr_x_radps", "gx", false},
                                            {"gyr_y_radps", "gy", false},
                                            {"gyr_z_radps", "gz", false},
                                            {"acc_x_mps2", "ax", false},
                                            {"acc_y_mps2", "ay", false},
                                            {"acc_z_mps2", "az", false},
                                            {"mag_x_uT", "mx", true},
                                            {"mag_y_uT", "my", true},
                                            {"mag_z_uT", "mz", true}}};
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
  if (!column.empty()) msg += "column '" + column + "': ";
  throw std::runtime_error(msg + what);
}

}  // namespace

std::vector<tracker::ImuSample> ReadImuCsv(const std::string& path, const ImuCsvOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) Fail(path, 0, "", "is a directory, not a CSV file");
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, 0, "", std::string("cannot open: ") + std::strerror(errno));

  std::string line;
  std::size_t line_no = 0;
  // header: the first non-blank line
  std::vector<std::string_view> header;
  std::string header_line;
  while (std::getline(in, line)) {
    ++line_no;
    if (!Trim(line).empty()) {
      header_line = line;
      break;
    }
  }
  if (header_line.empty()) {
    Fail(path, 1, "",
         "empty file: expected a header line (t_s,gyr_x_radps,...,mag_z_uT or t,gx,...,mz)");
  }
  if (header_line.rfind("\xEF\xBB\xBF", 0) == 0) header_line.erase(0, 3);  // UTF-8 BOM
  header = Split(header_line);
  const std::size_t header_line_no = line_no;

  // the column of each field; short names when the file uses them (for messages)
  std::array<int, kFields.size()> col;
  col.fill(kNoColumn);
  bool short_style = false;
  for (std::size_t f = 0; f < kFields.size(); ++f) {
    for (std::size_t c = 0; c < header.size(); ++c) {
      const bool is_long = header[c] == kFields[f].name;
      const bool is_short = header[c] == kFields[f].short_name;
      if (!is_long && !is_short) continue;
      if (col[f] != kNoColumn) {
        Fail(path, header_line_no, std::string(header[c]),
             "appears twice in the header (columns " + std::to_string(col[f] + 1) + " and " +
                 std::to_string(c + 1) + ")");
      }
      col[f] = static_cast<int>(c);
      if (f == 0) short_style = is_short;
    }
  }
  auto name_of = [&](std::size_t f) {
    return std::string(short_style ? kFields[f].short_name : kFields[f].name);
  };
  auto required = [&](std::size_t f) { return !kFields[f].mag || options.require_mag; };
  for (std::size_t f = 0; f < kFields.size(); ++f) {
    if (col[f] != kNoColumn || !required(f)) continue;
    std::string names, short_names;
    for (std::size_t g = 0; g < kFields.size(); ++g) {
      if (!required(g)) continue;
      if (!names.empty()) names += ',', short_names += ',';
      names += kFields[g].name;
      short_names += kFields[g].short_name;
    }
    Fail(path, header_line_no, name_of(f),
         "missing from the header (needs " + names + " or " + short_names + ")");
  }

  std::vector<tracker::ImuSample> samples;
  std::array<double, kFields.size()> v{};
  std::size_t prev_line = 0;
  std::string prev_time_text;
  while (std::getline(in, line)) {
    ++line_no;
    if (Trim(line).empty()) continue;
    const std::vector<std::string_view> cells = Split(line);
    if (cells.size() != header.size()) {
      Fail(path, line_no, "",
           "expected " + std::to_string(header.size()) + " columns as in the header, found " +
               std::to_string(cells.size()));
    }
    for (std::size_t f = 0; f < kFields.size(); ++f) {
      if (col[f] == kNoColumn) {
        v[f] = 0.0;
        continue;
      }
      std::string_view cell = cells[static_cast<std::size_t>(col[f])];
      if (cell.empty()) Fail(path, line_no, name_of(f), "empty value");
      std::string_view digits = cell;
      if (digits.size() > 1 && digits.front() == '+') digits.remove_prefix(1);
      double x = 0.0;
      const auto res = std::from_chars(digits.data(), digits.data() + digits.size(), x);
      if (res.ec == std::errc::result_out_of_range) {
        Fail(path, line_no, name_of(f), "'" + std::string(cell) + "' is out of range");
      }
      if (res.ec != std::errc() || res.ptr != digits.data() + digits.size()) {
        Fail(path, line_no, name_of(f), "'" + std::string(cell) + "' is not a number");
      }
      if (!std::isfinite(x)) {
        Fail(path, line_no, name_of(f), "'" + std::string(cell) + "' is not a finite number");
      }
      v[f] = x;
    }
    const std::string_view time_text = cells[static_cast<std::size_t>(col[0])];
    if (!samples.empty() && !(v[0] > samples.back().t_s)) {
      Fail(path, line_no, name_of(0),
           "time " + std::string(time_text) + " s does not increase (line " +
               std::to_string(prev_line) + " has " + prev_time_text + " s)");
    }
    tracker::ImuSample s;
    s.t_s = v[0];
    s.gyr_radps = {v[1], v[2], v[3]};
    s.acc_mps2 = {v[4], v[5], v[6]};
    s.mag_uT = {v[7], v[8], v[9]};
    samples.push_back(s);
    prev_line = line_no;
    prev_time_text = time_text;
  }
  if (in.bad()) Fail(path, line_no, "", std::string("read error: ") + std::strerror(errno));
  if (samples.empty()) Fail(path, line_no + 1, "", "no data rows after the header");
  return samples;
}

double MedianRateHz(const std::vector<tracker::ImuSample>& samples) {
  if (samples.size() < 2) return 0.0;
  std::vector<double> dt(samples.size() - 1);
  for (std::size_t i = 0; i + 1 < samples.size(); ++i) dt[i] = samples[i + 1].t_s - samples[i].t_s;
  const auto mid = dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2);
  std::nth_element(dt.begin(), mid, dt.end());
  return *mid > 0.0 ? 1.0 / *mid : 0.0;
}

}  // namespace armsim::apps
