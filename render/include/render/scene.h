#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "render/run_folder.h"
#include "sim/model/mujoco_model.h"

/// The 3-D content of one frame: the true arm (the model itself, posed from the run's joint
/// angles), a translucent ghost per estimate (the model's arm geoms placed by the estimated
/// segment orientations and elbow position), fading trails of elbow and wrist, the target path,
/// and a backdrop.
namespace armsim::render {

using Rgba = std::array<float, 4>;

/// Colours and sizes; the defaults are what docs/rendering.md describes.
struct SceneStyle {
  /// Ghost colour of estimate k (cycled): cyan for the run's own, then magenta, amber, green.
  /// (MuJoCo draws translucent geoms twice, so 0.2 looks like ~0.36.)
  std::vector<Rgba> ghost_rgba{{0.05f, 0.85f, 0.95f, 0.20f},
                               {0.95f, 0.30f, 0.85f, 0.20f},
                               {1.00f, 0.75f, 0.10f, 0.20f},
                               {0.35f, 0.90f, 0.35f, 0.20f}};
  Rgba true_elbow_trail_rgba{0.20f, 0.33f, 0.75f, 1.0f};  ///< the shirt's blue, deeper
  Rgba true_wrist_trail_rgba{0.85f, 0.35f, 0.15f, 1.0f};  ///< the skin's tone, deeper
  Rgba target_rgba{1.0f, 1.0f, 1.0f, 1.0f};               ///< the target path on the table
  Rgba backdrop_rgba{0.50f, 0.57f, 0.66f, 1.0f};          ///< what is behind the floor
  double trail_s = 8.0;  ///< trail length: opaque for the newer half, fading out over the older
  int max_trail_segments = 80;  ///< per trail (longer trails are thinned)
  /// Trails and the target are thin flat bars (MuJoCo 2.2 draws its line geoms 1 px wide whatever
  /// the width asked for): half-width (horizontal) and half-height, m. The estimate's bars are
  /// narrower but taller than the truth's, so a perfect estimate shows as a cyan stripe along
  /// the true trail instead of vanishing inside it.
  double true_trail_half_width_m = 0.0060, true_trail_half_height_m = 0.0015;
  double est_trail_half_width_m = 0.0020, est_trail_half_height_m = 0.0030;
  double target_half_width_m = 0.0020, target_half_height_m = 0.0010;
  double ghost_inflate_m = 0.004;  ///< the ghost is this much fatter, so a perfect estimate
                                   ///< wraps the true arm instead of flickering through it
};

/// Poses the model and fills an mjvScene for time t of a run. Holds its own mjData.
class ArmScene {
 public:
  /// `m` and `run` must outlive the scene. `target_from_shoulder_m`: the target path's points
  /// relative to the shoulder in MuJoCo world axes (the scenario's person frame), m, drawn as a
  /// closed line; empty for none. Throws RunFolderError when a joint of the run is not
  /// in the model, std::runtime_error when the model is not the arm model.
  ArmScene(const mjModel* m, const RunData& run,
           const std::vector<Eigen::Vector3d>& target_from_shoulder_m, SceneStyle style = {});

  /// Poses the true arm at t (mj_kinematics) and fills `scn` as seen by `cam`.
  void Build(double t_s, mjvCamera* cam, mjvScene* scn);

  /// Scene geoms that are the model's own (the true arm, table, …) vs. added here.
  int model_geom_count() const { return model_geoms_; }

  /// After Build: positions in the MuJoCo world, m.
  Eigen::Vector3d true_wrist_mj() const;
  Eigen::Vector3d true_elbow_mj() const;
  Eigen::Vector3d ghost_wrist_mj(std::size_t k) const { return ghost_wrist_mj_.at(k); }
  Eigen::Vector3d ghost_elbow_mj(std::size_t k) const { return ghost_elbow_mj_.at(k); }
  const Eigen::Vector3d& shoulder_mj() const { return shoulder_mj_; }
  const mjvOption& option() const { return opt_; }
  const SceneStyle& style() const { return style_; }

 private:
  struct GhostPart {
    int body_is_fore;  ///< 0: upper arm, 1: forearm
    int type;
    Eigen::Vector3d pos_body, size;
    Eigen::Matrix3d R_body_geom;
  };
  mjvGeom* Add(mjvScene* scn, int type, const Eigen::Vector3d& size, const Eigen::Vector3d& pos,
               const Eigen::Matrix3d& R, const Rgba& rgba);
  /// A straight stroke from a to b: a flat box, its wide face horizontal.
  void AddStroke(mjvScene* scn, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                 const Rgba& rgba, double half_width_m, double half_height_m);
  void AddTrail(mjvScene* scn, const std::vector<ArmState>& track, bool wrist, const ArmState& now,
                const SamplePoint& p, double t_s, const Rgba& rgba, double half_width_m,
                double half_height_m);

  const mjModel* m_;
  const RunData& run_;
  sim::DataPtr d_;
  SceneStyle style_;
  mjvOption opt_;
  std::vector<int> qpos_adr_;  ///< per run joint
  int site_wrist_ = -1, body_fore_ = -1;
  Eigen::Vector3d shoulder_mj_;
  Eigen::Matrix3d R_body_site_upper_, R_body_site_fore_;  ///< IMU site frames in their bodies
  std::vector<GhostPart> ghost_parts_;
  std::vector<Eigen::Vector3d> target_mj_;
  std::vector<Eigen::Vector3d> ghost_wrist_mj_, ghost_elbow_mj_;
  int model_geoms_ = 0;
};

}  // namespace armsim::render
