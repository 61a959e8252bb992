#include <zlib.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/ffmpeg.h"
#include "sim/io/atomic_file.h"

// PNG (ISO/IEC 15948) written here with zlib rather than through an ffmpeg process: a plot page
// costs ~10 ms instead of the ~200 ms of starting ffmpeg, which matters for sweeps that draw
// dozens of pages. 8-bit RGB, no interlace, the "Sub" filter on every row (plots are mostly flat
// colour runs, which Sub turns into zeros).
namespace armsim::render {
namespace {

void PutU32(std::string& s, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) s += static_cast<char>((v >> shift) & 0xFF);
}

void Chunk(std::string& out, const char* type, const std::string& data) {
  PutU32(out, static_cast<std::uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  out += body;
  PutU32(out, static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(body.data()),
                                               static_cast<uInt>(body.size()))));
}

}  // namespace

void WritePng(const std::string& path, const std::uint8_t* rgb_top_down, int width, int height) {
  if (width <= 0 || height <= 0) throw OutputError(path + ": empty image");
  EnsureParentFolder(path);
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  std::vector<std::uint8_t> raw((row + 1) * static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* in = rgb_top_down + row * static_cast<std::size_t>(y);
    std::uint8_t* out = raw.data() + (row + 1) * static_cast<std::size_t>(y);
    out[0] = 1;  // filter type Sub: each byte minus the same channel one pixel to the left
    for (std::size_t i = 0; i < row; ++i)
      out[1 + i] = static_cast<std::uint8_t>(in[i] - (i >= 3 ? in[i - 3] : 0));
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::string packed(packed_size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(packed.data()), &packed_size, raw.data(),
                static_cast<uLong>(raw.size()), 6) != Z_OK)
    throw OutputError(path + ": PNG compression failed");
  packed.resize(packed_size);
  std::string png = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  PutU32(ihdr, static_cast<std::uint32_t>(width));
  PutU32(ihdr, static_cast<std::uint32_t>(height));
  ihdr += std::string("\x08\x02\x00\x00\x00",
                      5);  // 8 bits, RGB, deflate, adaptive filters, no interlace
  Chunk(png, "IHDR", ihdr);
  Chunk(png, "IDAT", packed);
  Chunk(png, "IEND", "");
  // a temporary, fsynced, then renamed: a reader never sees half a PNG, and a full disk says so
  try {
    sim::WriteFileAtomic(path, png);
  } catch (const std::runtime_error& e) {
    throw OutputError(e.what());
  }
}

}  // namespace armsim::render
