#include "sim/sensors/soft_tissue.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "tracker/param_error.h"
#include "tracker/rotation.h"

namespace armsim::sim {
namespace {
constexpr double kTwoPi = 2.0 * tracker::kPi;

void Require(bool ok, const char* field, const char* what) {
  if (!ok) throw tracker::ParamError("SoftTissueParams", field, what);
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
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
  // the file's units in the messages: the field name is the scenario key
  constexpr double kMaxRotRad = 20.0 * kTwoPi / 360.0;
  Require(random_rot_rms_rad.allFinite() && (random_rot_rms_rad.array() >= 0.0).all() &&
              (random_rot_rms_rad.array() <= kMaxRotRad * (1.0 + 1e-12)).all(),
          "random_rot_rms_deg", "must be finite, each in [0, 20]°");
  Require(random_disp_rms_m.allFinite() && (random_disp_rms_m.array() >= 0.0).all() &&
              (random_disp_rms_m.array() <= 0.05 * (1.0 + 1e-12)).all(),
          "random_disp_rms_mm", "must be finite, each in [0, 50] mm");
  Require(std::isfinite(random_band_hz[0]) && std::isfinite(random_band_hz[1]) &&
              random_band_hz[0] > 0.0 && random_band_hz[0] < random_band_hz[1] &&
              random_band_hz[1] <= 50.0,
          "random_band_hz", "must be [low, high] with 0 < low < high ≤ 50 Hz");
  Require(random_components >= 1 && random_components <= 200, "random_components",
          "must be in [1, 200]");
}

BandLimitedSignal::BandLimitedSignal(double rms, double lo_hz, double hi_hz, int components,
                                     std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0), phase(0.0, kTwoPi);
  // equal amplitudes A with N·A²/2 = rms²
  amp_ = rms * std::sqrt(2.0 / components);
  for (int i = 0; i < components; ++i) {
    // one frequency in the middle half of each of N equal sub-bands: no common period, and no
    // two closer than half a sub-band (no slow beat that would make short windows' RMS wander)
    const double u = unit(rng);
    const double f = lo_hz + (hi_hz - lo_hz) * (i + 0.25 + 0.5 * u) / components;
    omega_.push_back(kTwoPi * f);
    phase_.push_back(phase(rng));
  }
}

void BandLimitedSignal::Evaluate(double t_s, double& x, double& xd, double& xdd) const {
  x = xd = xdd = 0.0;
  for (std::size_t i = 0; i < omega_.size(); ++i) {
    const double arg = omega_[i] * t_s + phase_[i], s = std::sin(arg), c = std::cos(arg);
    x += s;
    xd += omega_[i] * c;
    xdd -= omega_[i] * omega_[i] * s;
  }
  x *= amp_;
  xd *= amp_;
  xdd *= amp_;
}

std::vector<double> BandLimitedSignal::frequencies_hz() const {
  std::vector<double> f;
  for (double w : omega_) f.push_back(w / kTwoPi);
  return f;
}

Eigen::Vector3d RotationVectorBodyRate(const Eigen::Vector3d& phi, const Eigen::Vector3d& phi_dot) {
  const double th2 = phi.squaredNorm(), th = std::sqrt(th2);
  double a, b;  // (1 − cos θ)/θ², (θ − sin θ)/θ³
  if (th < 1e-4) {
    a = 0.5 - th2 / 24.0;
    b = 1.0 / 6.0 - th2 / 120.0;
  } else {
    a = (1.0 - std::cos(th)) / th2;
    b = (th - std::sin(th)) / (th2 * th);
  }
  const Eigen::Matrix3d S = Skew(phi);
  return phi_dot - a * (S * phi_dot) + b * (S * (S * phi_dot));
}

SoftTissue::SoftTissue(const SoftTissueParams& params)
    : params_(params), random_(params.HasRandom()) {
  if (!random_) return;  // no draws: the first two mechanisms exactly as without this one
  std::mt19937_64 rng(params_.random_seed);
  const double lo = params_.random_band_hz[0], hi = params_.random_band_hz[1];
  const int n = params_.random_components;
  // a fixed order of draws (rotation x, y, z, then displacement x, y, z), whatever is zero
  for (int k = 0; k < 3; ++k)
    rot_[k] = BandLimitedSignal(params_.random_rot_rms_rad[k], lo, hi, n, rng);
  for (int k = 0; k < 3; ++k)
    disp_[k] = BandLimitedSignal(params_.random_disp_rms_m[k], lo, hi, n, rng);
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

  t_s_ += dt_s;
  if (!random_) return off;
  // 3. the random motion at t: displacement added, rotation vector φ about the site's axes
  Eigen::Vector3d phi, dphi;
  for (int i = 0; i < 3; ++i) {
    double x, xd, xdd;
    disp_[i].Evaluate(t_s_, x, xd, xdd);
    off.p[i] += x;
    off.pd[i] += xd;
    off.pdd[i] += xdd;
    rot_[i].Evaluate(t_s_, phi[i], dphi[i], xdd);
  }
  // R = E·R₁₂ with E = exp([φ]×): Rᵀ·Ṙ = R₁₂ᵀ·[ω_E]×·R₁₂ + [ω₁₂]×, so ω = R₁₂ᵀ·ω_E + ω₁₂
  const double th = phi.norm();
  const Eigen::Quaterniond qe = th > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(th, phi / th))
                                         : Eigen::Quaterniond::Identity();
  const Eigen::Vector3d w_e = RotationVectorBodyRate(phi, dphi);
  off.w_rel_sensor = off.q_site_sensor.conjugate() * w_e + off.w_rel_sensor;
  off.q_site_sensor = qe * off.q_site_sensor;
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

bool SoftTissuePreset(const std::string& name, SoftTissueParams& out) {
  // Order-of-magnitude estimates of ours, not values taken from one study: marker/sensor motion on
  // the upper arm of several mm to ~1 cm and an underestimated humeral axial rotation (Cutti et al.
  // 2005, Gait & Posture 21:341; review: Leardini et al. 2005, Gait & Posture 21:212), and
  // wobbling-mass frequencies of the order of 10 Hz (Pain & Challis 2001). Less on the forearm,
  // whose sensor sits near the bony wrist.
  constexpr double kDeg = tracker::kRadPerDeg;
  SoftTissueParams p;
  if (name == "none") {
    out = p;
    return true;
  }
  if (name == "upper_arm") {
    p.frequency_hz = 10.0;
    p.damping_ratio = 0.5;
    p.rocking_rad_per_m = 0.5 * kDeg * 1e3;  // 0.5°/mm
    p.slide_m_per_rad = 0.1e-3 / kDeg;       // 0.1 mm/° → 9 mm over 90° of flexion
    p.twist_rad_per_rad = 0.05;              // 4.5° over 90° of flexion
    out = p;
    return true;
  }
  if (name == "foam") {
    // a sensor strapped on a foam pad (as in the published two-segment chain recordings with
    // "foam-mounted" units): a softer, slower spring than skin, weakly damped, tilting more per
    // millimetre, and a slow random rocking of a few degrees
    p.frequency_hz = 4.0;
    p.damping_ratio = 0.3;
    p.rocking_rad_per_m = 2.0 * kDeg * 1e3;  // 2°/mm
    p.random_rot_rms_rad = Eigen::Vector3d(2.0, 3.0, 3.0) * kDeg;
    p.random_disp_rms_m = Eigen::Vector3d(0.5e-3, 2e-3, 2e-3);
    p.random_band_hz = {0.2, 3.0};
    out = p;
    return true;
  }
  if (name == "forearm") {
    p.frequency_hz = 14.0;
    p.damping_ratio = 0.5;
    p.rocking_rad_per_m = 0.3 * kDeg * 1e3;
    p.slide_m_per_rad = 0.05e-3 / kDeg;
    p.twist_rad_per_rad = 0.03;
    out = p;
    return true;
  }
  return false;
}

}  // namespace armsim::sim
