#include "render/scene.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "render/world.h"

namespace armsim::render {
namespace {

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;
constexpr double kBackdropDistance_m = 8.0;  // beyond the floor's edge (3 m from the origin)
constexpr double kTableSnap_m = 0.10;        // a target this close above the table is drawn on it

Eigen::Matrix3d MatFromMjQuat(const mjtNum* q_wxyz) {
  return Eigen::Quaterniond(q_wxyz[0], q_wxyz[1], q_wxyz[2], q_wxyz[3])
      .normalized()
      .toRotationMatrix();
}

}  // namespace

ArmScene::ArmScene(const mjModel* m, const RunData& run,
                   const std::vector<Eigen::Vector3d>& target_from_shoulder_m, SceneStyle style)
    : m_(m), run_(run), d_(sim::MakeData(m)), style_(std::move(style)) {
  mjv_defaultOption(&opt_);
  for (int g = 0; g < mjNGROUP; ++g) opt_.sitegroup[g] = 0;  // site markers would clutter

  for (const std::string& name : run.joint_names) {
    const int id = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (id < 0) {
      throw RunFolderError(run.dir + "/timeseries.csv: column true_" + name +
                           "_deg names a joint the model does not have");
    }
    qpos_adr_.push_back(m->jnt_qposadr[id]);
  }
  const int body_upper = sim::RequireId(m, mjOBJ_BODY, "upper_arm");
  body_fore_ = sim::RequireId(m, mjOBJ_BODY, "forearm");
  site_wrist_ = sim::RequireId(m, mjOBJ_SITE, "wrist");
  const int site_shoulder = sim::RequireId(m, mjOBJ_SITE, "shoulder");
  const int site_upper = sim::RequireId(m, mjOBJ_SITE, "imu_upper");
  const int site_fore = sim::RequireId(m, mjOBJ_SITE, "imu_fore");
  R_body_site_upper_ = MatFromMjQuat(m->site_quat + 4 * site_upper);
  R_body_site_fore_ = MatFromMjQuat(m->site_quat + 4 * site_fore);

  mj_kinematics(m, d_.get());
  shoulder_mj_ = Eigen::Vector3d(d_->site_xpos + 3 * site_shoulder);
  for (const Eigen::Vector3d& p : target_from_shoulder_m) target_mj_.push_back(shoulder_mj_ + p);
  // the target is where the wrist should go; a path just above the table is drawn on the table
  // top, like the square the person follows (the wrist trail then floats above it, as it does)
  if (const int table = mj_name2id(m, mjOBJ_GEOM, "table"); table >= 0 && !target_mj_.empty()) {
    const double top_z = m->geom_pos[3 * table + 2] + m->geom_size[3 * table + 2];
    double lowest = target_mj_.front().z();
    for (const Eigen::Vector3d& p : target_mj_) lowest = std::min(lowest, p.z());
    if (lowest >= top_z && lowest - top_z < kTableSnap_m) {
      for (Eigen::Vector3d& p : target_mj_) p.z() = top_z + style_.target_half_height_m;
    }
  }

  // the ghost is the arm's own geoms, in their body frames, slightly inflated
  const double inflate = style_.ghost_inflate_m;
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (b != body_upper && b != body_fore_) continue;
    GhostPart p;
    p.body_is_fore = b == body_fore_;
    p.type = m->geom_type[g];
    p.pos_body = Eigen::Vector3d(m->geom_pos + 3 * g);
    p.R_body_geom = MatFromMjQuat(m->geom_quat + 4 * g);
    p.size = Eigen::Vector3d(m->geom_size + 3 * g);
    if (p.type == mjGEOM_CAPSULE || p.type == mjGEOM_CYLINDER) {
      p.size[0] += inflate;  // radius; the half-length stays, the caps grow with the radius
    } else {
      p.size.array() += inflate;
    }
    ghost_parts_.push_back(p);
  }
  ghost_wrist_mj_.assign(run.estimates.size(), shoulder_mj_);
  ghost_elbow_mj_.assign(run.estimates.size(), shoulder_mj_);
}

Eigen::Vector3d ArmScene::true_wrist_mj() const {
  return Eigen::Vector3d(d_->site_xpos + 3 * site_wrist_);
}

Eigen::Vector3d ArmScene::true_elbow_mj() const {
  return Eigen::Vector3d(d_->xpos + 3 * body_fore_);
}

mjvGeom* ArmScene::Add(mjvScene* scn, int type, const Eigen::Vector3d& size,
                       const Eigen::Vector3d& pos, const Eigen::Matrix3d& R, const Rgba& rgba) {
  if (scn->ngeom >= scn->maxgeom) return nullptr;  // full: drop decorations, never the model
  mjvGeom* g = scn->geoms + scn->ngeom++;
  mjtNum size_mj[3] = {size[0], size[1], size[2]};
  mjtNum pos_mj[3] = {pos[0], pos[1], pos[2]};
  mjtNum mat_mj[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) mat_mj[3 * r + c] = R(r, c);  // row-major
  mjv_initGeom(g, type, size_mj, pos_mj, mat_mj, rgba.data());
  g->category = mjCAT_DECOR;  // decor casts no shadow
  g->objtype = mjOBJ_UNKNOWN;
  g->objid = -1;
  g->segid = -1;
  return g;
}

void ArmScene::AddStroke(mjvScene* scn, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Rgba& rgba, double half_width_m, double half_height_m) {
  const Eigen::Vector3d d = b - a;
  const double length = d.norm();
  if (!(length >= 1e-7) || !a.allFinite()) return;  // also drops NaN estimates
  const Eigen::Vector3d z = d / length;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d x =
      (std::abs(z.dot(up)) < 0.999 ? up.cross(z) : Eigen::Vector3d::UnitX()).normalized();
  Eigen::Matrix3d R;
  R << x, z.cross(x), z;
  // overlap neighbours by a half-width so that bends show no gaps
  const Eigen::Vector3d size(half_width_m, half_height_m, 0.5 * length + half_width_m);
  if (mjvGeom* g = Add(scn, mjGEOM_BOX, size, 0.5 * (a + b), R, rgba)) {
    g->emission = 0.6f;  // flat, readable colour from any side
    g->specular = 0.0f;
  }
}

void ArmScene::AddTrail(mjvScene* scn, const std::vector<ArmState>& track, bool wrist,
                        const ArmState& now, const SamplePoint& p, double t_s, const Rgba& rgba,
                        double half_width_m, double half_height_m) {
  const auto point = [&](const ArmState& s) {
    return MjPointFromNed(shoulder_mj_, wrist ? s.wrist_m : s.elbow_m);
  };
  // samples newer than t − trail_s, newest first, on a fixed grid of every stride-th sample (so
  // the points do not shimmer from frame to frame), thinned to max_trail_segments
  const double dt = run_.size() > 1 ? run_.duration_s() / (run_.size() - 1) : 1.0;
  const std::size_t stride = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::ceil(style_.trail_s / dt / style_.max_trail_segments)));
  Eigen::Vector3d newer = point(now);
  double newer_t = t_s;
  // the newer half is opaque, the older half fades out (MuJoCo sorts translucent geoms and
  // draws them twice: hundreds of them cost frames per second); bars taper with age too
  std::size_t i = p.index - p.index % stride;
  while (true) {
    const double age = t_s - 0.5 * (newer_t + run_.t_s[i]);
    const double f = 1.0 - age / style_.trail_s;  // 1 new … 0 gone
    if (f <= 0.0) break;
    Rgba c = rgba;
    c[3] = f >= 0.5 ? 1.0f : static_cast<float>(2.0 * f);
    const double taper = 0.35 + 0.65 * f;
    const Eigen::Vector3d older = point(track[i]);
    AddStroke(scn, older, newer, c, half_width_m * taper, half_height_m * taper);
    newer = older;
    newer_t = run_.t_s[i];
    if (i < stride) break;
    i -= stride;
  }
}

void ArmScene::Build(double t_s, mjvCamera* cam, mjvScene* scn) {
  const SamplePoint p = LocateTime(run_.t_s, t_s);
  const std::vector<double> q = JointsAt(run_, p);
  for (std::size_t j = 0; j < q.size(); ++j) d_->qpos[qpos_adr_[j]] = q[j];
  mj_kinematics(m_, d_.get());
  mjv_updateScene(m_, d_.get(), &opt_, nullptr, cam, mjCAT_ALL, scn);
  model_geoms_ = scn->ngeom;

  // backdrop: a large thin box square to the view, far behind the look-at point (MuJoCo clears
  // to black where nothing is drawn)
  {
    const double az = cam->azimuth * kRadPerDeg, el = cam->elevation * kRadPerDeg;
    const Eigen::Vector3d fwd(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
    const Eigen::Vector3d side =
        (std::abs(fwd.z()) < 0.99 ? fwd.cross(Eigen::Vector3d::UnitZ()) : Eigen::Vector3d::UnitX())
            .normalized();
    Eigen::Matrix3d R;
    R << side, fwd.cross(side), fwd;  // box z along the view
    const Eigen::Vector3d lookat(cam->lookat[0], cam->lookat[1], cam->lookat[2]);
    if (mjvGeom* g = Add(scn, mjGEOM_BOX, Eigen::Vector3d(40.0, 40.0, 0.05),
                         lookat + kBackdropDistance_m * fwd, R, style_.backdrop_rgba)) {
      g->emission = 0.5f;
      g->specular = 0.0f;
    }
  }

  // target path, closed
  for (std::size_t i = 0; i + 1 < target_mj_.size(); ++i)
    AddStroke(scn, target_mj_[i], target_mj_[i + 1], style_.target_rgba, style_.target_half_width_m,
              style_.target_half_height_m);
  if (target_mj_.size() > 2)
    AddStroke(scn, target_mj_.back(), target_mj_.front(), style_.target_rgba,
              style_.target_half_width_m, style_.target_half_height_m);

  const ArmState truth_now = StateAt(run_.truth, p);
  const double tw = style_.true_trail_half_width_m, th = style_.true_trail_half_height_m;
  AddTrail(scn, run_.truth, false, truth_now, p, t_s, style_.true_elbow_trail_rgba, tw, th);
  AddTrail(scn, run_.truth, true, truth_now, p, t_s, style_.true_wrist_trail_rgba, tw, th);

  for (std::size_t k = 0; k < run_.estimates.size(); ++k) {
    const EstimateTrack& est = run_.estimates[k];
    const ArmState now = StateAt(est.state, p);
    const Rgba ghost = style_.ghost_rgba[k % style_.ghost_rgba.size()];
    Rgba trail = ghost;
    trail[3] = 1.0f;
    const double ew = style_.est_trail_half_width_m, eh = style_.est_trail_half_height_m;
    AddTrail(scn, est.state, false, now, p, t_s, trail, ew, eh);
    AddTrail(scn, est.state, true, now, p, t_s, trail, ew, eh);

    // body frames from the estimated sensor frames: R_mj_body = R_mj_sensor · R_body_sensorᵀ
    const Eigen::Matrix3d R_mj_upper =
        MjFromNed(now.q_world_upper).toRotationMatrix() * R_body_site_upper_.transpose();
    const Eigen::Matrix3d R_mj_fore =
        MjFromNed(now.q_world_fore).toRotationMatrix() * R_body_site_fore_.transpose();
    const Eigen::Vector3d elbow_mj = MjPointFromNed(shoulder_mj_, now.elbow_m);
    ghost_elbow_mj_[k] = elbow_mj;
    ghost_wrist_mj_[k] = MjPointFromNed(shoulder_mj_, now.wrist_m);
    // a tracker that lost itself (NaN) has no ghost in this frame
    if (!R_mj_upper.allFinite() || !R_mj_fore.allFinite() || !elbow_mj.allFinite()) continue;
    for (const GhostPart& part : ghost_parts_) {
      const Eigen::Vector3d& origin = part.body_is_fore ? elbow_mj : shoulder_mj_;
      const Eigen::Matrix3d& R = part.body_is_fore ? R_mj_fore : R_mj_upper;
      if (mjvGeom* g = Add(scn, part.type, part.size, origin + R * part.pos_body,
                           R * part.R_body_geom, ghost)) {
        g->emission = 0.1f;
        g->specular = 0.5f;
        g->shininess = 0.5f;
      }
    }
  }
}

}  // namespace armsim::render
