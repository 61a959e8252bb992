#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "render/ffmpeg.h"

extern char** environ;

namespace armsim::render {
namespace fs = std::filesystem;
namespace {

bool IsExecutable(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

}  // namespace

std::string FindFfmpeg() {
  if (const char* env = std::getenv("ARMSIM_FFMPEG"); env && *env) {
    if (IsExecutable(env)) return env;
    throw OutputError(std::string("ffmpeg not found: $ARMSIM_FFMPEG is '") + env +
                      "', which is not an executable file");
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    // an empty PATH entry means the current folder
    const fs::path folder = dir.empty() ? fs::current_path() : fs::path(dir);
    const std::string candidate = (folder / "ffmpeg").string();
    if (IsExecutable(candidate)) return candidate;
  }
  throw OutputError(
      "ffmpeg not found on PATH: videos are encoded by ffmpeg (PNGs are not); install it "
      "(apt-get install ffmpeg) or point $ARMSIM_FFMPEG at it");
}

void EnsureParentFolder(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec)
    throw OutputError(path + ": cannot create folder " + parent.string() + ": " + ec.message());
}

void CheckMp4Complete(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (!in || ec) throw OutputError(file + ": cannot read the encoded video back");
  std::uintmax_t at = 0;
  bool moov = false;
  while (at < size) {
    unsigned char h[16];
    in.seekg(static_cast<std::streamoff>(at));
    if (size - at < 8 || !in.read(reinterpret_cast<char*>(h), 8)) break;
    std::uintmax_t box = (std::uintmax_t{h[0]} << 24) | (std::uintmax_t{h[1]} << 16) |
                         (std::uintmax_t{h[2]} << 8) | h[3];
    if (box == 1) {  // a 64-bit size follows the type
      if (size - at < 16 || !in.read(reinterpret_cast<char*>(h + 8), 8)) break;
      box = 0;
      for (int i = 8; i < 16; ++i) box = (box << 8) | h[i];
    } else if (box == 0) {  // to the end of the file
      box = size - at;
    }
    if (box < 8 || box > size - at) break;
    moov |= std::string(reinterpret_cast<const char*>(h + 4), 4) == "moov";
    at += box;
  }
  if (at != size || !moov) {
    throw OutputError(file + ": ffmpeg exited 0 but the MP4 is incomplete (" +
                      (at != size ? "a box is cut short at byte " + std::to_string(at)
                                  : std::string("no moov box")) +
                      "; is the disk full?)");
  }
}

void MoveIntoPlace(const std::string& from, const std::string& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) {
    fs::remove(from, ec);
    throw OutputError(to + ": cannot move the finished file into place: " + ec.message());
  }
}

FfmpegPipe::FfmpegPipe(const std::vector<std::string>& args, std::string output)
    : output_(std::move(output)) {
  const std::string exe = FindFfmpeg();

  // a log file for ffmpeg's stderr, quoted when it fails
  std::string log_template = (fs::temp_directory_path() / "armsim-ffmpeg-XXXXXX").string();
  std::vector<char> tmpl(log_template.begin(), log_template.end());
  tmpl.push_back('\0');
  const int log_fd = ::mkostemp(tmpl.data(), O_CLOEXEC);
  if (log_fd < 0) throw OutputError(output_ + ": cannot create a log file for ffmpeg");
  log_path_ = tmpl.data();

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    ::close(log_fd);
    ::unlink(log_path_.c_str());
    throw OutputError(output_ + ": cannot create a pipe to ffmpeg: " + std::strerror(errno));
  }
  // a bigger pipe lets rendering run ahead of encoding by a frame or so (best effort)
  (void)::fcntl(fds[1], F_SETPIPE_SZ, 1 << 20);

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, log_fd, STDERR_FILENO);
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(fds[0]);
  ::close(log_fd);
  if (rc != 0) {
    ::close(fds[1]);
    ::unlink(log_path_.c_str());
    throw OutputError(output_ + ": cannot start " + exe + ": " + std::strerror(rc));
  }
  pid_ = pid;
  stdin_fd_ = fds[1];
  // nothing below throws: the destructor restores SIGPIPE
  auto* old = new struct sigaction;
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  ::sigaction(SIGPIPE, &ignore, old);
  old_sigpipe_ = old;
}

FfmpegPipe::~FfmpegPipe() {
  if (stdin_fd_ >= 0) ::close(stdin_fd_);
  if (pid_ > 0) WaitChild();
  if (!log_path_.empty()) ::unlink(log_path_.c_str());
  if (old_sigpipe_) {
    auto* old = static_cast<struct sigaction*>(old_sigpipe_);
    ::sigaction(SIGPIPE, old, nullptr);
    delete old;
  }
}

int FfmpegPipe::WaitChild() {
  int status = 0;
  pid_t r;
  do {
    r = ::waitpid(pid_, &status, 0);
  } while (r < 0 && errno == EINTR);
  pid_ = -1;
  if (r < 0) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

std::string FfmpegPipe::LastStderrLine() const {
  std::ifstream in(log_path_);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return last;
}

void FfmpegPipe::Fail(const std::string& what) {
  if (stdin_fd_ >= 0) ::close(stdin_fd_), stdin_fd_ = -1;
  const int status = pid_ > 0 ? WaitChild() : -1;
  finished_ = true;
  std::string msg = output_ + ": " + what;
  if (status >= 0) msg += " (ffmpeg exit status " + std::to_string(status) + ")";
  const std::string last = LastStderrLine();
  if (!last.empty()) msg += ": " + last;
  throw OutputError(msg);
}

void FfmpegPipe::Write(const void* data, std::size_t n) {
  if (finished_) throw OutputError(output_ + ": write after the encoder finished");
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(stdin_fd_, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      Fail(errno == EPIPE ? "ffmpeg stopped reading frames" : std::strerror(errno));
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

void FfmpegPipe::Finish() {
  if (finished_) return;
  ::close(stdin_fd_);
  stdin_fd_ = -1;
  const int status = WaitChild();
  if (status != 0) Fail("ffmpeg failed");
  finished_ = true;
}

}  // namespace armsim::render
