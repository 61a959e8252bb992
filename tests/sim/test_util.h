#pragma once

#include <string>

#include "sim/model/mujoco_model.h"

namespace armsim::sim::testing {

inline std::string SourcePath(const std::string& rel) {
  return std::string(ARMSIM_SOURCE_DIR) + "/" + rel;
}
inline ModelPtr ArmModelForTest() { return LoadModel(SourcePath("models/arm.xml")); }

}  // namespace armsim::sim::testing
