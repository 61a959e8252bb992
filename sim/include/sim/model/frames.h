#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

/// The one place where MuJoCo's world meets the tracker's.
///
/// MuJoCo world (models/arm.xml): x forward (the way the person faces, geographic south), y left
/// (east), z up. Tracker world (the paper's G frame): north-east-down with the person facing south,
/// so north = −x_mj, east = +y_mj, down = −z_mj: a 180° rotation about y, R_ned_mj = diag(−1, 1,
/// −1).
namespace armsim::sim {

/// q_ned_mj: maps MuJoCo-world vectors into NED.
Eigen::Quaterniond QuatNedFromMj();
/// A MuJoCo-world vector in NED.
Eigen::Vector3d NedFromMj(const Eigen::Vector3d& v_mj);
/// q_ned_b from q_mj_b (both map body-frame vectors into the named world).
Eigen::Quaterniond NedFromMj(const Eigen::Quaterniond& q_mj_b);

/// q_enu_ned: maps NED vectors into ENU (east-north-up, the frame of BROAD's references):
/// x_enu = y_ned (east), y_enu = x_ned (north), z_enu = −z_ned, a half turn about (1, 1, 0)/√2.
const Eigen::Quaterniond& QuatEnuFromNed();

}  // namespace armsim::sim
