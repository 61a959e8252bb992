#include "sim/io/file_names.h"

#include <cctype>
#include <filesystem>
#include <iterator>
#include <system_error>

namespace armsim::sim {

std::string FileSafe(std::string_view label) {
  std::string s(label);
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) c = '_';
  return s;
}

std::string SafeFolderName(std::string_view label) {
  std::string s = FileSafe(label);
  if (s.empty()) return "_";
  if (s.front() == '.') s.front() = '_';  // ".", "..", ".hidden": none is a plain folder name
  return s;
}

bool CanPlaceOutputBeside(const std::string& input) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(input, ec)) return false;
  const std::filesystem::path folder =
      std::filesystem::absolute(input, ec).lexically_normal().parent_path();
  if (ec) return false;
  const auto top = folder.begin() == folder.end() ? std::filesystem::path()
                                                  : *std::next(folder.begin());  // after "/"
  return top != "dev" && top != "proc";
}

std::string NotARegularFile(const std::string& p) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  switch (st.type()) {
    case fs::file_type::regular:
      return "";
    case fs::file_type::directory:
      return "is a folder, not a file";
    case fs::file_type::fifo:
      return "is a FIFO (a named pipe), not a file";
    case fs::file_type::block:
    case fs::file_type::character:
      return "is a device, not a file";
    case fs::file_type::socket:
      return "is a socket, not a file";
    case fs::file_type::not_found:
    case fs::file_type::none:
      return ec && ec != std::errc::no_such_file_or_directory ? "not found (" + ec.message() + ")"
                                                              : "not found";
    default:
      return "is not a regular file";
  }
}

}  // namespace armsim::sim
