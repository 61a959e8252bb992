#include "sim/motion/playback.h"

#include <cmath>
#include <stdexcept>

#include "sim/model/arm_model.h"
#include "sim/model/frames.h"
#include "sim/model/sensor_step.h"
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

std::size_t PlaybackSteps(const Motion& motion, double internal_rate_hz) {
  return static_cast<std::size_t>(std::floor(motion.duration_s() * internal_rate_hz + 1e-9)) + 1;
}

PlaybackResult Play(const mjModel* m, const Motion& motion, double internal_rate_hz,
                    double truth_rate_hz, const SoftTissueParams& tissue_upper,
                    const SoftTissueParams& tissue_fore, mjData* reuse) {
  const std::size_t n = PlaybackSteps(motion, internal_rate_hz);
  IdealImuSignal upper, fore;
  for (IdealImuSignal* s : {&upper, &fore}) {
    s->rate_hz = internal_rate_hz;
    s->gyr_radps.reserve(n);
    s->acc_mps2.reserve(n);
    s->mag_uT.reserve(n);
  }
  PlaybackResult out = Play(m, motion, internal_rate_hz, truth_rate_hz, tissue_upper, tissue_fore,
                            reuse, [&](const IdealImuPoint& u, const IdealImuPoint& f) {
                              for (auto [s, x] : {std::pair{&upper, &u}, std::pair{&fore, &f}}) {
                                s->gyr_radps.push_back(x->gyr_radps);
                                s->acc_mps2.push_back(x->acc_mps2);
                                s->mag_uT.push_back(x->mag_uT);
                              }
                            });
  out.upper = std::move(upper);
  out.fore = std::move(fore);
  return out;
}

PlaybackResult Play(const mjModel* m, const Motion& motion, double internal_rate_hz,
                    double truth_rate_hz, const SoftTissueParams& tissue_upper,
                    const SoftTissueParams& tissue_fore, mjData* reuse, const PlaybackSink& sink,
                    const TruthSink& truth_sink, const FieldSources* field) {
  if (field != nullptr && field->IsOff()) field = nullptr;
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
  const std::size_t n = PlaybackSteps(motion, internal_rate_hz);
  out.steps = n;
  out.simulated_s = static_cast<double>(n - 1) / internal_rate_hz;
  out.upper.rate_hz = out.fore.rate_hz = internal_rate_hz;
  if (!truth_sink) out.truth.reserve(n / every + 1);

  double q[kArmDof], qd[kArmDof], qdd[kArmDof];
  struct Tissue {
    bool on;
    SoftTissue model;
    int site;
    IdealImuPoint* signal;
    TissueOffset off;
  };
  IdealImuPoint point[2];  // this step's signals: upper, fore
  Tissue tissues[2] = {
      {!tissue_upper.IsOff(), SoftTissue(tissue_upper), arm.site_imu_upper, &point[0], {}},
      {!tissue_fore.IsOff(), SoftTissue(tissue_fore), arm.site_imu_fore, &point[1], {}}};
  const double dt_s = 1.0 / internal_rate_hz;
  const SensorPipeline pipeline = PipelineFor(m);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / internal_rate_hz;
    motion.Evaluate(t, q, qd, qdd);
    for (int j = 0; j < kArmDof; ++j) {
      d->qpos[arm.qpos_adr[j]] = q[j];
      d->qvel[arm.dof_adr[j]] = qd[j];
      d->qacc[arm.dof_adr[j]] = qdd[j];
    }
    // the prescribed qacc's kinematics (not mj_forward: it would overwrite qacc with the
    // dynamics' own)
    SensorStep(m, d, pipeline);
    const mjtNum* sd = d->sensordata;
    point[0].acc_mps2 = Vec(sd + arm.upper_acc);
    point[0].gyr_radps = Vec(sd + arm.upper_gyr);
    point[0].mag_uT = Vec(sd + arm.upper_mag);
    point[1].acc_mps2 = Vec(sd + arm.fore_acc);
    point[1].gyr_radps = Vec(sd + arm.fore_gyr);
    point[1].mag_uT = Vec(sd + arm.fore_mag);
    if (field != nullptr) {  // the room's sources at each site, in the site's frame
      const Eigen::Vector3d shoulder = Vec(d->site_xpos + 3 * arm.site_shoulder);
      for (int k = 0; k < 2; ++k) {
        const int site = k == 0 ? arm.site_imu_upper : arm.site_imu_fore;
        const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(d->site_xmat +
                                                                               9 * site);
        point[k].mag_uT += R.transpose() * field->At(Vec(d->site_xpos + 3 * site) - shoulder);
      }
    }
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
      SensorSignalsWithOffset(ts.off, Vec(vel), Vec(acc), f, ts.signal->mag_uT,
                              ts.signal->gyr_radps, ts.signal->acc_mps2, ts.signal->mag_uT);
    }
    sink(point[0], point[1]);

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
    if (truth_sink)
      truth_sink(ts);
    else
      out.truth.push_back(ts);
  }
  return out;
}

}  // namespace armsim::sim
