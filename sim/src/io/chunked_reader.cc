#include "sim/io/chunked_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

#include "sim/io/errors.h"

namespace armsim::sim {
// the buffer: room for a chunk after the longest partial line carried over from the last window
ChunkedReader::ChunkedReader(std::string path, std::size_t chunk, std::size_t max_line)
    : path_(std::move(path)),
      max_line_(max_line),
      capacity_(std::max<std::size_t>(chunk, 1) + max_line + 1) {
  fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY);
  if (fd_ < 0) throw InputError(path_ + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) == 0) {
    if (S_ISDIR(st.st_mode)) {
      ::close(fd_);
      fd_ = -1;
      throw InputError(path_ + ": is a directory, not a file");
    }
    if (S_ISREG(st.st_mode)) file_size_ = static_cast<std::size_t>(st.st_size);
  }
  buf_.reset(new char[capacity_]);  // not value-initialised: the bytes are overwritten
}

ChunkedReader::~ChunkedReader() {
  if (fd_ >= 0) ::close(fd_);
}

bool ChunkedReader::Fill() {
  if (eof_) return false;
  if (begin_ > 0) {  // the partial line to the front
    std::memmove(buf_.get(), buf_.get() + begin_, filled_ - begin_);
    filled_ -= begin_, scanned_ -= begin_, begin_ = 0;
  }
  for (;;) {
    const ssize_t n = ::read(fd_, buf_.get() + filled_, capacity_ - filled_);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path_ + ": read error: " + std::strerror(errno));
    }
    if (n == 0) {
      eof_ = true;
      return false;
    }
    filled_ += static_cast<std::size_t>(n);
    return true;
  }
}

void ChunkedReader::TooLong(std::size_t line) const {
  throw InputError(path_ + ":" + std::to_string(line) + ": line longer than " +
                   std::to_string(max_line_) +
                   " bytes (not a text file of lines, or a line without its newline)");
}

// every line of a window within the limit (one memchr per line: far cheaper than parsing it)
void ChunkedReader::CheckLines(std::string_view w, std::size_t line) const {
  const char* p = w.data();
  const char* const end = w.data() + w.size();
  while (p < end) {
    const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(end - p));
    const char* e = nl != nullptr ? static_cast<const char*>(nl) : end;
    if (static_cast<std::size_t>(e - p) > max_line_) TooLong(line);
    p = e + 1;
    ++line;
  }
}

std::string_view ChunkedReader::Next(std::size_t line) {
  for (;;) {
    // the last newline in what is unread: the window ends after it
    const char* b = buf_.get();
    for (std::size_t i = filled_; i > scanned_; --i) {
      if (b[i - 1] != '\n') continue;
      const std::string_view w(b + begin_, i - begin_);
      begin_ = scanned_ = i;
      CheckLines(w, line);
      return w;
    }
    scanned_ = filled_;
    if (filled_ - begin_ > max_line_) TooLong(line);
    if (!Fill()) {  // the end: the last line without its newline, then nothing
      const std::string_view w(b + begin_, filled_ - begin_);
      begin_ = scanned_ = filled_;
      CheckLines(w, line);
      return w;
    }
  }
}

}  // namespace armsim::sim
