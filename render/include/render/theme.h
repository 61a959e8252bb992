#pragma once

#include <array>

/// The colours every PNG figure shares, whether drawn through MuJoCo (render/canvas.h: `armsim
/// plot`, `armsim allan`) or on the CPU (render/sweep_plot.h): one page look for all of them.
namespace armsim::render {

/// Red, green, blue in 0 … 1.
using Rgb = std::array<float, 3>;

inline constexpr Rgb kPage{1.0f, 1.0f, 1.0f};       ///< the page behind the panes
inline constexpr Rgb kInk{0.12f, 0.12f, 0.14f};     ///< text, ticks and titles
inline constexpr Rgb kPane{0.975f, 0.975f, 0.98f};  ///< a plot's pane
inline constexpr Rgb kGrid{0.80f, 0.80f, 0.80f};    ///< its grid lines

}  // namespace armsim::render
