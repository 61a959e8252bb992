#include "sim/io/output_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <utility>

namespace armsim::sim {
namespace fs = std::filesystem;

FolderLock::FolderLock(const std::string& dir) {
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) throw OutputError(dir + ": cannot open the output folder: " + std::strerror(errno));
  int rc;
  do rc = ::flock(fd_, LOCK_EX | LOCK_NB);
  while (rc != 0 && errno == EINTR);
  if (rc == 0) return;
  const int err = errno;
  ::close(fd_);
  fd_ = -1;
  if (err == EWOULDBLOCK)
    throw FolderBusyError(dir +
                          ": another armsim process is writing this folder; wait for it to end or "
                          "choose another output folder");
  throw OutputError(dir + ": cannot lock the output folder: " + std::strerror(err));
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the lock
}

OutputFolder::OutputFolder(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw OutputError(dir_ + ": cannot create output folder: " + ec.message());
  lock_ = std::make_unique<FolderLock>(dir_);
}

OutputFolder::~OutputFolder() = default;  // unpublished writers remove their temporaries

AtomicFileWriter& OutputFolder::Stage(const std::string& name) {
  if (published_) throw OutputError(dir_ + ": " + name + " staged after the folder was published");
  for (const auto& s : staged_)
    if (s.first == name) throw OutputError((fs::path(dir_) / name).string() + ": staged twice");
  staged_.emplace_back(name, std::make_unique<AtomicFileWriter>((fs::path(dir_) / name).string()));
  return *staged_.back().second;
}

void OutputFolder::Publish(const std::vector<std::string>& stale) {
  if (published_) throw OutputError(dir_ + ": published twice");
  for (auto& [name, w] : staged_)
    if (w->open()) w->Close();
  const auto remove = [this](const std::string& name) {
    std::error_code ec;
    const fs::path p = fs::path(dir_) / name;
    fs::remove(p, ec);
    if (ec) throw OutputError(p.string() + ": cannot replace it: " + ec.message());
  };
  if (!staged_.empty()) remove(staged_.back().first);
  for (const std::string& name : stale)
    if (std::none_of(staged_.begin(), staged_.end(),
                     [&](const auto& s) { return s.first == name; }))
      remove(name);
  for (auto& [name, w] : staged_) w->MoveIntoPlace();
  published_ = true;
  RemoveDeadTemporaries();
}

// `<name>.tmp.<12 hex digits>` of a staged name: a temporary of an earlier writer of this folder
// that was killed (SIGKILL, a power cut) before it could remove it. This writer holds the lock
// and has moved its own in, so any left now are dead.
void OutputFolder::RemoveDeadTemporaries() {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    const std::string f = e.path().filename().string();
    for (const auto& [name, w] : staged_) {
      const std::string prefix = name + ".tmp.";
      if (f.size() == prefix.size() + 12 && f.compare(0, prefix.size(), prefix) == 0 &&
          f.find_first_not_of("0123456789abcdef", prefix.size()) == std::string::npos) {
        fs::remove(e.path(), ec);  // best effort: the result is already in place
        break;
      }
    }
  }
}

}  // namespace armsim::sim
