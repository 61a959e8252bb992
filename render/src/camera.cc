#include "render/camera.h"

#include <Eigen/Geometry>

namespace armsim::render {
namespace {

struct PresetPose {
  Eigen::Vector3d lookat_from_shoulder_m;  ///< MuJoCo world axes
  double distance_m, azimuth_deg, elevation_deg;
};

// framed on models/arm.xml: the arm's reach (0.6 m) in front of the shoulder and the table top
// 0.28 m below it
PresetPose Pose(CameraPreset p) {
  switch (p) {
    case CameraPreset::kFront:
      return {{0.24, -0.10, -0.17}, 1.05, 145.0, -30.0};
    case CameraPreset::kSide:
      return {{0.22, 0.0, -0.14}, 1.50, 90.0, -10.0};
    case CameraPreset::kTop:
      return {{0.30, -0.08, -0.25}, 1.05, 0.0, -89.0};
    case CameraPreset::kFollow:
      return {{0.0, 0.0, 0.0}, 0.75, 150.0, -25.0};
  }
  return {{0.0, 0.0, 0.0}, 1.5, 150.0, -20.0};
}

}  // namespace

std::optional<CameraPreset> ParseCameraPreset(std::string_view name) {
  if (name == "front") return CameraPreset::kFront;
  if (name == "side") return CameraPreset::kSide;
  if (name == "top") return CameraPreset::kTop;
  if (name == "follow") return CameraPreset::kFollow;
  return std::nullopt;
}

const char* CameraPresetName(CameraPreset preset) {
  switch (preset) {
    case CameraPreset::kFront:
      return "front";
    case CameraPreset::kSide:
      return "side";
    case CameraPreset::kTop:
      return "top";
    case CameraPreset::kFollow:
      return "follow";
  }
  return "front";
}

mjvCamera PresetCamera(CameraPreset preset, const Eigen::Vector3d& shoulder_mj,
                       const Eigen::Vector3d& follow_mj, double orbit_deg) {
  const PresetPose pose = Pose(preset);
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FREE;
  const Eigen::Vector3d lookat = preset == CameraPreset::kFollow
                                     ? follow_mj
                                     : Eigen::Vector3d(shoulder_mj + pose.lookat_from_shoulder_m);
  for (int i = 0; i < 3; ++i) cam.lookat[i] = lookat[i];
  cam.distance = pose.distance_m;
  cam.azimuth = pose.azimuth_deg + orbit_deg;
  cam.elevation = pose.elevation_deg;
  return cam;
}

std::optional<Eigen::Vector2d> ProjectToPixel(const mjvGLCamera& cam, int width, int height,
                                              const Eigen::Vector3d& p_mj) {
  const Eigen::Vector3d pos(cam.pos[0], cam.pos[1], cam.pos[2]);
  const Eigen::Vector3d fwd =
      Eigen::Vector3d(cam.forward[0], cam.forward[1], cam.forward[2]).normalized();
  const Eigen::Vector3d up0(cam.up[0], cam.up[1], cam.up[2]);
  // the look-at frame mjr_lookAt builds: right = forward × up, up re-orthogonalised
  const Eigen::Vector3d right = fwd.cross(up0).normalized();
  const Eigen::Vector3d up = right.cross(fwd);
  const Eigen::Vector3d d = p_mj - pos;
  const double z = d.dot(fwd);
  if (!(z > 0.0)) return std::nullopt;
  const double x_near = cam.frustum_near * d.dot(right) / z;  // on the near plane
  const double y_near = cam.frustum_near * d.dot(up) / z;
  const double top = cam.frustum_top, bottom = cam.frustum_bottom;
  const double half_w = 0.5 * static_cast<double>(width) / height * (top - bottom);
  const double x_ndc = (x_near - cam.frustum_center) / half_w;
  const double y_ndc = (2.0 * y_near - (top + bottom)) / (top - bottom);
  return Eigen::Vector2d(0.5 * (x_ndc + 1.0) * width, 0.5 * (1.0 - y_ndc) * height);
}

}  // namespace armsim::render
