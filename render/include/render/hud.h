#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "render/run_folder.h"
#include "render/scene.h"

/// The 2-D overlay drawn over each frame: scenario, time and the current wrist and elbow errors
/// (top left), a colour legend (bottom left), and a live chart of the wrist error so far
/// (bottom right, MuJoCo's mjr_figure) with a marker at the current time.
namespace armsim::render {

class Hud {
 public:
  /// Precomputes the error series of every estimate. `run` must outlive the Hud. `has_target`:
  /// the legend lists the target path.
  Hud(const RunData& run, const SceneStyle& style, bool has_target);
  ~Hud();
  Hud(const Hud&) = delete;
  Hud& operator=(const Hud&) = delete;

  /// Draws over the current framebuffer (after mjr_render). Frames under 360 rows get the text
  /// only: legend and chart would cover the arm.
  void Draw(const mjrRect& viewport, double t_s, const mjrContext& con);

  /// 3-D wrist and elbow errors of estimate k at t, cm (interpolated).
  double WristErrorCm(std::size_t k, double t_s) const;
  double ElbowErrorCm(std::size_t k, double t_s) const;

 private:
  void DrawLegend(const mjrRect& viewport, const mjrContext& con);
  const RunData& run_;
  SceneStyle style_;
  bool has_target_;
  std::vector<std::vector<double>> wrist_cm_, elbow_cm_;  ///< [estimate][sample]
  std::unique_ptr<mjvFigure> chart_;
  std::vector<int> chart_points_;  ///< points stored per line
};

}  // namespace armsim::render
