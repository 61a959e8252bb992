#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

/// Shared by the libFuzzer targets (docs/fuzzing.md). The parsers under test read files by path,
/// as users give them, so each input is written to a file first: one per process, in a folder of
/// its own under $TMPDIR, rewritten for every input.
namespace armsim::fuzz {

class InputFile {
 public:
  /// `name`: the file's path in the folder (its extension matters to some readers; a
  /// sub-folder is made).
  explicit InputFile(const std::string& name) {
    const char* tmp = std::getenv("TMPDIR");
    std::string templ =
        std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/armsim-fuzz-XXXXXX";
    if (::mkdtemp(templ.data()) == nullptr) {
      std::perror("armsim fuzz: mkdtemp");
      std::abort();
    }
    dir_ = templ;
    path_ = dir_ + "/" + name;
    std::filesystem::create_directories(std::filesystem::path(path_).parent_path());
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  ~InputFile() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  const std::string& dir() const { return dir_; }
  const std::string& path() const { return path_; }

  void Write(const std::uint8_t* data, std::size_t size) const {
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    if (f == nullptr || std::fwrite(data, 1, size, f) != size || std::fclose(f) != 0) {
      std::perror(("armsim fuzz: " + path_).c_str());
      std::abort();
    }
  }

 private:
  std::string dir_, path_;
};

/// The error contract every reader keeps (docs/errors.md): one line that names the file. A
/// message that breaks it is a finding like a crash: abort, so libFuzzer saves the input.
inline void CheckMessage(const std::string& what, const std::string& path) {
  if (what.find('\n') != std::string::npos || what.find(path) == std::string::npos ||
      what.empty()) {
    std::fprintf(stderr,
                 "armsim fuzz: error message breaks the contract (one line naming %s):\n%s\n",
                 path.c_str(), what.c_str());
    std::abort();
  }
}

}  // namespace armsim::fuzz
