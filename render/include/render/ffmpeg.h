#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/io/atomic_file.h"

/// Encoding through the `ffmpeg` command: raw RGB frames go down a pipe to ffmpeg's stdin
/// (linking libavcodec would be no faster; see docs/rendering.md). Output files appear whole or
/// not at all: ffmpeg writes a temporary created for it exclusively beside <path>
/// (sim::TemporaryFile), which is renamed over <path> once ffmpeg exited 0 and the MP4 is whole.
namespace armsim::render {

/// An output could not be written: ffmpeg missing or failed, folder not writable. what() is one
/// line naming the file.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The ffmpeg executable: $ARMSIM_FFMPEG when set, else "ffmpeg" on PATH. Throws OutputError
/// ("ffmpeg not found ...: install it (apt-get install ffmpeg)") when there is none.
std::string FindFfmpeg();

/// ffmpeg running as a child process that reads its stdin. Its stderr goes to a temporary file
/// whose last line is quoted when it fails. SIGPIPE is ignored while one exists, so a dying ffmpeg
/// is an error, not the end of armsim.
class FfmpegPipe {
 public:
  /// Starts `ffmpeg args...`; `output` names the file being written, for messages. Throws
  /// OutputError.
  FfmpegPipe(const std::vector<std::string>& args, std::string output);
  ~FfmpegPipe();  ///< if not finished: closes the pipe, waits for ffmpeg, removes its stderr log
  FfmpegPipe(const FfmpegPipe&) = delete;
  FfmpegPipe& operator=(const FfmpegPipe&) = delete;

  /// Writes all n bytes; throws OutputError when ffmpeg has exited.
  void Write(const void* data, std::size_t n);
  /// Closes ffmpeg's stdin and waits; throws OutputError unless it exited with status 0.
  void Finish();

 private:
  [[noreturn]] void Fail(const std::string& what);
  int WaitChild();  // exit status, or 128 + signal
  std::string LastStderrLine() const;

  std::string output_;
  int pid_ = -1;
  int stdin_fd_ = -1;
  std::string log_path_;
  bool finished_ = false;
  void* old_sigpipe_ = nullptr;  // struct sigaction*, restored on destruction
};

/// H.264 settings (libx264 preset and constant rate factor).
struct H264Settings {
  std::string preset = "veryfast";  ///< x264 speed preset: ultrafast … veryslow
  int crf = 23;                     ///< quality, 0 (lossless) … 51; 18 looks transparent
};

/// An MP4 (H.264, yuv420p, +faststart, no audio) fed one RGB frame at a time.
class VideoEncoder {
 public:
  /// width and height must be even (yuv420p). Creates the parent folder. Throws OutputError.
  VideoEncoder(const std::string& path, int width, int height, double fps,
               const H264Settings& h264 = {});
  ~VideoEncoder();  ///< removes the partial file unless Finish() succeeded
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  /// One frame, width·height·3 bytes, top row first.
  void AddFrame(const std::uint8_t* rgb_top_down);
  /// Ends the stream and moves the file into place.
  void Finish();
  int frames() const { return frames_; }

 private:
  std::string path_;
  std::unique_ptr<sim::TemporaryFile> partial_;  // what ffmpeg writes, renamed over path_
  std::size_t frame_bytes_;
  FfmpegPipe pipe_;
  int frames_ = 0;
  bool done_ = false;
};

/// Writes an RGB image (top row first) as PNG (zlib; render/src/png_writer.cc). Throws OutputError.
void WritePng(const std::string& path, const std::uint8_t* rgb_top_down, int width, int height);

/// Creates the folder that will hold `path`; throws OutputError naming it.
void EnsureParentFolder(const std::string& path);
/// Throws OutputError unless `file` is a whole MP4: its top-level boxes cover it exactly and one
/// of them is `moov` (an encoder that ran out of disk can exit 0 and leave neither).
void CheckMp4Complete(const std::string& file);
/// Renames `from` over `to`; throws OutputError.
void MoveIntoPlace(const std::string& from, const std::string& to);

}  // namespace armsim::render
