#pragma once

#include <string>

/// Where the shipped data lives: the sensor presets and the default arm model.
namespace armsim::sim {

/// Folder of the sensor presets (presets/<name>.yaml): $ARMSIM_PRESETS, else beside the
/// sources, else the installed one.
std::string PresetDir();

/// The default model when a scenario names none: $ARMSIM_MODEL, else the one beside the sources
/// or the installed one.
std::string DefaultModelPath();

}  // namespace armsim::sim
