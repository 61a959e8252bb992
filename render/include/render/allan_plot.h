#pragma once

#include <string>
#include <vector>

#include "sim/analysis/allan_report.h"

namespace armsim::render {

/// allan.png in `out_dir`: log–log σ(τ) per axis, gyro and accelerometer panels, with each axis's
/// fitted white-noise line N/√τ and random-walk line K·√(τ/3) in a lighter shade, and the
/// bias-instability floor 0.664·B as a short bar around τ_B. Returns the files written.
std::vector<std::string> WriteAllanPlot(const sim::AllanResult& result, const std::string& out_dir);

}  // namespace armsim::render
