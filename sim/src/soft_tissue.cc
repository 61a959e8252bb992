#include "sim/soft_tissue.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace armsim::sim {
namespace {
constexpr double kTwoPi = 6.283185307179586;

void Require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string(field) + " " + what);
}
}  // namespace

void SoftTissueParams::Validate() const {
  Require(std::isfinite(frequency_hz) &&
              (frequency_hz == 0.0 || (frequency_hz >= 1.0 && frequency_hz <= 100.0)),
          "frequency_hz", "must be 0 (off) or in [1, 100] Hz");
  Require(std::isfinite(damping_ratio) && damping_ratio > 0.0 && damping_ratio <= 5.0,
          "damping_ratio", "must be in (0, 5]");
  Require(std::isfinite(gain) && gain >= 0.0 && gain <= 10.0, "gain", "must be in [0, 10]");
  Require(std::isfinite(rocking_rad_per_m) && std::abs(rocking_rad_per_m) <= 100.0,
          "rocking_deg_per_mm", "must be within ±5.7°/mm");
  Require(std::isfinite(slide_m_per_rad) && std::abs(slide_m_per_rad) <= 0.05, "slide_mm_per_deg",
          "must be within ±0.87 mm/°");
  Require(std::isfinite(twist_rad_per_rad) && std::abs(twist_rad_per_rad) <= 0.5,
          "twist_deg_per_deg", "must be within ±0.5°/°");
}

TissueOffset SoftTissue::Step(double dt_s, const Eigen::Vector3d& a_site, double flex, double dflex,
                              double ddflex) {
  TissueOffset off;
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  if (params_.frequency_hz > 0.0) {
    const double w0 = kTwoPi * params_.frequency_hz, z = params_.damping_ratio;
    // semi-implicit Euler: stable for ω₀·dt ≪ 1 (at 1 kHz and 12 Hz, ω₀·dt = 0.075)
    acc = -params_.gain * a_site - 2.0 * z * w0 * v_ - w0 * w0 * p_;
    v_ += dt_s * acc;
    p_ += dt_s * v_;
    acc = -params_.gain * a_site - 2.0 * z * w0 * v_ - w0 * w0 * p_;  // consistent with (p, v) now
  }
  off.p = p_;
  off.pd = v_;
  off.pdd = acc;
  // skin sliding along the segment (x) with flexion
  off.p.x() += params_.slide_m_per_rad * flex;
  off.pd.x() += params_.slide_m_per_rad * dflex;
  off.pdd.x() += params_.slide_m_per_rad * ddflex;
  // rotation: twist about x with flexion, rocking about y and z with the transverse wobble
  // (a sensor pushed along +z tips about −y, along +y about +z), applied as Rx·Ry·Rz
  const double k = params_.rocking_rad_per_m;
  const double ax = params_.twist_rad_per_rad * flex, dax = params_.twist_rad_per_rad * dflex;
  const double ay = -k * p_.z(), day = -k * v_.z();
  const double az = k * p_.y(), daz = k * v_.y();
  const Eigen::AngleAxisd rx(ax, Eigen::Vector3d::UnitX()), ry(ay, Eigen::Vector3d::UnitY()),
      rz(az, Eigen::Vector3d::UnitZ());
  off.q_site_sensor = Eigen::Quaterniond(rx * ry * rz);
  // exact body rate of R = Rx(ax)·Ry(ay)·Rz(az): ω = Rzᵀ·Ryᵀ·(ȧx e_x) + Rzᵀ·(ȧy e_y) + ȧz e_z
  const Eigen::Matrix3d Ry = ry.toRotationMatrix(), Rz = rz.toRotationMatrix();
  off.w_rel_sensor =
      Rz.transpose() * (Ry.transpose() * Eigen::Vector3d(dax, 0, 0) + Eigen::Vector3d(0, day, 0)) +
      Eigen::Vector3d(0, 0, daz);
  return off;
}

void SensorSignalsWithOffset(const TissueOffset& off, const Eigen::Vector3d& w,
                             const Eigen::Vector3d& alpha, const Eigen::Vector3d& f,
                             const Eigen::Vector3d& mag_site, Eigen::Vector3d& gyr,
                             Eigen::Vector3d& acc, Eigen::Vector3d& mag) {
  const Eigen::Vector3d& r = off.p;
  const Eigen::Vector3d f_p =
      f + alpha.cross(r) + w.cross(w.cross(r)) + 2.0 * w.cross(off.pd) + off.pdd;
  const Eigen::Matrix3d R_sensor_site = off.q_site_sensor.conjugate().toRotationMatrix();
  acc = R_sensor_site * f_p;
  gyr = R_sensor_site * w + off.w_rel_sensor;
  mag = R_sensor_site * mag_site;
}

}  // namespace armsim::sim
