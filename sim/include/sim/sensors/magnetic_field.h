#pragma once

#include <Eigen/Core>
#include <vector>

/// Field sources in the room (`magnetic:` in a scenario): what makes an indoor field
/// inhomogeneous, so that the two IMUs see different fields and moving the arm changes them.
/// They add to the model's uniform field (models/arm.xml `magnetic`). Positions are in the
/// person frame: x forward, y left, z up, origin at the shoulder (the MuJoCo world's axes), m.
/// Fields in µT.
namespace armsim::sim {

/// A point dipole: a steel object or a magnet, of moment m (A·m²) at `position_m`. Its field at
/// offset r from it is B = μ₀/(4π)·(3(m·r̂)r̂ − m)/|r|³ = 0.1 µT·m³/(A·m²)·(3(m·r̂)r̂ − m)/|r|³.
struct MagneticDipole {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_Am2 = Eigen::Vector3d::Zero();
};

/// The dipole field is not evaluated nearer than this to its source (a sensor passing through a
/// point source would see an infinite field): 1 cm, well inside any real object.
constexpr double kMinDipoleDistance_m = 0.01;

struct FieldSources {
  std::vector<MagneticDipole> dipoles;
  /// a uniform gradient about the shoulder: B adds G·p, G(i, j) = ∂B_i/∂p_j, µT/m (a field in a
  /// source-free region is curl- and divergence-free: G symmetric with trace 0; not enforced)
  Eigen::Matrix3d gradient_uT_per_m = Eigen::Matrix3d::Zero();
  bool IsOff() const { return dipoles.empty() && gradient_uT_per_m.isZero(0.0); }
  /// The added field at p (person frame, m), person-frame axes, µT.
  Eigen::Vector3d At(const Eigen::Vector3d& p_m) const;
};

}  // namespace armsim::sim
