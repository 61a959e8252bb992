#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace armsim::sim {

/// The JSON of every output (metrics.json, score and calibration files): keys keep the order
/// they were written in, so files diff cleanly.
using Json = nlohmann::ordered_json;

/// `j` as text for a file: bytes that are not UTF-8 (a file name, a label from a file) become
/// U+FFFD instead of an exception (JSON text is UTF-8). indent < 0: one line.
inline std::string DumpJson(const nlohmann::ordered_json& j, int indent = 2) {
  return j.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}
inline std::string DumpJson(const nlohmann::json& j, int indent = 2) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace armsim::sim
