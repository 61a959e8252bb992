#include "sim/sensors/magnetic_field.h"

#include <Eigen/Geometry>
#include <algorithm>

namespace armsim::sim {

Eigen::Vector3d FieldSources::At(const Eigen::Vector3d& p_m) const {
  Eigen::Vector3d b = gradient_uT_per_m * p_m;
  constexpr double kMu0Over4PiUt = 0.1;  // μ₀/(4π) = 10⁻⁷ T·m/A = 0.1 µT·m/A
  for (const MagneticDipole& d : dipoles) {
    const Eigen::Vector3d r = p_m - d.position_m;
    const double dist = std::max(r.norm(), kMinDipoleDistance_m);
    const Eigen::Vector3d u =
        r.norm() > 0.0 ? Eigen::Vector3d(r / r.norm()) : Eigen::Vector3d::UnitZ();
    b += kMu0Over4PiUt * (3.0 * d.moment_Am2.dot(u) * u - d.moment_Am2) / (dist * dist * dist);
  }
  return b;
}

}  // namespace armsim::sim
