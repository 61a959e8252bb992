#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sim/io/atomic_file.h"
#include "sim/io/errors.h"

namespace armsim::sim {

/// Another process holds the folder's lock (FolderLock): the command exits 2 with this message.
class FolderBusyError : public InputError {
 public:
  using InputError::InputError;
};

/// An advisory lock (flock, exclusive, not waited for) on an existing folder, held for the
/// object's life: two armsim processes never write one results folder at once. Throws
/// FolderBusyError when another process holds it, OutputError when the folder cannot be opened.
/// The lock is the open folder's, so it ends with the process however that ends.
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

/// A results folder replaced as a whole: created if missing and locked (FolderLock); each file
/// of the new result is written as a temporary beside the old files (Stage) and they are all
/// moved in by Publish, only once every one of them is complete. A result that fails or is
/// interrupted before Publish leaves the folder's previous result as it was, and its
/// temporaries are removed (by the destructor, or on SIGINT/SIGTERM: sim/io/atomic_file.h).
///
/// Publish first removes the old copy of the last staged file (the marker of a complete result,
/// metrics.json for a run), then the named stale files the new result does not have, then moves
/// the staged files in, in the order they were staged: at no moment does the folder hold the
/// marker with files of two results. Temporaries of the staged names left by a writer that was
/// killed outright (SIGKILL) are removed after a Publish.
class OutputFolder {
 public:
  explicit OutputFolder(std::string dir);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::string& dir() const { return dir_; }
  /// A writer for `name` (a plain file name) in the folder, moved in by Publish.
  AtomicFileWriter& Stage(const std::string& name);
  /// Closes the staged writers still open and moves them in. `stale`: outputs of an earlier
  /// result that the new one replaces by their absence (removed unless staged). Throws
  /// OutputError naming the file.
  void Publish(const std::vector<std::string>& stale = {});
  bool published() const { return published_; }

 private:
  void RemoveDeadTemporaries();
  std::string dir_;
  std::unique_ptr<FolderLock> lock_;
  std::vector<std::pair<std::string, std::unique_ptr<AtomicFileWriter>>> staged_;
  bool published_ = false;
};

}  // namespace armsim::sim
