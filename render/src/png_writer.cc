#include <filesystem>

#include "render/ffmpeg.h"

namespace armsim::render {

void WritePng(const std::string& path, const std::uint8_t* rgb_top_down, int width, int height) {
  if (width <= 0 || height <= 0) throw OutputError(path + ": empty image");
  EnsureParentFolder(path);
  const std::string partial = path + ".partial";
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  try {
    FfmpegPipe pipe({"-hide_banner", "-loglevel", "error",    "-nostdin",  "-y",
                     "-f",           "rawvideo",  "-pix_fmt", "rgb24",     "-s",
                     size,           "-i",        "-",        "-frames:v", "1",
                     "-c:v",         "png",       "-pred",    "mixed",     "-f",
                     "image2",       "-update",   "1",        partial},
                    path);
    pipe.Write(rgb_top_down, static_cast<std::size_t>(width) * height * 3);
    pipe.Finish();
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(partial, ec);
    throw;
  }
  MoveIntoPlace(partial, path);
}

}  // namespace armsim::render
