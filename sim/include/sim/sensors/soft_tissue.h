#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

/// Soft-tissue artefact: the IMU sits on skin and muscle, not on the bone, so it moves relative to
/// its segment. Three mechanisms, composed (docs/sensor-models.md, "Soft-tissue artefact"):
/// 1. wobbling: the sensor and the tissue under it are a damped spring driven by the segment's
///    acceleration at the site, p̈ + 2ζω₀ṗ + ω₀²p = −gain·a (site frame); the displacement also
///    rocks the sensor, θ = rocking_rad_per_m · (p_z, −p_y... see RockingAngles);
/// 2. skin sliding with the elbow: displacement along the segment and a twist about it, both
///    proportional to elbow flexion;
/// 3. a band-limited random motion: each component of a small rotation vector φ (site frame) and
///    of a displacement d is a flat-spectrum sum of sinusoids of a given RMS (BandLimitedSignal),
///    added to the displacement and applied as q_site_sensor = exp(φ) ⊗ q_{1,2}.
/// The offset's derivatives are exact for the trajectory integrated, so the sensor's signals are
/// those of the sensor's own motion (sim/src/motion/playback.cc composes them with the site's
/// motion).
namespace armsim::sim {

struct SoftTissueParams {
  double frequency_hz = 0.0;       ///< natural frequency ω₀/2π of the wobble; 0: no wobble
  double damping_ratio = 0.5;      ///< ζ
  double gain = 1.0;               ///< drive: 1 = a free mass on the spring
  double rocking_rad_per_m = 0.0;  ///< tilt of the sensor per metre of transverse displacement
  double slide_m_per_rad = 0.0;    ///< displacement along the segment per rad of elbow flexion
  double twist_rad_per_rad = 0.0;  ///< rotation about the segment per rad of elbow flexion
  /// random motion (mechanism 3): RMS of the rotation vector's components about the site's x (the
  /// segment's long axis), y and z, rad; 0: none about that axis
  Eigen::Vector3d random_rot_rms_rad = Eigen::Vector3d::Zero();
  /// RMS of the random displacement along the site's x, y, z, each axis on its own (the 3-D RMS
  /// is the norm of this vector), m
  Eigen::Vector3d random_disp_rms_m = Eigen::Vector3d::Zero();
  std::array<double, 2> random_band_hz{0.5, 5.0};  ///< [low, high] of the flat spectrum, Hz
  int random_components = 16;                      ///< sinusoids per axis
  /// seed of the random motion's frequencies and phases: not a scenario key; the run sets it to
  /// DeriveSeed(run seed, seed_stream::kSoftTissue + unit) (sim/run/seed_streams.h)
  std::uint64_t random_seed = 0;
  bool HasRandom() const {
    return (random_rot_rms_rad.array() != 0.0).any() || (random_disp_rms_m.array() != 0.0).any();
  }
  bool IsOff() const {
    return frequency_hz == 0.0 && slide_m_per_rad == 0.0 && twist_rad_per_rad == 0.0 &&
           !HasRandom();
  }
  void Validate() const;  ///< throws tracker::ParamError; the field is the scenario key
};

/// A flat-spectrum band-limited random signal, x(t) = Σᵢ A·sin(ωᵢt + φᵢ), i = 0 … N−1, with
/// equal amplitudes A = rms·√(2/N) (so the long-run RMS is exactly `rms`), one frequency in the
/// middle half of each of N equal sub-bands of [lo, hi], fᵢ = lo + (hi − lo)(i + ¼ + ½uᵢ)/N with
/// uᵢ uniform in [0, 1) (no common period, no two closer than half a sub-band), and phases φᵢ
/// uniform in [0, 2π). ẋ and ẍ are exact.
class BandLimitedSignal {
 public:
  BandLimitedSignal() = default;
  /// Draws 2N numbers from `rng` (uᵢ, φᵢ in turn) whatever `rms`, so that one signal being zero
  /// does not change the draws of the next.
  BandLimitedSignal(double rms, double lo_hz, double hi_hz, int components, std::mt19937_64& rng);
  void Evaluate(double t_s, double& x, double& xd, double& xdd) const;
  double amplitude() const { return amp_; }
  std::vector<double> frequencies_hz() const;

 private:
  double amp_ = 0.0;
  std::vector<double> omega_, phase_;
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
  /// The random motion's realisation comes from params.random_seed.
  explicit SoftTissue(const SoftTissueParams& params);
  /// Advances the wobble by dt_s under the site's linear acceleration a_site (site frame, m/s²,
  /// gravity excluded) and returns the offset at the new time for elbow flexion (and its
  /// derivatives) `flex`, `dflex`, `ddflex`. The random motion's clock starts at 0 at the first
  /// call and advances by dt_s each call.
  TissueOffset Step(double dt_s, const Eigen::Vector3d& a_site, double flex, double dflex,
                    double ddflex);

 private:
  SoftTissueParams params_;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero(), v_ = Eigen::Vector3d::Zero();
  double t_s_ = 0.0;  ///< time of the last offset returned
  bool random_ = false;
  BandLimitedSignal rot_[3], disp_[3];  ///< rotation-vector and displacement components
};

/// Body rate of R = exp([φ]×) for a time-varying rotation vector φ: Rᵀ·Ṙ = [J_r(φ)·φ̇]×, with the
/// right Jacobian J_r(φ) = I − (1 − cos θ)/θ²·[φ]× + (θ − sin θ)/θ³·[φ]×², θ = |φ|.
Eigen::Vector3d RotationVectorBodyRate(const Eigen::Vector3d& phi, const Eigen::Vector3d& phi_dot);

/// Signals of a sensor displaced by `off` from a site whose motion is (w, alpha, f) in the site
/// frame (rate, angular acceleration, specific force): the rigid-body transfer
/// f_p = f + α×r + ω×(ω×r) + 2ω×ṙ + r̈, then rotated into the sensor frame.
void SensorSignalsWithOffset(const TissueOffset& off, const Eigen::Vector3d& w_site,
                             const Eigen::Vector3d& alpha_site, const Eigen::Vector3d& f_site,
                             const Eigen::Vector3d& mag_site, Eigen::Vector3d& gyr,
                             Eigen::Vector3d& acc, Eigen::Vector3d& mag);

/// Soft-tissue presets by name ("none", "upper_arm", "forearm"); false for an unknown name.
bool SoftTissuePreset(const std::string& name, SoftTissueParams& out);

}  // namespace armsim::sim
