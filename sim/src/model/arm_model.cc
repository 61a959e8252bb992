#include "sim/model/arm_model.h"

#include <cmath>
#include <stdexcept>

#include "sim/model/mujoco_model.h"

namespace armsim::sim {

const std::array<const char*, kArmDof> kArmJointNames = {"shoulder_flexion",  "shoulder_abduction",
                                                         "shoulder_rotation", "elbow_flexion",
                                                         "elbow_carrying",    "forearm_pronation"};

int ArmModel::JointIndex(const std::string& name) {
  for (int j = 0; j < kArmDof; ++j)
    if (name == kArmJointNames[j]) return j;
  return -1;
}

ArmModel::ArmModel(const mjModel* model) : m(model) {
  if (m->nq != kArmDof || m->nv != kArmDof)
    throw std::runtime_error("arm model must have exactly the " + std::to_string(kArmDof) +
                             " arm hinges (nq=" + std::to_string(m->nq) + ")");
  for (int j = 0; j < kArmDof; ++j) {
    const int id = RequireId(m, mjOBJ_JOINT, kArmJointNames[j]);
    if (m->jnt_type[id] != mjJNT_HINGE)
      throw std::runtime_error(std::string("joint '") + kArmJointNames[j] + "' must be a hinge");
    jnt_id[j] = id;
    qpos_adr[j] = m->jnt_qposadr[id];
    dof_adr[j] = m->jnt_dofadr[id];
  }
  body_upper = RequireId(m, mjOBJ_BODY, "upper_arm");
  body_fore = RequireId(m, mjOBJ_BODY, "forearm");
  site_shoulder = RequireId(m, mjOBJ_SITE, "shoulder");
  site_wrist = RequireId(m, mjOBJ_SITE, "wrist");
  site_imu_upper = RequireId(m, mjOBJ_SITE, "imu_upper");
  site_imu_fore = RequireId(m, mjOBJ_SITE, "imu_fore");
  auto adr = [&](const char* name) { return m->sensor_adr[RequireId(m, mjOBJ_SENSOR, name)]; };
  upper_acc = adr("upper_acc");
  upper_gyr = adr("upper_gyr");
  upper_mag = adr("upper_mag");
  fore_acc = adr("fore_acc");
  fore_gyr = adr("fore_gyr");
  fore_mag = adr("fore_mag");
  const mjtNum* p = m->body_pos + 3 * body_fore;
  upper_length_m = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  const mjtNum* w = m->site_pos + 3 * site_wrist;
  fore_length_m = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
}

}  // namespace armsim::sim
