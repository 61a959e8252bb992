#pragma once

#include <string>
#include <vector>

#include "render/sweep_plot.h"
#include "sim/sweep/sweep.h"
#include "sim/sweep/sweep_results.h"

namespace armsim::render {

/// A sweep's plots, `dir`/plots/<metric>-vs-<axis>.png for every plot metric and every numeric
/// axis: a line per variant with its band over the repeats (spec.band), a panel per combination
/// of the other axes' values (at most 12). `plotter`: a canvas made beforehand (null: one is made
/// here). Returns the files written; throws std::runtime_error when one cannot be.
std::vector<std::string> PlotSweep(const sim::SweepSpec& spec, const sim::SweepTally& tally,
                                   const std::string& dir, SweepPlotter* plotter = nullptr);

}  // namespace armsim::render
