#include <cstdio>
#include <filesystem>
#include <memory>

#include "render/ffmpeg.h"
#include "sim/io/errors.h"

namespace armsim::render {
namespace {

std::string FpsText(double fps) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", fps);
  return buf;
}

std::vector<std::string> VideoArgs(const std::string& path, const std::string& partial, int width,
                                   int height, double fps, const H264Settings& h264) {
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0) {
    throw OutputError(path + ": frame size " + std::to_string(width) + "x" +
                      std::to_string(height) + " must be even (H.264 yuv420p)");
  }
  EnsureParentFolder(path);
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  return {"-hide_banner", "-loglevel", "error", "-nostdin", "-y",
          // input: packed RGB frames on stdin
          "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size, "-framerate", FpsText(fps), "-i", "-",
          // output: H.264 in yuv420p (what every player decodes), index at the front
          "-an", "-c:v", "libx264", "-preset", h264.preset, "-crf", std::to_string(h264.crf),
          "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", partial};
}

// the folder first, then ffmpeg's output: a fresh file of ours, never a name planted beside path
std::unique_ptr<sim::TemporaryFile> Partial(const std::string& path) {
  EnsureParentFolder(path);
  try {
    return std::make_unique<sim::TemporaryFile>(path);
  } catch (const sim::OutputError& e) {
    throw OutputError(e.what());
  }
}

}  // namespace

VideoEncoder::VideoEncoder(const std::string& path, int width, int height, double fps,
                           const H264Settings& h264)
    : path_(path),
      partial_(Partial(path)),
      frame_bytes_(static_cast<std::size_t>(width) * height * 3),
      pipe_(VideoArgs(path, partial_->path(), width, height, fps, h264), path) {}

VideoEncoder::~VideoEncoder() = default;  // partial_ removes the temporary unless it was moved

void VideoEncoder::AddFrame(const std::uint8_t* rgb_top_down) {
  pipe_.Write(rgb_top_down, frame_bytes_);
  ++frames_;
}

void VideoEncoder::Finish() {
  if (frames_ == 0) throw OutputError(path_ + ": no frames to encode");
  pipe_.Finish();
  CheckMp4Complete(partial_->path());
  try {
    partial_->MoveIntoPlace();
  } catch (const sim::OutputError& e) {
    throw OutputError(e.what());
  }
  done_ = true;
}

}  // namespace armsim::render
