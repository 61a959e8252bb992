#include "sim/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <random>
#include <stdexcept>

#include "sim/io/errors.h"

namespace armsim::sim {

namespace {

// The temporaries alive in this process, for the SIGINT/SIGTERM handler to remove: a fixed table
// written before a slot is marked used, so that the handler only reads (async-signal-safe).
constexpr int kSlots = 64;
constexpr std::size_t kMaxPath = 4096;
char g_tmp_paths[kSlots][kMaxPath];
std::atomic<bool> g_tmp_used[kSlots];

// The process groups of the child programs alive (external trackers), killed by the handler too.
std::atomic<pid_t> g_groups[kSlots];

extern "C" void RemoveTemporariesAndDie(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (g_tmp_used[i].load(std::memory_order_acquire)) ::unlink(g_tmp_paths[i]);
  for (int i = 0; i < kSlots; ++i)
    if (const pid_t g = g_groups[i].load(std::memory_order_acquire); g > 0) ::kill(-g, SIGKILL);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// Installs the handler for SIGINT and SIGTERM where nobody else handles them (a sweep installs
// its own, which lets the runs under way finish and commit).
void InstallCleanupOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : {SIGINT, SIGTERM}) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_DFL) {
        struct sigaction act {};
        act.sa_handler = RemoveTemporariesAndDie;
        sigemptyset(&act.sa_mask);
        ::sigaction(sig, &act, nullptr);
      }
    }
  });
}

int Register(const std::string& tmp) {
  if (tmp.size() >= kMaxPath) return -1;
  static std::mutex mutex;  // slots are claimed one writer at a time; the handler never locks
  std::lock_guard<std::mutex> lock(mutex);
  for (int i = 0; i < kSlots; ++i) {
    if (g_tmp_used[i].load(std::memory_order_relaxed)) continue;
    std::memcpy(g_tmp_paths[i], tmp.c_str(), tmp.size() + 1);
    g_tmp_used[i].store(true, std::memory_order_release);
    return i;
  }
  return -1;  // more writers than slots: this one is not removed on a signal
}

void Unregister(int slot) {
  if (slot >= 0) g_tmp_used[slot].store(false, std::memory_order_release);
}

// A temporary beside `path`, created exclusively (O_EXCL: an existing name, a planted symlink
// included, is never opened) under an unpredictable name; honours the umask like any new file.
int CreateTemporary(const std::string& path, std::string& tmp) {
  static std::mutex mutex;
  static std::mt19937_64 rng{std::random_device{}() ^ static_cast<std::uint64_t>(::getpid()) << 32};
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::uint64_t r;
    {
      std::lock_guard<std::mutex> lock(mutex);
      r = rng();
    }
    char suffix[24];
    std::snprintf(suffix, sizeof suffix, ".tmp.%012llx",
                  static_cast<unsigned long long>(r & 0xffffffffffffull));
    tmp = path;  // appended piecewise: g++ 12 warns (-Wrestrict) on path + suffix
    tmp += suffix;
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  return -1;
}

// the folder's entry for the rename reaches the disk too
void SyncFolderOf(const std::string& path) {
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = std::filesystem::path(".");
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);  // best effort: some file systems refuse fsync on a folder
  ::close(fd);
}

}  // namespace

int RegisterChildGroup(pid_t group) {
  InstallCleanupOnce();
  for (int i = 0; i < kSlots; ++i) {
    pid_t none = 0;
    if (g_groups[i].compare_exchange_strong(none, group, std::memory_order_acq_rel)) return i;
  }
  return -1;  // more children than slots: this one is left to PR_SET_PDEATHSIG
}

void UnregisterChildGroup(int slot) {
  if (slot >= 0) g_groups[slot].store(0, std::memory_order_release);
}

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)) {
  InstallCleanupOnce();
  fd_ = CreateTemporary(path_, tmp_);
  if (fd_ < 0) throw OutputError(path_ + ": cannot write: " + std::strerror(errno));
  slot_ = Register(tmp_);
  buffer_.reset(new char[kCapacity]);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) ::close(fd_);
  if (fd_ >= 0 || closed_) ::unlink(tmp_.c_str());
  Unregister(slot_);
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
  Close();
  MoveIntoPlace();
}

void AtomicFileWriter::Close() {
  if (fd_ < 0) throw OutputError(path_ + ": closed twice");
  Flush();
  if (::fsync(fd_) != 0) throw OutputError(path_ + ": fsync failed: " + std::strerror(errno));
  const int fd = fd_;
  fd_ = -1;
  closed_ = true;  // from here the destructor removes the temporary by name
  if (::close(fd) != 0) throw OutputError(path_ + ": close failed: " + std::strerror(errno));
}

void AtomicFileWriter::MoveIntoPlace() {
  if (!closed_) throw OutputError(path_ + ": moved into place before it was closed");
  if (::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw OutputError(path_ + ": rename failed: " + std::strerror(errno));
  closed_ = false;
  Unregister(slot_);
  slot_ = -1;
  SyncFolderOf(path_);
}

TemporaryFile::TemporaryFile(std::string path) : path_(std::move(path)) {
  InstallCleanupOnce();
  const int fd = CreateTemporary(path_, tmp_);
  if (fd < 0) throw OutputError(path_ + ": cannot write: " + std::strerror(errno));
  ::close(fd);
  slot_ = Register(tmp_);
}

TemporaryFile::~TemporaryFile() {
  if (!moved_) ::unlink(tmp_.c_str());
  Unregister(slot_);
}

void TemporaryFile::MoveIntoPlace() {
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    throw OutputError(path_ + ": cannot move the finished file into place: " + std::strerror(err));
  }
  moved_ = true;
  Unregister(slot_);
  slot_ = -1;
  SyncFolderOf(path_);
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
