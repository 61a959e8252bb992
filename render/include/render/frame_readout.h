#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <vector>

/// Reading a rendered frame back. mjr_readPixels returns OpenGL's rows, bottom row first; video
/// and image files want the top row first.
namespace armsim::render {

/// Reverses the row order of a packed image (width·channels bytes a row) in place.
void FlipRows(std::uint8_t* pixels, int width, int height, int channels);

/// Reads the RGB of `viewport` from the current (off-screen) buffer into `rgb_top_down`
/// (resized to width·height·3), top row first.
void ReadFrameTopDown(const mjrContext& con, const mjrRect& viewport,
                      std::vector<std::uint8_t>& rgb_top_down);

}  // namespace armsim::render
