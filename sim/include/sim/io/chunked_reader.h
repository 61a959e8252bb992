#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace armsim::sim {

/// Reads a text file, a pipe or a device in bounded chunks and hands it out as windows of whole
/// lines: memory stays at about kChunk + kMaxLine bytes whatever the input's size (a 4 GB file,
/// /dev/zero, `yes | …`), and the caller can check the header before anything more is read.
///
/// A line longer than kMaxLine bytes (newline excluded) is refused (InputError, "PATH:LINE: line
/// longer than 65536 bytes ..."): a CSV row is never that long, and without a newline (/dev/zero)
/// there is nothing to parse.
class ChunkedReader {
 public:
  static constexpr std::size_t kMaxLine = std::size_t{1} << 16;  ///< bytes, newline excluded
  static constexpr std::size_t kChunk = std::size_t{1} << 20;    ///< bytes read at a time

  /// Opens `path` (InputError: a folder, missing, unreadable). `chunk` and `max_line` are for
  /// tests and the fuzz target, which exercise the chunk boundaries with small inputs.
  explicit ChunkedReader(std::string path, std::size_t chunk = kChunk,
                         std::size_t max_line = kMaxLine);
  ~ChunkedReader();
  ChunkedReader(const ChunkedReader&) = delete;
  ChunkedReader& operator=(const ChunkedReader&) = delete;

  /// The next whole lines, each with its '\n' (the file's last line may lack it); empty at the
  /// end of the input. `line` is the number of the window's first line, for the error message
  /// of a line that is too long. The previous window's bytes are no longer valid.
  std::string_view Next(std::size_t line);
  /// The size of a regular file (for estimates); none for a stream.
  std::optional<std::size_t> file_size() const { return file_size_; }
  const std::string& path() const { return path_; }

 private:
  bool Fill();  // reads once more into the buffer; false at the end of the input
  [[noreturn]] void TooLong(std::size_t line) const;
  void CheckLines(std::string_view window, std::size_t line) const;
  std::string path_;
  std::size_t max_line_, capacity_;
  int fd_ = -1;
  std::optional<std::size_t> file_size_;
  std::unique_ptr<char[]> buf_;
  std::size_t begin_ = 0, filled_ = 0;  // [begin_, filled_): read, not yet handed out
  std::size_t scanned_ = 0;             // [begin_, scanned_) holds no newline
  bool eof_ = false;
};

}  // namespace armsim::sim
