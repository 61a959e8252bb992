#include "run/run_folder_csv.h"

#include <charconv>
#include <fstream>

#include "sim/io/errors.h"
#include "sim/io/file_names.h"

namespace armsim::sim::run_folder {

std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> cells;
  for (std::size_t at = 0;;) {
    const std::size_t c = line.find(',', at);
    cells.push_back(line.substr(at, c == std::string_view::npos ? std::string_view::npos : c - at));
    if (c == std::string_view::npos) return cells;
    at = c + 1;
  }
}

Header::Header(std::string_view line) {
  for (std::string_view c : Split(line)) {
    at[std::string(c)] = names.size();
    names.emplace_back(c);
  }
}

std::size_t Header::Need(const std::string& name, const std::string& path) const {
  const auto it = at.find(name);
  if (it == at.end()) throw InputError(path + ":1: no column " + name);
  return it->second;
}

Json ReadJsonFile(const std::string& path) {
  if (const std::string why = NotARegularFile(path); !why.empty())
    throw InputError(path + ": " + why);
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  try {
    return Json::parse(in);
  } catch (const Json::exception& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
}

double Number(std::string_view cell, const std::string& where) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (cell.empty() || ec != std::errc() || end != cell.data() + cell.size())
    throw InputError(where + ": expected a number");
  return v;
}

}  // namespace armsim::sim::run_folder
