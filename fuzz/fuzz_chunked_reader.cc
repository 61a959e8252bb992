// libFuzzer target: the bounded line reader under every CSV reader (sim::ChunkedReader). The
// first two bytes choose a small chunk and line limit, so short inputs cross chunk boundaries;
// the rest is the file. Whatever the input: the windows joined give the file back, each window
// but the last ends with a newline, no line is longer than the limit, and an error is one line
// naming the file (docs/fuzzing.md).
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "fuzz_input.h"
#include "sim/io/chunked_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const armsim::fuzz::InputFile input("lines.csv");
  if (size < 2) return 0;
  const std::size_t chunk = 1 + data[0] % 64, max_line = data[1] % 128;
  const std::string_view file(reinterpret_cast<const char*>(data) + 2, size - 2);
  input.Write(data + 2, size - 2);
  std::string joined;
  try {
    armsim::sim::ChunkedReader in(input.path(), chunk, max_line);
    std::size_t line = 1;
    bool ended_mid_line = false;
    for (std::string_view w; !(w = in.Next(line)).empty();) {
      if (ended_mid_line) std::abort();  // only the last window may end without a newline
      ended_mid_line = w.back() != '\n';
      std::size_t start = 0;
      for (std::size_t i = 0; i <= w.size(); ++i) {
        if (i < w.size() && w[i] != '\n') continue;
        if (i - start > max_line) std::abort();  // a line over the limit was handed out
        start = i + 1;
        if (i < w.size()) ++line;
      }
      joined.append(w);
    }
    if (joined != file) std::abort();  // every byte, once, in order
  } catch (const std::exception& e) {
    armsim::fuzz::CheckMessage(e.what(), input.path());
    // refused only for a line over the limit: some line of the file must be one
    std::size_t longest = 0, run = 0;
    for (char c : file) run = c == '\n' ? 0 : run + 1, longest = std::max(longest, run);
    if (longest <= max_line) std::abort();
  }
  return 0;
}
