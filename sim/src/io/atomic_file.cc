#include "sim/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "sim/io/errors.h"

namespace armsim::sim {

namespace {
// the temporary's name: unique per process and per writer (threads may write beside each other)
std::string TempName(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}
}  // namespace

AtomicFileWriter::AtomicFileWriter(std::string path)
    : path_(std::move(path)), tmp_(TempName(path_)) {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError(path_ + ": cannot write: " + std::strerror(errno));
  buffer_.reset(new char[kCapacity]);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFileWriter::Flush() {
  WriteAll(buffer_.get(), used_);
  written_ += used_;
  used_ = 0;
}

void AtomicFileWriter::WriteAll(const char* p, std::size_t left) {
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw OutputError(path_ + ": write failed: " + std::strerror(errno));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void AtomicFileWriter::Write(std::string_view text) {
  if (fd_ < 0) throw OutputError(path_ + ": written after commit");
  if (used_ + text.size() > kCapacity) Flush();
  if (text.size() > kCapacity) {  // large pieces go straight to the file, uncopied
    WriteAll(text.data(), text.size());
    written_ += text.size();
  } else {
    std::memcpy(buffer_.get() + used_, text.data(), text.size());
    used_ += text.size();
  }
}

char* AtomicFileWriter::Reserve(std::size_t bytes) {
  if (fd_ < 0) throw OutputError(path_ + ": written after commit");
  if (kCapacity - used_ < bytes) Flush();
  return buffer_.get() + used_;
}

void AtomicFileWriter::Advance(char* end) { used_ = static_cast<std::size_t>(end - buffer_.get()); }

void AtomicFileWriter::Commit() {
  Flush();
  if (::fsync(fd_) != 0) throw OutputError(path_ + ": fsync failed: " + std::strerror(errno));
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    throw OutputError(path_ + ": close failed: " + std::strerror(err));
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    throw OutputError(path_ + ": rename failed: " + std::strerror(err));
  }
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  AtomicFileWriter w(path);
  w.Write(content);
  w.Commit();
}

std::string FormatDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

}  // namespace armsim::sim
