#pragma once

#include <mujoco/mujoco.h>

/// One playback step's kinematics and sensor readings from a prescribed qpos, qvel, qacc. The
/// harness needs positions, velocities, accelerations and sensordata, never the joint torques,
/// so where every sensor of the model is one these stages compute, it runs MuJoCo's kinematic
/// chain alone — mj_kinematics, mj_comPos, mj_sensorPos, mj_comVel, mj_sensorVel, mj_sensorAcc
/// (which runs mj_rnePostConstraint for cacc) — instead of mj_inverse, which adds the inertia,
/// its factorisation, passive forces, constraints and the inverse dynamics' RNE. The results the
/// harness reads (sensordata, site_xpos, site_xmat, cvel, cacc) are the same numbers
/// (tests/sim/model/sensor_step_test.cc checks them bit for bit); qfrc_inverse is not computed.
namespace armsim::sim {

enum class SensorPipeline {
  kKinematic,  ///< the kinematic stages above (what the harness uses where it can)
  kInverse,    ///< mj_inverse (any model; also computes the joint torques)
};

/// kKinematic when every sensor of `m` is an accelerometer, gyro, magnetometer, velocimeter,
/// frame sensor (pos, quat, axes, lin/ang vel and acc, not of or relative to a camera) or joint
/// position/velocity sensor; kInverse otherwise.
SensorPipeline PipelineFor(const mjModel* m);

/// The step: d->qpos, qvel, qacc set by the caller.
void SensorStep(const mjModel* m, mjData* d, SensorPipeline p);

}  // namespace armsim::sim
