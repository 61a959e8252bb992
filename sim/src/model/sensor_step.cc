#include "sim/model/sensor_step.h"

namespace armsim::sim {

SensorPipeline PipelineFor(const mjModel* m) {
  for (int i = 0; i < m->nsensor; ++i) {
    // a camera's frame is computed by mj_camlight, which the kinematic stages skip
    if (m->sensor_objtype[i] == mjOBJ_CAMERA || m->sensor_reftype[i] == mjOBJ_CAMERA)
      return SensorPipeline::kInverse;
    switch (m->sensor_type[i]) {
      case mjSENS_ACCELEROMETER:
      case mjSENS_GYRO:
      case mjSENS_MAGNETOMETER:
      case mjSENS_VELOCIMETER:
      case mjSENS_FRAMEPOS:
      case mjSENS_FRAMEQUAT:
      case mjSENS_FRAMEXAXIS:
      case mjSENS_FRAMEYAXIS:
      case mjSENS_FRAMEZAXIS:
      case mjSENS_FRAMELINVEL:
      case mjSENS_FRAMEANGVEL:
      case mjSENS_FRAMELINACC:
      case mjSENS_FRAMEANGACC:
      case mjSENS_JOINTPOS:
      case mjSENS_JOINTVEL:
        break;
      default:
        return SensorPipeline::kInverse;  // touch, force, tendon, actuator, user, ...
    }
  }
  return SensorPipeline::kKinematic;
}

void SensorStep(const mjModel* m, mjData* d, SensorPipeline p) {
  if (p == SensorPipeline::kInverse) {
    mj_inverse(m, d);
    return;
  }
  mj_kinematics(m, d);  // xpos, xquat, site_xpos, site_xmat
  mj_comPos(m, d);      // cinert, cdof: the velocity and acceleration stages' frames
  mj_sensorPos(m, d);   // magnetometer, frame pos/axes, joint pos
  mj_comVel(m, d);      // cvel, cdof_dot
  mj_sensorVel(m, d);   // gyro, velocimeter, frame vel, joint vel
  mj_sensorAcc(m, d);   // accelerometer, frame acc (cacc from mj_rnePostConstraint)
}

}  // namespace armsim::sim
