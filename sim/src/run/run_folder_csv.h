#pragma once

// Internal to armsim::sim: reading a run folder's files back (metrics.json, the CSVs) for
// `armsim score` (score_estimate.cc) and `armsim export` (export.cc).
#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "sim/io/chunked_reader.h"
#include "sim/io/json.h"

namespace armsim::sim::run_folder {

/// Whole lines of a file read in bounded chunks, numbered from 1, '\n' and '\r' removed.
class Lines {
 public:
  explicit Lines(const std::string& path) : in_(path) {}
  bool Next(std::string_view& line) {
    while (window_.empty()) {
      window_ = in_.Next(number_ + 1);
      if (window_.empty()) return false;
    }
    const std::size_t nl = window_.find('\n');
    line = window_.substr(0, nl);
    window_.remove_prefix(nl == std::string_view::npos ? window_.size() : nl + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++number_;
    return true;
  }
  std::size_t number() const { return number_; }

 private:
  ChunkedReader in_;
  std::string_view window_;
  std::size_t number_ = 0;
};

/// The cells of a CSV line (no quoting: the run folder's CSVs hold numbers only).
std::vector<std::string_view> Split(std::string_view line);

/// The columns of a CSV header line, by name.
struct Header {
  std::vector<std::string> names;
  std::map<std::string, std::size_t, std::less<>> at;
  explicit Header(std::string_view line);
  /// The column `name`; InputError "PATH:1: no column NAME" when the header lacks it.
  std::size_t Need(const std::string& name, const std::string& path) const;
};

/// A JSON file (InputError naming it when missing, not a file or not JSON).
Json ReadJsonFile(const std::string& path);

/// A number cell; InputError "WHERE: expected a number" otherwise.
double Number(std::string_view cell, const std::string& where);

}  // namespace armsim::sim::run_folder
