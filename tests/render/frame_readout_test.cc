#include "render/frame_readout.h"

#include <gtest/gtest.h>

#include <numeric>

namespace armsim::render {
namespace {

TEST(FrameReadoutTest, FlipRowsReversesRowOrder) {
  for (int h : {1, 2, 3, 4}) {
    const int w = 3, ch = 3;
    std::vector<std::uint8_t> img(static_cast<std::size_t>(w) * h * ch);
    std::iota(img.begin(), img.end(), 0);
    std::vector<std::uint8_t> flipped = img;
    FlipRows(flipped.data(), w, h, ch);
    for (int r = 0; r < h; ++r)
      for (int b = 0; b < w * ch; ++b)
        EXPECT_EQ(flipped[r * w * ch + b], img[(h - 1 - r) * w * ch + b]) << "h=" << h;
    FlipRows(flipped.data(), w, h, ch);
    EXPECT_EQ(flipped, img);
  }
}

}  // namespace
}  // namespace armsim::render
