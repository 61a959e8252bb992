#include "render/ffmpeg.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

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

// The encoder's output is a fresh temporary of ours: a file or symlink planted at the old fixed
// name (<out>.partial) is never written through; nothing is left beside the video.
TEST(FfmpegTest, APlantedPartialNameIsNotFollowed) {
  const fs::path dir = ScratchDir() / "planted";
  fs::create_directories(dir);
  const fs::path victim = dir / "victim.txt", out = dir / "v.mp4";
  std::ofstream(victim) << "precious\n";
  fs::create_symlink(victim, dir / "v.mp4.partial");
  VideoEncoder enc(out.string(), 64, 48, 25.0);
  for (int k = 0; k < 5; ++k) enc.AddFrame(Gradient(64, 48, k).data());
  enc.Finish();
  std::ifstream in(victim);
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "precious");
  EXPECT_NO_THROW(CheckMp4Complete(out.string()));
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) ++entries, (void)e;
  EXPECT_EQ(entries, 3u);  // victim, the planted link, the video
}

// Whole MP4s pass; one cut short (a full disk: the moov box never written, or a box cut) fails.
TEST(Mp4Check, TopLevelBoxesMustCoverTheFileAndHoldMoov) {
  const fs::path dir = ScratchDir() / "mp4";
  fs::create_directories(dir);
  auto box = [](std::uint32_t size, const char* type, std::size_t payload) {
    std::string b;
    for (int shift = 24; shift >= 0; shift -= 8) b += static_cast<char>((size >> shift) & 0xff);
    b += std::string(type, 4);
    b += std::string(payload, '\0');
    return b;
  };
  auto file = [&](const std::string& name, const std::string& bytes) {
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
  };
  const std::string whole = box(16, "ftyp", 8) + box(8, "moov", 0) + box(12, "mdat", 4);
  EXPECT_NO_THROW(CheckMp4Complete(file("whole.mp4", whole)));
  EXPECT_THROW(CheckMp4Complete(file("cut.mp4", whole.substr(0, whole.size() - 3))), OutputError);
  EXPECT_THROW(CheckMp4Complete(file("nomoov.mp4", box(16, "ftyp", 8) + box(12, "mdat", 4))),
               OutputError);
  EXPECT_THROW(CheckMp4Complete(file("empty.mp4", "")), OutputError);
  // a real encode is whole; the same file without its last byte is not
  const std::string real = (dir / "real.mp4").string();
  VideoEncoder enc(real, 64, 48, 25.0);
  for (int k = 0; k < 5; ++k) enc.AddFrame(Gradient(64, 48, k).data());
  enc.Finish();
  EXPECT_NO_THROW(CheckMp4Complete(real));
  fs::resize_file(real, fs::file_size(real) - 1);
  EXPECT_THROW(CheckMp4Complete(real), OutputError);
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
