#include "sim/playback.h"

#include <cmath>
#include <stdexcept>

#include "sim/arm_model.h"
#include "sim/frames.h"
#include "tracker/rotation.h"

namespace armsim::sim {
namespace {

Eigen::Vector3d Vec(const mjtNum* p) { return Eigen::Vector3d(p[0], p[1], p[2]); }

Eigen::Quaterniond QuatOfMat(const mjtNum* xmat) {
  mjtNum q[4];
  mju_mat2Quat(q, xmat);
  return tracker::QuatFromWxyz(q);
}

}  // namespace

PlaybackResult Play(const mjModel* m, const Motion& motion, double internal_rate_hz,
                    double truth_rate_hz, const SoftTissueParams& tissue_upper,
                    const SoftTissueParams& tissue_fore, mjData* reuse) {
  const ArmModel arm(m);
  if (motion.dof() != kArmDof) throw std::invalid_argument("motion does not match the arm model");
  const double ratio = internal_rate_hz / truth_rate_hz;
  const long every = std::lround(ratio);
  if (every < 1 || std::abs(ratio - every) > 1e-9 * ratio)
    throw std::invalid_argument("internal rate must be an integer multiple of the truth rate");

  DataPtr own;
  if (reuse == nullptr) own = MakeData(m);
  mjData* d = reuse != nullptr ? reuse : own.get();
  if (reuse != nullptr) mj_resetData(m, d);
  PlaybackResult out;
  const auto n =
      static_cast<std::size_t>(std::floor(motion.duration_s() * internal_rate_hz + 1e-9)) + 1;
  out.steps = n;
  out.simulated_s = static_cast<double>(n - 1) / internal_rate_hz;
  for (IdealImuSignal* s : {&out.upper, &out.fore}) {
    s->rate_hz = internal_rate_hz;
    s->gyr_radps.resize(n);
    s->acc_mps2.resize(n);
    s->mag_uT.resize(n);
  }
  out.truth.reserve(n / every + 1);

  double q[kArmDof], qd[kArmDof], qdd[kArmDof];
  struct Tissue {
    bool on;
    SoftTissue model;
    int site;
    IdealImuSignal* signal;
    TissueOffset off;
  };
  Tissue tissues[2] = {
      {!tissue_upper.IsOff(), SoftTissue(tissue_upper), arm.site_imu_upper, &out.upper, {}},
      {!tissue_fore.IsOff(), SoftTissue(tissue_fore), arm.site_imu_fore, &out.fore, {}}};
  const double dt_s = 1.0 / internal_rate_hz;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / internal_rate_hz;
    motion.Evaluate(t, q, qd, qdd);
    for (int j = 0; j < kArmDof; ++j) {
      d->qpos[arm.qpos_adr[j]] = q[j];
      d->qvel[arm.dof_adr[j]] = qd[j];
      d->qacc[arm.dof_adr[j]] = qdd[j];
    }
    // mj_inverse, not mj_forward: forward would overwrite qacc with the dynamics' own
    mj_inverse(m, d);
    const mjtNum* sd = d->sensordata;
    out.upper.acc_mps2[i] = Vec(sd + arm.upper_acc);
    out.upper.gyr_radps[i] = Vec(sd + arm.upper_gyr);
    out.upper.mag_uT[i] = Vec(sd + arm.upper_mag);
    out.fore.acc_mps2[i] = Vec(sd + arm.fore_acc);
    out.fore.gyr_radps[i] = Vec(sd + arm.fore_gyr);
    out.fore.mag_uT[i] = Vec(sd + arm.fore_mag);
    for (Tissue& ts : tissues) {
      if (!ts.on) continue;
      // the site's rate, angular acceleration and specific force, site frame
      mjtNum vel[6], acc[6];
      mj_objectVelocity(m, d, mjOBJ_SITE, ts.site, vel, 1);
      mj_objectAcceleration(m, d, mjOBJ_SITE, ts.site, acc, 1);
      const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(d->site_xmat +
                                                                             9 * ts.site);
      const Eigen::Vector3d f = Vec(acc + 3);
      const Eigen::Vector3d a = f + R.transpose() * Vec(m->opt.gravity);  // f = a − g
      ts.off = ts.model.Step(i == 0 ? 0.0 : dt_s, a, q[kElbowFlexion], qd[kElbowFlexion],
                             qdd[kElbowFlexion]);
      SensorSignalsWithOffset(ts.off, Vec(vel), Vec(acc), f, ts.signal->mag_uT[i],
                              ts.signal->gyr_radps[i], ts.signal->acc_mps2[i],
                              ts.signal->mag_uT[i]);
    }

    if (i % static_cast<std::size_t>(every) != 0) continue;
    TruthSample ts;
    ts.t_s = t;
    ts.q_world_upper = NedFromMj(QuatOfMat(d->xmat + 9 * arm.body_upper));
    ts.q_world_fore = NedFromMj(QuatOfMat(d->xmat + 9 * arm.body_fore));
    ts.q_world_imu_upper = NedFromMj(QuatOfMat(d->site_xmat + 9 * arm.site_imu_upper));
    ts.q_world_imu_fore = NedFromMj(QuatOfMat(d->site_xmat + 9 * arm.site_imu_fore));
    if (tissues[0].on)
      ts.q_world_imu_upper = (ts.q_world_imu_upper * tissues[0].off.q_site_sensor).normalized();
    if (tissues[1].on)
      ts.q_world_imu_fore = (ts.q_world_imu_fore * tissues[1].off.q_site_sensor).normalized();
    const Eigen::Vector3d shoulder = Vec(d->site_xpos + 3 * arm.site_shoulder);
    ts.elbow_m = NedFromMj(Vec(d->xpos + 3 * arm.body_fore) - shoulder);
    ts.wrist_m = NedFromMj(Vec(d->site_xpos + 3 * arm.site_wrist) - shoulder);
    ts.flexion_rad = q[kElbowFlexion];
    ts.carrying_rad = q[kElbowCarrying];
    ts.pronation_rad = q[kForearmPronation];
    for (int j = 0; j < kArmDof; ++j) ts.q_rad[j] = q[j];
    out.truth.push_back(ts);
  }
  return out;
}

}  // namespace armsim::sim
