#include "sim/model/arm_ik.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "tracker/rotation.h"

namespace armsim::sim {
namespace {

constexpr int kSolved = 4;  // shoulder flexion, abduction, rotation, elbow flexion
constexpr double kTol_m = 1e-10;
constexpr int kMaxIter = 50;
constexpr double kRadToDeg = tracker::kDegPerRad;

std::string Format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

}  // namespace

ArmIk::ArmIk(const mjModel* m) : m_(m), arm_(m), d_(MakeData(m)) {}

std::optional<std::string> ArmIk::Solve(const IkTarget& target, Eigen::VectorXd& q) const {
  const double l1 = arm_.upper_length_m, l2 = arm_.fore_length_m;
  const Eigen::Vector3d& w = target.wrist_mj;
  const double dist = w.norm();
  // keep a margin from full extension and full folding, where the swivel circle degenerates
  if (dist > (l1 + l2) * 0.995 || dist < std::abs(l1 - l2) + 0.05 * (l1 + l2))
    return Format("wrist target %.3f m from the shoulder is out of reach (%.3f–%.3f m)", dist,
                  std::abs(l1 - l2) + 0.05 * (l1 + l2), (l1 + l2) * 0.995);
  // elbow on the swivel circle: centre a·u, radius r, angle from the lowest point
  const Eigen::Vector3d u = w / dist;
  const double a = (l1 * l1 - l2 * l2 + dist * dist) / (2.0 * dist);
  const double r = std::sqrt(std::max(0.0, l1 * l1 - a * a));
  Eigen::Vector3d down(0.0, 0.0, -1.0);
  Eigen::Vector3d n_down = down - down.dot(u) * u;
  if (n_down.norm() < 1e-6) n_down = Eigen::Vector3d(-1.0, 0.0, 0.0);  // wrist straight below
  n_down.normalize();
  const Eigen::Vector3d n_lat = n_down.cross(u);  // right-hand lateral side (−y when u is forward)
  const Eigen::Vector3d elbow =
      a * u + r * (std::cos(target.swivel_rad) * n_down + std::sin(target.swivel_rad) * n_lat);

  mjData* d = d_.get();
  for (int j = 0; j < kArmDof; ++j) d->qpos[arm_.qpos_adr[j]] = q[j];
  d->qpos[arm_.qpos_adr[kElbowCarrying]] = target.carrying_rad;
  d->qpos[arm_.qpos_adr[kForearmPronation]] = target.pronation_rad;
  const mjtNum* shoulder = nullptr;
  Eigen::Matrix<double, 3, kArmDof, Eigen::RowMajor> jp, jb;  // MuJoCo's 3×nv, row-major
  Eigen::Matrix<double, 6, kSolved> J;
  Eigen::Matrix<double, 6, 1> res;
  double err = 0.0;
  for (int iter = 0; iter < kMaxIter; ++iter) {
    mj_kinematics(m_, d);
    mj_comPos(m_, d);
    shoulder = d->site_xpos + 3 * arm_.site_shoulder;
    const mjtNum* pw = d->site_xpos + 3 * arm_.site_wrist;
    const mjtNum* pe = d->xpos + 3 * arm_.body_fore;
    for (int k = 0; k < 3; ++k) {
      res[k] = pw[k] - shoulder[k] - w[k];
      res[3 + k] = pe[k] - shoulder[k] - elbow[k];
    }
    err = res.norm();
    if (err < kTol_m) break;
    mj_jacSite(m_, d, jp.data(), nullptr, arm_.site_wrist);
    mj_jacBody(m_, d, jb.data(), nullptr, arm_.body_fore);
    for (int c = 0; c < kSolved; ++c) {
      J.block<3, 1>(0, c) = jp.col(arm_.dof_adr[c]);
      J.block<3, 1>(3, c) = jb.col(arm_.dof_adr[c]);
    }
    // Levenberg-damped Gauss–Newton step; the system is consistent, so damping only guards
    // the first steps from a far start
    const Eigen::Matrix<double, kSolved, kSolved> A =
        J.transpose() * J + 1e-9 * Eigen::Matrix<double, kSolved, kSolved>::Identity();
    const Eigen::Matrix<double, kSolved, 1> step = A.ldlt().solve(-J.transpose() * res);
    for (int c = 0; c < kSolved; ++c) d->qpos[arm_.qpos_adr[c]] += step[c];
  }
  if (!(err < 1e-9)) return Format("inverse kinematics did not converge (residual %.3g m)", err);
  for (int j = 0; j < kArmDof; ++j) {
    double v = d->qpos[arm_.qpos_adr[j]];
    const int jid = arm_.jnt_id[j];
    const double lo = m_->jnt_range[2 * jid], hi = m_->jnt_range[2 * jid + 1];
    if (m_->jnt_limited[jid] && (v < lo - 1e-9 || v > hi + 1e-9)) {
      return std::string("joint '") + kArmJointNames[j] + "' would need " +
             Format("%.1f° (range %.1f…%.1f°)", v * kRadToDeg, lo * kRadToDeg, hi * kRadToDeg);
    }
    q[j] = v;
  }
  return std::nullopt;
}

}  // namespace armsim::sim
