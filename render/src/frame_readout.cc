#include "render/frame_readout.h"

#include <cstring>

namespace armsim::render {

void FlipRows(std::uint8_t* pixels, int width, int height, int channels) {
  const std::size_t stride = static_cast<std::size_t>(width) * channels;
  std::vector<std::uint8_t> tmp(stride);
  for (int top = 0, bottom = height - 1; top < bottom; ++top, --bottom) {
    std::uint8_t* a = pixels + stride * top;
    std::uint8_t* b = pixels + stride * bottom;
    std::memcpy(tmp.data(), a, stride);
    std::memcpy(a, b, stride);
    std::memcpy(b, tmp.data(), stride);
  }
}

void ReadFrameTopDown(const mjrContext& con, const mjrRect& viewport,
                      std::vector<std::uint8_t>& rgb_top_down) {
  rgb_top_down.resize(static_cast<std::size_t>(viewport.width) * viewport.height * 3);
  mjr_readPixels(rgb_top_down.data(), nullptr, viewport, &con);
  FlipRows(rgb_top_down.data(), viewport.width, viewport.height, 3);
}

}  // namespace armsim::render
