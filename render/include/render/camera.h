#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>

/// Camera presets for rendering a run, and the pinhole projection MuJoCo's renderer uses (to find
/// where a world point lands in a frame).
namespace armsim::render {

enum class CameraPreset {
  kFront,   ///< in front of the person and to the right, looking back at the arm and the table
  kSide,    ///< from the person's right, level with the table: flexion reads as a clock hand
  kTop,     ///< from above, forward up the frame: the square on the table as a square
  kFollow,  ///< close up, looking at the (true) forearm wherever it goes
};

/// "front" | "side" | "top" | "follow"; std::nullopt for anything else.
std::optional<CameraPreset> ParseCameraPreset(std::string_view name);
const char* CameraPresetName(CameraPreset preset);

/// A MuJoCo free camera for `preset`. `shoulder_mj` anchors the fixed presets (MuJoCo world, m);
/// `follow_mj` is the point the follow camera looks at; `orbit_deg` turns the camera about the
/// vertical through its look-at point (0: the preset's own azimuth).
mjvCamera PresetCamera(CameraPreset preset, const Eigen::Vector3d& shoulder_mj,
                       const Eigen::Vector3d& follow_mj, double orbit_deg);

/// Where `p_mj` (MuJoCo world, m) lands in a `width`×`height` frame seen by `cam`, as mjr_render
/// draws it (glFrustum with the viewport's aspect, then the camera's look-at): pixel coordinates
/// with the origin at the top-left corner of the top-left pixel, x to the right, y down (rows as
/// written to the video). std::nullopt for a point behind the camera.
std::optional<Eigen::Vector2d> ProjectToPixel(const mjvGLCamera& cam, int width, int height,
                                              const Eigen::Vector3d& p_mj);

}  // namespace armsim::render
