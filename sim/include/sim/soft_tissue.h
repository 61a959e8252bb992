#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

/// Soft-tissue artefact: the IMU sits on skin and muscle, not on the bone, so it moves relative to
/// its segment. Two mechanisms (docs/sensor-models.md, "Soft-tissue artefact"):
/// 1. wobbling: the sensor and the tissue under it are a damped spring driven by the segment's
///    acceleration at the site, p̈ + 2ζω₀ṗ + ω₀²p = −gain·a (site frame); the displacement also
///    rocks the sensor, θ = rocking_rad_per_m · (p_z, −p_y... see RockingAngles);
/// 2. skin sliding with the elbow: displacement along the segment and a twist about it, both
///    proportional to elbow flexion.
/// The offset's derivatives are exact for the trajectory integrated, so the sensor's signals are
/// those of the sensor's own motion (sim/playback.cc composes them with the site's motion).
namespace armsim::sim {

struct SoftTissueParams {
  double frequency_hz = 0.0;       ///< natural frequency ω₀/2π of the wobble; 0: no wobble
  double damping_ratio = 0.5;      ///< ζ
  double gain = 1.0;               ///< drive: 1 = a free mass on the spring
  double rocking_rad_per_m = 0.0;  ///< tilt of the sensor per metre of transverse displacement
  double slide_m_per_rad = 0.0;    ///< displacement along the segment per rad of elbow flexion
  double twist_rad_per_rad = 0.0;  ///< rotation about the segment per rad of elbow flexion
  bool IsOff() const {
    return frequency_hz == 0.0 && slide_m_per_rad == 0.0 && twist_rad_per_rad == 0.0;
  }
  void Validate() const;  ///< throws std::invalid_argument "field ..."
};

/// Pose of the sensor relative to its nominal site, with derivatives, in the site frame.
struct TissueOffset {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), pd = Eigen::Vector3d::Zero(),
                  pdd = Eigen::Vector3d::Zero();  ///< displacement, m, m/s, m/s²
  Eigen::Quaterniond q_site_sensor = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_rel_sensor =
      Eigen::Vector3d::Zero();  ///< sensor rate relative to the site, sensor frame
};

class SoftTissue {
 public:
  explicit SoftTissue(const SoftTissueParams& params) : params_(params) {}
  /// Advances the wobble by dt_s under the site's linear acceleration a_site (site frame, m/s²,
  /// gravity excluded) and returns the offset at the new time for elbow flexion (and its
  /// derivatives) `flex`, `dflex`, `ddflex`.
  TissueOffset Step(double dt_s, const Eigen::Vector3d& a_site, double flex, double dflex,
                    double ddflex);

 private:
  SoftTissueParams params_;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero(), v_ = Eigen::Vector3d::Zero();
};

/// Signals of a sensor displaced by `off` from a site whose motion is (w, alpha, f) in the site
/// frame (rate, angular acceleration, specific force): the rigid-body transfer
/// f_p = f + α×r + ω×(ω×r) + 2ω×ṙ + r̈, then rotated into the sensor frame.
void SensorSignalsWithOffset(const TissueOffset& off, const Eigen::Vector3d& w_site,
                             const Eigen::Vector3d& alpha_site, const Eigen::Vector3d& f_site,
                             const Eigen::Vector3d& mag_site, Eigen::Vector3d& gyr,
                             Eigen::Vector3d& acc, Eigen::Vector3d& mag);

}  // namespace armsim::sim
