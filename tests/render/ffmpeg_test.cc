#include "render/ffmpeg.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "test_util.h"

namespace armsim::render {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

/// Sets an environment variable for the scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old, had_ = true;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (had_) {
      ::setenv(name_.c_str(), old_.c_str(), 1);
    } else {
      ::unsetenv(name_.c_str());
    }
  }

 private:
  std::string name_, old_;
  bool had_ = false;
};

std::vector<std::uint8_t> Gradient(int w, int h, int shift) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &rgb[(static_cast<std::size_t>(y) * w + x) * 3];
      p[0] = static_cast<std::uint8_t>(4 * x + shift);
      p[1] = static_cast<std::uint8_t>(4 * y);
      p[2] = 128;
    }
  return rgb;
}

TEST(FfmpegTest, FindsFfmpegOrSaysHowToGetIt) {
  EXPECT_FALSE(FindFfmpeg().empty());
  ScopedEnv env("ARMSIM_FFMPEG", "/nonexistent/ffmpeg");
  try {
    FindFfmpeg();
    FAIL() << "expected OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("ffmpeg not found"), std::string::npos) << e.what();
  }
}

TEST(FfmpegTest, MissingFfmpegOnPathIsAnOutputError) {
  ScopedEnv path("PATH", "/nonexistent");
  const std::string out = (ScratchDir() / "nope.mp4").string();
  try {
    VideoEncoder enc(out, 64, 48, 30.0);
    FAIL() << "expected OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("install it"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(FfmpegTest, EncodesAVideoAndLeavesNoPartialFile) {
  const std::string out = (ScratchDir() / "enc" / "tiny.mp4").string();  // folder created
  VideoEncoder enc(out, 64, 48, 25.0);
  for (int k = 0; k < 10; ++k) enc.AddFrame(Gradient(64, 48, 10 * k).data());
  enc.Finish();
  EXPECT_EQ(enc.frames(), 10);
  EXPECT_GT(fs::file_size(out), 500u);
  EXPECT_FALSE(fs::exists(out + ".partial"));
}

TEST(FfmpegTest, OddSizeIsRefused) {
  EXPECT_THROW(VideoEncoder((ScratchDir() / "odd.mp4").string(), 65, 48, 30.0), OutputError);
}

TEST(FfmpegTest, AnFfmpegThatDiesIsAClearError) {
  // /bin/false stands in for an ffmpeg that exits at once with status 1
  ScopedEnv env("ARMSIM_FFMPEG", "/bin/false");
  const std::string out = (ScratchDir() / "dies.mp4").string();
  try {
    VideoEncoder enc(out, 64, 48, 30.0);
    for (int k = 0; k < 200; ++k) enc.AddFrame(Gradient(64, 48, k).data());
    enc.Finish();
    FAIL() << "expected OutputError";
  } catch (const OutputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(out), std::string::npos) << msg;
    EXPECT_NE(msg.find("exit status 1"), std::string::npos) << msg;
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".partial"));
}

TEST(FfmpegTest, WritesAPng) {
  const std::string out = (ScratchDir() / "g.png").string();
  WritePng(out, Gradient(64, 48, 0).data(), 64, 48);
  std::ifstream in(out, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
}

TEST(FfmpegTest, UnwritablePlaceIsAnOutputError) {
  // a folder cannot be made under a regular file
  const fs::path file = ScratchDir() / "a_file";
  std::ofstream(file) << "x";
  EXPECT_THROW(WritePng((file / "x.png").string(), Gradient(8, 8, 0).data(), 8, 8), OutputError);
}

}  // namespace
}  // namespace armsim::render
