#pragma once

#include <string>
#include <string_view>

namespace armsim::sim {

/// Writes `content` to `path` so that a reader never sees a partial file: the bytes go to a
/// temporary file in the same folder, are flushed to disk, and the temporary is renamed over
/// `path`. On any failure the temporary is removed and std::runtime_error names the path and the
/// reason (e.g. "No space left on device"); an existing `path` is then left untouched.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// The streaming form of WriteFileAtomic, for outputs too large to hold in memory: Write appends
/// to a temporary beside `path` (buffered); Commit flushes, fsyncs and renames it over `path`.
/// Destroyed without Commit (an exception, a failure), it removes the temporary and leaves an
/// existing `path` untouched. Errors throw std::runtime_error naming `path` and the reason.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  void Write(std::string_view text);
  void Commit();

 private:
  void Flush();
  void WriteAll(const char* data, std::size_t size);
  std::string path_, tmp_, buffer_;
  int fd_ = -1;
};

/// Shortest text that reads back as exactly `v` ("nan"/"inf" for non-finite values).
std::string FormatDouble(double v);

}  // namespace armsim::sim
