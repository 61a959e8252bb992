#pragma once

#include <sys/types.h>

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

namespace armsim::sim {

/// Writes `content` to `path` so that a reader never sees a partial file: the bytes go to a
/// temporary file in the same folder, are flushed to disk, and the temporary is renamed over
/// `path`. On any failure the temporary is removed and OutputError (sim/io/errors.h) names the path
/// and the reason (e.g. "No space left on device"); an existing `path` is then left untouched.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// The streaming form of WriteFileAtomic, for outputs too large to hold in memory, and the one
/// atomic writer of the harness: text goes through a fixed buffer into a temporary beside `path`;
/// Commit flushes, fsyncs and renames it over `path`. Destroyed without Commit (an exception, a
/// failure), it removes the temporary and leaves an existing `path` untouched. Errors throw
/// OutputError naming `path` and the reason.
///
/// The temporary is created exclusively under an unpredictable name (`<path>.tmp.<random>`,
/// O_EXCL | O_NOFOLLOW: a file or symlink planted beside `path` is never written through), the
/// folder is synced after the rename, and SIGINT / SIGTERM remove the temporaries of every writer
/// still open (where the program installed no handler of its own) before the process ends.
///
/// Two ways to write: Write(text), or formatting straight into the buffer without a std::string
/// per value (sim/io/csv_format.h): `char* p = w.Reserve(n); p = WriteFixed(p, x, 6);
/// w.Advance(p);`
class AtomicFileWriter {
 public:
  static constexpr std::size_t kCapacity = std::size_t{1} << 20;  ///< buffer, bytes

  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  void Write(std::string_view text);
  /// Room for `bytes` (≤ kCapacity) more bytes: returns where to write them.
  char* Reserve(std::size_t bytes);
  /// Ends what was written since Reserve at `end` (≤ the reserved room).
  void Advance(char* end);
  /// Bytes written so far (flushed or buffered).
  std::size_t bytes() const { return written_ + used_; }
  /// Close() then MoveIntoPlace().
  void Commit();
  /// Flushes, fsyncs and closes the temporary; it stays a temporary (removed by the destructor
  /// and on a signal) until MoveIntoPlace. For outputs that must appear together (OutputFolder).
  void Close();
  /// Renames the closed temporary over `path` and syncs the folder.
  void MoveIntoPlace();
  const std::string& path() const { return path_; }
  bool open() const { return fd_ >= 0; }  ///< not yet closed

 private:
  void Flush();
  void WriteAll(const char* data, std::size_t size);
  std::string path_, tmp_;
  std::unique_ptr<char[]> buffer_;
  std::size_t used_ = 0, written_ = 0;
  int fd_ = -1;
  bool closed_ = false;  // Close()d, not yet moved into place
  int slot_ = -1;        // in the table of temporaries a SIGINT/SIGTERM removes (-1: none)
};

/// A fresh file beside `path` for a writer that is another program (ffmpeg): created
/// exclusively under an unpredictable name (`<path>.tmp.<random>`, as AtomicFileWriter's), empty,
/// removed by the destructor — and on SIGINT/SIGTERM — unless MoveIntoPlace() renamed it over
/// `path`. Errors throw OutputError naming `path`.
class TemporaryFile {
 public:
  explicit TemporaryFile(std::string path);
  ~TemporaryFile();
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  const std::string& path() const { return tmp_; }  ///< the temporary's name
  void MoveIntoPlace();

 private:
  std::string path_, tmp_;
  int slot_ = -1;
  bool moved_ = false;
};

/// Shortest text that reads back as exactly `v` ("nan"/"inf" for non-finite values).
std::string FormatDouble(double v);

/// A child program's process group to kill (SIGKILL) when SIGINT or SIGTERM ends this process,
/// beside the temporaries removed then (sim/external/child_process.h). Returns the slot for
/// UnregisterChildGroup, or -1 when every slot is taken.
int RegisterChildGroup(pid_t group);
void UnregisterChildGroup(int slot);

}  // namespace armsim::sim
