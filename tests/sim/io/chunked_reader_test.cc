#include "sim/io/chunked_reader.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "../test_util.h"
#include "sim/io/errors.h"

namespace armsim::sim {
namespace {
using ChunkedReaderTest = testing::ScratchTest;

// every window, in order, joined; each but the last ends with its newline
std::string ReadAllWindows(const std::string& path, std::size_t* windows = nullptr) {
  ChunkedReader in(path);
  std::string all;
  std::size_t line = 1, n = 0;
  for (std::string_view w; !(w = in.Next(line)).empty();) {
    all.append(w);
    ++n;
    for (char c : w) line += c == '\n';
  }
  if (windows != nullptr) *windows = n;
  return all;
}

TEST_F(ChunkedReaderTest, WindowsOfWholeLinesGiveTheFileBack) {
  // lines of random length up to the limit, over several chunks
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::size_t> len(0, ChunkedReader::kMaxLine);
  std::string text;
  while (text.size() < 3 * ChunkedReader::kChunk) text += std::string(len(rng), 'a') + '\n';
  text += "last line without its newline";
  const std::string path = Write("lines.txt", text);
  std::size_t windows = 0;
  EXPECT_EQ(ReadAllWindows(path, &windows), text);
  EXPECT_GE(windows, 3u);
  ChunkedReader in(path);
  EXPECT_EQ(in.file_size(), text.size());
  std::string last;
  for (std::string_view w; !(w = in.Next(1)).empty();) {
    EXPECT_TRUE(last.empty() || last.back() == '\n');  // only the last window may end mid-line
    last = w;
  }
  EXPECT_EQ(last.substr(last.size() - 4), "line");
}

TEST_F(ChunkedReaderTest, ALineOverTheLimitIsRefusedWithItsNumber) {
  const std::string path =
      Write("long.txt", "one\ntwo\n" + std::string(ChunkedReader::kMaxLine + 1, 'x') + "\n");
  ChunkedReader in(path);
  try {
    in.Next(1);  // the whole file is one window: its third line is the one refused
    FAIL() << "a line over the limit was read";
  } catch (const InputError& e) {
    EXPECT_TRUE(testing::Contains(e.what(), path + ":3: line longer than 65536 bytes")) << e.what();
  }
}

TEST_F(ChunkedReaderTest, ALongLineSpanningChunksIsRefusedToo) {
  std::string text;
  for (int i = 0; i < 20000; ++i) text += "row " + std::to_string(i) + "\n";
  text += std::string(3 * ChunkedReader::kChunk, 'x');  // no newline: more than a buffer holds
  const std::string path = Write("tail.txt", text);
  EXPECT_THROW(ReadAllWindows(path), InputError);
}

TEST_F(ChunkedReaderTest, ALineAtTheLimitIsRead) {
  const std::string line(ChunkedReader::kMaxLine, 'x');
  EXPECT_EQ(ReadAllWindows(Write("edge.txt", line + "\n" + line)), line + "\n" + line);
}

TEST_F(ChunkedReaderTest, EmptyFileFolderAndMissingFile) {
  ChunkedReader empty(Write("empty.txt", ""));
  EXPECT_TRUE(empty.Next(1).empty());
  EXPECT_THROW(ChunkedReader{dir_.string()}, InputError);
  EXPECT_THROW(ChunkedReader{(dir_ / "missing.txt").string()}, InputError);
}

TEST(ChunkedReader, ADeviceWithoutNewlinesEndsAtTheLimit) {
  ChunkedReader in("/dev/zero");  // endless, no newline: refused after one line's worth
  EXPECT_FALSE(in.file_size().has_value());
  EXPECT_THROW(in.Next(1), InputError);
}

}  // namespace
}  // namespace armsim::sim
