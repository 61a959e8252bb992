#include "sim/calibration/bench_calibration.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/io/one_line.h"
#include "sim/model/min_jerk.h"
#include "tracker/calib_solvers.h"
#include "tracker/param_error.h"
#include "tracker/rotation.h"
#include "tracker/static_detector.h"
#include "tracker/triad_alignment.h"

namespace armsim::sim {

void BenchCalibrationConfig::Validate() const {
  if (!accel && !mag && !gyro)
    throw tracker::ParamError("BenchCalibrationConfig", "accel",
                              "must be true when mag and gyro are false (nothing to fit)");
  if (poses < 12 || poses > 500)
    throw tracker::ParamError("BenchCalibrationConfig", "poses", "must be in [12, 500]", poses);
  if (!std::isfinite(hold_s) || hold_s < 1.0 || hold_s > 60.0)
    throw tracker::ParamError("BenchCalibrationConfig", "hold_s", "must be in [1, 60] s");
  if (!std::isfinite(move_s) || move_s < 0.2 || move_s > 30.0)
    throw tracker::ParamError("BenchCalibrationConfig", "move_s", "must be in [0.2, 30] s");
  if (!std::isfinite(rate_hz) || (rate_hz != 0.0 && (rate_hz < 1.0 || rate_hz > 1000.0)))
    throw tracker::ParamError("BenchCalibrationConfig", "rate_hz",
                              "must be 0 (the IMU's own) or in [1, 1000] Hz");
  if (solver != "lm" && solver != "acor" && solver != "aco_paper")
    throw tracker::ParamError("BenchCalibrationConfig", "solver",
                              "unknown solver " + Quoted(solver) + " (known: lm, acor, aco_paper)");
}

namespace {

using tracker::AccelCalibration;
using tracker::CalibrationResult;
using tracker::CalibStatus;

using tracker::kPi;
constexpr double kDeg = tracker::kDegPerRad;

/// n unit directions on a Fibonacci sphere (z from +1 to −1, golden-angle azimuth steps).
std::vector<Eigen::Vector3d> Fibonacci(int n) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(n));
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(std::max(0.0, 1.0 - z * z));
    out.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return out;
}

/// The orientation (sensor → world) that puts world up at sensor direction `u`, turned by psi
/// about world up.
Eigen::Quaterniond WithUpAt(const Eigen::Vector3d& u, const Eigen::Vector3d& up, double psi) {
  const Eigen::Quaterniond r0 = Eigen::Quaterniond::FromTwoVectors(u, up);
  return (Eigen::Quaterniond(Eigen::AngleAxisd(psi, up)) * r0).normalized();
}

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// Largest angle from any of `probe` directions to the nearest of `dirs`, degrees.
double CoveringRadiusDeg(const std::vector<Eigen::Vector3d>& dirs) {
  double worst = 0.0;
  for (const Eigen::Vector3d& p : Fibonacci(2000)) {
    double best = kPi;
    for (const Eigen::Vector3d& d : dirs) best = std::min(best, AngleBetween(p, d));
    worst = std::max(worst, best);
  }
  return worst * kDeg;
}

/// Orientations the induced errors are evaluated at: 200 "up" directions on a Fibonacci sphere,
/// each turned about up by a golden-angle step (other than the bench's).
std::vector<Eigen::Quaterniond> EvaluationOrientations(const Eigen::Vector3d& up) {
  std::vector<Eigen::Quaterniond> q;
  const std::vector<Eigen::Vector3d> u = Fibonacci(200);
  for (std::size_t i = 0; i < u.size(); ++i)
    q.push_back(WithUpAt(u[i], up, 2.399963229728653 * static_cast<double>(i) + 0.5));
  return q;
}

Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

double RotationAngleDeg(const Eigen::Matrix3d& r) {
  return Eigen::AngleAxisd(Eigen::Matrix3d(r)).angle() * kDeg;
}

AngleStats Stats(const std::vector<double>& rad) {
  AngleStats s;
  double sum = 0.0;
  for (double a : rad) s.max_deg = std::max(s.max_deg, std::abs(a) * kDeg), sum += a * a;
  s.rms_deg = rad.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(rad.size())) * kDeg;
  return s;
}

Json StatsJson(const AngleStats& s) { return Json{{"max_deg", s.max_deg}, {"rms_deg", s.rms_deg}}; }
Json MatrixJson(const Eigen::Matrix3d& m) {
  Json rows = Json::array();
  for (int i = 0; i < 3; ++i) rows.push_back(Json{m(i, 0), m(i, 1), m(i, 2)});
  return rows;
}
Json VectorJson(const Eigen::Vector3d& v) { return Json{v.x(), v.y(), v.z()}; }

bool IsResult(CalibStatus s) {
  return s == CalibStatus::kConverged || s == CalibStatus::kIterationCap ||
         s == CalibStatus::kStalled;
}

CalibrationResult Fit(const std::string& solver, const std::vector<Eigen::Vector3d>& poses,
                      std::uint64_t seed) {
  if (solver == "acor") return tracker::FitAcor(poses, tracker::AcorParams{}, seed);
  if (solver == "aco_paper") return tracker::FitAcoPaper(poses, tracker::AcoPaperParams{}, seed);
  return tracker::FitLm(poses, tracker::LmParams{}, seed);
}

/// σ of one accelerometer axis of one output sample of the unit (white noise through its filter,
/// and quantisation), the largest axis, m/s².
double AccelSampleSigma(const TriadErrors& e, double internal_rate_hz, double rate_hz) {
  const double bw = e.BandwidthAt(rate_hz);
  double band = rate_hz;  // white noise sampled at the output rate: σ² = N²·f_s
  if (bw > 0.0) {
    const double alpha = 1.0 - std::exp(-2.0 * kPi * bw / internal_rate_hz);
    band = internal_rate_hz * alpha / (2.0 - alpha);
  }
  const double n = e.noise_density.maxCoeff();
  return std::sqrt(n * n * band + e.resolution * e.resolution / 12.0);
}

struct PoseMeans {
  std::vector<Eigen::Vector3d> acc_g, mag_uT;
};

/// The accelerometer's static intervals and, over the same samples, the magnetometer's means.
PoseMeans Means(const std::vector<tracker::ImuSample>& samples,
                const std::vector<tracker::StaticInterval>& intervals, double g) {
  PoseMeans m;
  m.acc_g = tracker::PoseAveragesG(intervals, g);
  std::size_t k = 0;
  for (const tracker::StaticInterval& iv : intervals) {
    while (k < samples.size() && samples[k].t_s < iv.t_begin_s - 1e-9) ++k;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (std::size_t j = k; j < samples.size() && samples[j].t_s <= iv.t_end_s + 1e-9; ++j)
      sum += samples[j].mag_uT, ++n;
    m.mag_uT.push_back(n > 0 ? Eigen::Vector3d(sum / n) : Eigen::Vector3d::Zero());
  }
  return m;
}

Json MagnitudeJson(const tracker::MagnitudeStats& s, double unit, const char* mean_key,
                   const char* std_key) {
  return Json{{mean_key, s.mean * unit}, {std_key, s.std * unit}};
}

/// Heading induced by the corrected magnetometer in the frame the tracker takes for the sensor's:
/// the accelerometer's corrected frame A (v_A = Q_A·v_sensor). At each orientation q (sensor →
/// world) the unit's noise-free reading K·S·q⁻¹B + h + b, corrected by cal and turned by R_A_M,
/// goes into the world with q·Q_Aᵀ; the angle about the vertical between its horizontal part and
/// the field's. What a tracker that levels with the accelerometer sees of the magnetometer.
AngleStats HeadingErrorInAccelFrame(const TriadErrors& unit_mag, const AccelCalibration& cal,
                                    double field_norm_uT, const Eigen::Matrix3d& R_A_M,
                                    const Eigen::Matrix3d& Q_A,
                                    const std::vector<Eigen::Quaterniond>& q_world_sensor,
                                    const Eigen::Vector3d& gravity, const Eigen::Vector3d& field) {
  const Eigen::Matrix3d K = unit_mag.Matrix() * unit_mag.soft_iron;
  const Eigen::Vector3d offset = unit_mag.hard_iron + unit_mag.bias, down = gravity.normalized();
  const Eigen::Vector3d h_true = field - field.dot(down) * down;
  std::vector<double> err;
  for (const Eigen::Quaterniond& q : q_world_sensor) {
    const Eigen::Vector3d m = K * (q.inverse() * field) + offset;
    const Eigen::Vector3d d = R_A_M * cal.Correct(m / field_norm_uT);
    const Eigen::Vector3d w = q.toRotationMatrix() * Q_A.transpose() * d;
    const Eigen::Vector3d h = w - w.dot(down) * down;
    err.push_back(std::atan2(h_true.cross(h).dot(down), h_true.dot(h)));
  }
  return Stats(err);
}

/// A gyro's residual error E (ω_out = E·ω_A, ω_A the true rate in the accelerometer's frame):
/// ‖E − I‖_F, the angle of the rotation nearest E, and the largest |σ_i(E) − 1|.
Json GyroErrorJson(const Eigen::Matrix3d& E) {
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(E).singularValues();
  return Json{{"frobenius", (E - Eigen::Matrix3d::Identity()).norm()},
              {"rotation_deg", RotationAngleDeg(NearestRotation(E))},
              {"scale_max", (sv.array() - 1.0).abs().maxCoeff()}};
}

}  // namespace

std::vector<Eigen::Quaterniond> BenchOrientations(int poses, const Eigen::Vector3d& gravity,
                                                  const Eigen::Vector3d& field) {
  const Eigen::Vector3d up = -gravity.normalized(), b = field.normalized();
  const std::vector<Eigen::Vector3d> ups = Fibonacci(poses);
  const auto n = ups.size();
  std::vector<Eigen::Quaterniond> q(n);
  std::vector<Eigen::Vector3d> m(n);  // the field's direction in the sensor frame
  // the angle about up (5° steps) that puts pose i's field direction farthest from those of the
  // poses in `others`
  auto place = [&](std::size_t i, std::size_t others) {
    double best = -1.0;
    for (int k = 0; k < 72; ++k) {
      const Eigen::Quaterniond c = WithUpAt(ups[i], up, k * 5.0 / kDeg);
      const Eigen::Vector3d mc = c.inverse() * b;
      double nearest = kPi;
      for (std::size_t j = 0; j < others; ++j)
        if (j != i) nearest = std::min(nearest, AngleBetween(mc, m[j]));
      if (nearest > best + 1e-12) best = nearest, q[i] = c, m[i] = mc;
    }
  };
  for (std::size_t i = 0; i < n; ++i) place(i, i);  // greedy, in recording order
  for (int sweep = 0; sweep < 4; ++sweep)           // then each against all the others
    for (std::size_t i = 0; i < n; ++i) place(i, n);
  return q;
}

BenchSignal BuildBenchSignal(const BenchCalibrationConfig& cfg, double internal_rate_hz,
                             const Eigen::Vector3d& gravity, const Eigen::Vector3d& field) {
  BenchSignal s;
  const std::vector<Eigen::Quaterniond> q = BenchOrientations(cfg.poses, gravity, field);
  const double period = cfg.hold_s + cfg.move_s;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double t0 = static_cast<double>(i) * period;
    s.poses.push_back({q[i], t0, t0 + cfg.hold_s});
  }
  s.duration_s =
      static_cast<double>(cfg.poses) * cfg.hold_s + static_cast<double>(cfg.poses - 1) * cfg.move_s;
  // the rotation vector of each move, in the frame of the pose it starts from (shortest way)
  std::vector<Eigen::Vector3d> phi(q.size(), Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i + 1 < q.size(); ++i) {
    Eigen::Quaterniond d = (q[i].inverse() * q[i + 1]).normalized();
    if (d.w() < 0.0) d.coeffs() = -d.coeffs();
    const Eigen::AngleAxisd aa(d);
    phi[i] = aa.angle() * aa.axis();
  }
  IdealImuSignal& x = s.ideal;
  x.rate_hz = internal_rate_hz;
  const auto n = static_cast<std::size_t>(std::llround(s.duration_s * internal_rate_hz)) + 1;
  x.gyr_radps.resize(n), x.acc_mps2.resize(n), x.mag_uT.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double t = static_cast<double>(j) / internal_rate_hz;
    auto i = static_cast<std::size_t>(std::floor(t / period));
    i = std::min(i, q.size() - 1);
    const double into = t - static_cast<double>(i) * period;
    Eigen::Quaterniond qs = q[i];
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    if (into > cfg.hold_s && i + 1 < q.size()) {  // moving from pose i to pose i + 1
      const Blend b = MinimumJerkBlend(std::min(1.0, (into - cfg.hold_s) / cfg.move_s));
      const double angle = phi[i].norm();
      if (angle > 0.0)
        qs = (q[i] * Eigen::Quaterniond(Eigen::AngleAxisd(b.s * angle, phi[i] / angle)))
                 .normalized();
      w = (b.ds / cfg.move_s) * phi[i];  // the axis is fixed in the body: body rate ṡ·φ
    }
    const Eigen::Quaterniond qi = qs.inverse();
    x.gyr_radps[j] = w;
    x.acc_mps2[j] = -(qi * gravity);  // at rest: the specific force points up
    x.mag_uT[j] = qi * field;
  }
  return s;
}

AngleStats TiltErrorInduced(const TriadErrors& unit_acc,
                            const std::optional<tracker::AccelCalibration>& cal,
                            const std::vector<Eigen::Quaterniond>& q_world_sensor,
                            const Eigen::Vector3d& gravity, bool remove_rotation) {
  const double g = gravity.norm();
  const Eigen::Matrix3d K = unit_acc.Matrix();
  const Eigen::Vector3d b = unit_acc.bias / g, up = -gravity / g;
  Eigen::Matrix3d undo = Eigen::Matrix3d::Identity();
  if (cal && remove_rotation) undo = NearestRotation(cal->C * K).transpose();
  std::vector<double> err;
  for (const Eigen::Quaterniond& q : q_world_sensor) {
    const Eigen::Vector3d u = q.inverse() * up;  // the true specific force, g
    const Eigen::Vector3d m = K * u + b;
    err.push_back(AngleBetween(cal ? Eigen::Vector3d(undo * cal->Correct(m)) : m, u));
  }
  return Stats(err);
}

AngleStats HeadingErrorInduced(const TriadErrors& unit_mag,
                               const std::optional<tracker::AccelCalibration>& cal,
                               double field_norm_uT,
                               const std::vector<Eigen::Quaterniond>& q_world_sensor,
                               const Eigen::Vector3d& gravity, const Eigen::Vector3d& field,
                               bool remove_rotation) {
  const Eigen::Matrix3d K = unit_mag.Matrix() * unit_mag.soft_iron;
  const Eigen::Vector3d offset = unit_mag.hard_iron + unit_mag.bias, down = gravity.normalized();
  Eigen::Matrix3d undo = Eigen::Matrix3d::Identity();
  if (cal && remove_rotation) undo = NearestRotation(cal->C * K).transpose();
  const Eigen::Vector3d h_true = field - field.dot(down) * down;
  std::vector<double> err;
  for (const Eigen::Quaterniond& q : q_world_sensor) {
    const Eigen::Vector3d m = K * (q.inverse() * field) + offset;
    const Eigen::Vector3d d = cal ? Eigen::Vector3d(undo * cal->Correct(m / field_norm_uT)) : m;
    const Eigen::Vector3d w = q * d, h = w - w.dot(down) * down;
    err.push_back(std::atan2(h_true.cross(h).dot(down), h_true.dot(h)));
  }
  return Stats(err);
}

std::vector<tracker::ImuSample> ApplyMagCalibration(const tracker::AccelCalibration& cal,
                                                    std::vector<tracker::ImuSample> samples,
                                                    double field_norm_uT) {
  for (auto& s : samples) s.mag_uT = field_norm_uT * cal.Correct(s.mag_uT / field_norm_uT);
  return samples;
}

void CorrectBenchSample(const BenchCalibrationResult& r, tracker::ImuSample& s) {
  if (r.accel) s.acc_mps2 = r.gravity_mps2 * r.accel->Correct(s.acc_mps2 / r.gravity_mps2);
  if (r.mag) s.mag_uT = r.mag_norm_uT * r.mag->Correct(s.mag_uT / r.mag_norm_uT);
  if (r.mag && r.R_A_M) s.mag_uT = *r.R_A_M * s.mag_uT;
  if (r.gyro_bias_radps) s.gyr_radps -= *r.gyro_bias_radps;
  if (r.gyro_T) s.gyr_radps = *r.gyro_T * s.gyr_radps;
}

std::vector<tracker::ImuSample> ApplyBenchCalibration(const BenchCalibrationResult& r,
                                                      std::vector<tracker::ImuSample> samples) {
  for (auto& s : samples) CorrectBenchSample(r, s);
  return samples;
}

BenchCalibrationResult RunBenchCalibration(const BenchCalibrationConfig& cfg,
                                           const ImuErrors& errors, std::uint64_t unit_seed,
                                           std::uint64_t noise_seed, double rate_hz,
                                           const Eigen::Vector3d& gravity,
                                           const Eigen::Vector3d& field) {
  cfg.Validate();
  const double out_rate = cfg.rate_hz > 0.0 ? cfg.rate_hz : rate_hz;
  if (!(out_rate > 0.0) || !std::isfinite(out_rate))
    throw std::invalid_argument("rate_hz must be > 0");
  if (!(gravity.norm() > 0.0) || !(field.norm() > 0.0) ||
      gravity.normalized().cross(field.normalized()).norm() < 1e-3)
    throw std::invalid_argument("gravity and field must be non-zero and not parallel");
  const double g = gravity.norm();
  // the internal rate: the smallest multiple of the output rate from 1 kHz (the decimator needs a
  // whole ratio)
  const double internal_hz = out_rate * std::max(1.0, std::ceil(1000.0 / out_rate - 1e-9));

  BenchCalibrationResult res;
  res.gravity_mps2 = g;
  const BenchSignal sig = BuildBenchSignal(cfg, internal_hz, gravity, field);
  // the same unit as on the arm (same draw from unit_seed); the arm recording's disturbance
  // windows are not on the bench (they do not take part in the draw)
  ImuErrors bench_errors = errors;
  bench_errors.mag.disturbances.clear();
  const ErrorSensorModel model(bench_errors, unit_seed);
  res.unit = model.unit();
  Rng rng(noise_seed);
  res.samples = model.Measure(sig.ideal, out_rate, rng);

  Json& j = res.metrics;
  j["poses_planned"] = cfg.poses;
  j["hold_s"] = cfg.hold_s;
  j["move_s"] = cfg.move_s;
  j["rate_hz"] = out_rate;
  j["duration_s"] = sig.duration_s;
  j["solver"] = cfg.solver;
  {
    std::vector<Eigen::Vector3d> up_dirs, field_dirs;
    for (const BenchPose& p : sig.poses) {
      up_dirs.push_back(p.q_world_sensor.inverse() * (-gravity.normalized()));
      field_dirs.push_back(p.q_world_sensor.inverse() * field.normalized());
    }
    j["coverage"] = Json{{"up_covering_deg", CoveringRadiusDeg(up_dirs)},
                         {"field_covering_deg", CoveringRadiusDeg(field_dirs)}};
  }

  tracker::StaticDetectorParams det;
  det.window_s = std::min(1.0, 0.2 * cfg.hold_s);
  det.min_interval_s = 0.3 * cfg.hold_s;
  det.acc_noise_mps2 = std::max(0.02, 2.0 * AccelSampleSigma(res.unit.acc, internal_hz, out_rate));
  j["detector"] = Json{{"window_s", det.window_s},
                       {"min_interval_s", det.min_interval_s},
                       {"acc_noise_mps2", det.acc_noise_mps2}};
  const std::vector<tracker::StaticInterval> intervals = tracker::DetectStatic(res.samples, det);
  const PoseMeans means = Means(res.samples, intervals, g);
  const std::vector<Eigen::Quaterniond> eval = EvaluationOrientations(-gravity.normalized());

  if (cfg.accel) {
    Json a;
    a["poses"] = means.acc_g.size();
    const TriadErrors& ua = res.unit.acc;
    const AccelCalibration truth = AccelCalibration::FromK(ua.Matrix(), ua.bias / g);
    a["true"] = Json{{"K", MatrixJson(truth.K)}, {"b_g", VectorJson(truth.b_g)}};
    const CalibrationResult fit = Fit(cfg.solver, means.acc_g, noise_seed + 1);
    a["status"] = tracker::ToString(fit.status);
    a["message"] = fit.message;
    a["iterations"] = fit.iterations;
    if (!means.acc_g.empty()) {
      a["raw"] = MagnitudeJson(tracker::ComputeMagnitudeStats(means.acc_g), 1.0, "mean_g", "std_g");
      a["floor_g"] = tracker::ComputeMagnitudeStats(means.acc_g, truth).std;
    }
    if (IsResult(fit.status)) res.accel = fit.calibration;
    a["applied"] = res.accel.has_value();
    a["tilt_error"]["raw"] = StatsJson(TiltErrorInduced(ua, std::nullopt, eval, gravity, false));
    if (res.accel) {
      const AccelCalibration& c = *res.accel;
      a["corrected"] =
          MagnitudeJson(tracker::ComputeMagnitudeStats(means.acc_g, c), 1.0, "mean_g", "std_g");
      a["K"] = MatrixJson(c.K);
      a["b_g"] = VectorJson(c.b_g);
      a["parameter_error"] =
          Json{{"ctc_frobenius", (c.C.transpose() * c.C - truth.C.transpose() * truth.C).norm()},
               {"bias_g", (c.b_g - truth.b_g).norm()}};
      a["axis_rotation_deg"] = RotationAngleDeg(NearestRotation(c.C * truth.K));
      a["tilt_error"]["corrected"] = StatsJson(TiltErrorInduced(ua, c, eval, gravity, false));
      a["tilt_error"]["fit"] = StatsJson(TiltErrorInduced(ua, c, eval, gravity, true));
    }
    j["accel"] = a;
  }

  if (cfg.mag) {
    Json m;
    m["poses"] = means.mag_uT.size();
    const TriadErrors& um = res.unit.mag;
    double norm = 0.0;
    for (const Eigen::Vector3d& v : means.mag_uT) norm += v.norm();
    res.mag_norm_uT = means.mag_uT.empty() ? field.norm() : norm / means.mag_uT.size();
    m["field_norm_uT"] = res.mag_norm_uT;
    m["true_field_norm_uT"] = field.norm();
    std::vector<Eigen::Vector3d> normalised;
    for (const Eigen::Vector3d& v : means.mag_uT) normalised.push_back(v / res.mag_norm_uT);
    // the unit in the fit's units: m/|B|_used = (|B|/|B|_used)·K·S·B̂ + (h + b)/|B|_used
    const Eigen::Matrix3d K_eff = um.Matrix() * um.soft_iron;
    const Eigen::Vector3d offset = um.hard_iron + um.bias;
    const AccelCalibration truth =
        AccelCalibration::FromK((field.norm() / res.mag_norm_uT) * K_eff, offset / res.mag_norm_uT);
    m["true"] = Json{{"K", MatrixJson(K_eff)}, {"b_uT", VectorJson(offset)}};
    const CalibrationResult fit = Fit(cfg.solver, normalised, noise_seed + 2);
    m["status"] = tracker::ToString(fit.status);
    m["message"] = fit.message;
    m["iterations"] = fit.iterations;
    const double u = res.mag_norm_uT;
    if (!normalised.empty()) {
      m["raw"] = MagnitudeJson(tracker::ComputeMagnitudeStats(normalised), u, "mean_uT", "std_uT");
      m["floor_uT"] = tracker::ComputeMagnitudeStats(normalised, truth).std * u;
    }
    if (IsResult(fit.status)) res.mag = fit.calibration;
    m["applied"] = res.mag.has_value();
    m["heading_error"]["raw"] =
        StatsJson(HeadingErrorInduced(um, std::nullopt, u, eval, gravity, field, false));
    if (res.mag) {
      const AccelCalibration& c = *res.mag;
      m["corrected"] =
          MagnitudeJson(tracker::ComputeMagnitudeStats(normalised, c), u, "mean_uT", "std_uT");
      m["K"] = MatrixJson(c.K);
      m["b_uT"] = VectorJson(u * c.b_g);
      m["parameter_error"] =
          Json{{"ctc_frobenius", (c.C.transpose() * c.C - truth.C.transpose() * truth.C).norm()},
               {"bias_uT", (u * c.b_g - offset).norm()}};
      m["axis_rotation_deg"] = RotationAngleDeg(NearestRotation(c.C * K_eff));
      m["heading_error"]["corrected"] =
          StatsJson(HeadingErrorInduced(um, c, u, eval, gravity, field, false));
      m["heading_error"]["fit"] =
          StatsJson(HeadingErrorInduced(um, c, u, eval, gravity, field, true));
    }
    j["mag"] = m;
  }

  // at rest the gyro reads its offset (plus g-sensitivity·a, which averages out over a sphere of
  // poses, and noise): the sample-weighted mean over the holds
  Eigen::Vector3d gyro_sum = Eigen::Vector3d::Zero();
  long gyro_n = 0;
  for (const tracker::StaticInterval& iv : intervals)
    gyro_sum += iv.samples * iv.gyr_mean_radps, gyro_n += iv.samples;
  const std::optional<Eigen::Vector3d> hold_mean_radps =
      gyro_n > 0 ? std::optional<Eigen::Vector3d>(gyro_sum / static_cast<double>(gyro_n))
                 : std::nullopt;
  if (cfg.gyro) {
    Json w;
    w["poses"] = intervals.size();
    w["true_bias_radps"] = VectorJson(res.unit.gyr.bias);
    if (hold_mean_radps) {
      res.gyro_bias_radps = hold_mean_radps;
      w["bias_radps"] = VectorJson(*res.gyro_bias_radps);
      w["bias_norm_radps"] = res.gyro_bias_radps->norm();
      w["bias_error_radps"] = (*res.gyro_bias_radps - res.unit.gyr.bias).norm();
    }
    w["samples"] = gyro_n;
    w["applied"] = res.gyro_bias_radps.has_value();
    j["gyro"] = w;
  }

  // --- inter-sensor alignment: the magnetometer and the gyro into the accelerometer's frame A,
  // the frame of the accelerometer as corrected (raw without its fit), which the tracker levels
  // with and aligns the mounting by. Its true orientation against the sensor's axes, in the
  // identifiable form: v_A = Q_A·v, Q_A the rotation nearest C_a·K_a.
  std::vector<Eigen::Vector3d> acc_rest;  // the accelerometer at each hold, frame A, g
  for (const Eigen::Vector3d& v : means.acc_g)
    acc_rest.push_back(res.accel ? res.accel->Correct(v) : v);
  const Eigen::Matrix3d Q_A = NearestRotation(
      res.accel ? Eigen::Matrix3d(res.accel->C * res.unit.acc.Matrix()) : res.unit.acc.Matrix());

  if (cfg.mag && cfg.align_mag) {
    Json a;
    if (!res.mag) {
      a["status"] = tracker::ToString(CalibStatus::kIllConditioned);
      a["message"] = "no magnetometer calibration to align (its fit failed)";
    } else {
      std::vector<Eigen::Vector3d> mag_rest;  // the corrected field at each hold, normalised
      for (const Eigen::Vector3d& v : means.mag_uT)
        mag_rest.push_back(res.mag->Correct(v / res.mag_norm_uT));
      const tracker::MagAccelAlignmentResult fit =
          tracker::FitMagToAccelRotation(acc_rest, mag_rest);
      const TriadErrors& um = res.unit.mag;
      // the truth: the corrected field lies along Q_M·B (Q_M nearest C_m·K·S), so
      // R_A_M = Q_A·Q_Mᵀ takes it into frame A
      const Eigen::Matrix3d Q_M = NearestRotation(res.mag->C * um.Matrix() * um.soft_iron);
      const Eigen::Matrix3d R_true = Q_A * Q_M.transpose();
      a["status"] = tracker::ToString(fit.status);
      a["message"] = fit.message;
      a["iterations"] = fit.iterations;
      a["poses"] = fit.poses;
      a["true_R"] = MatrixJson(R_true);
      a["true_mag_to_accel_deg"] = RotationAngleDeg(R_true);
      a["true_cos_angle"] = (-gravity.normalized()).dot(field.normalized());
      a["initial_rms_residual"] = fit.initial_rms_residual;
      const tracker::Observability& o = fit.observability;
      a["observability"] = Json{{"ratio", o.ratio},
                                {"eigenvalues", VectorJson(o.eigenvalues)},
                                {"weakest_axis", VectorJson(o.weakest_axis)},
                                {"weakest_sigma_deg", o.weakest_sigma_rad * kDeg},
                                {"strongest_sigma_deg", o.strongest_sigma_rad * kDeg}};
      a["heading_error_vs_accel"]["before"] = StatsJson(HeadingErrorInAccelFrame(
          um, *res.mag, res.mag_norm_uT, Eigen::Matrix3d::Identity(), Q_A, eval, gravity, field));
      if (IsResult(fit.status)) {
        res.R_A_M = fit.R_A_M;
        a["R"] = MatrixJson(fit.R_A_M);
        a["mag_to_accel_deg"] = RotationAngleDeg(fit.R_A_M);
        a["error_deg"] = RotationAngleDeg(fit.R_A_M * R_true.transpose());
        a["cos_angle"] = fit.cos_angle;
        a["rms_residual"] = fit.rms_residual;
        a["heading_error_vs_accel"]["after"] = StatsJson(HeadingErrorInAccelFrame(
            um, *res.mag, res.mag_norm_uT, fit.R_A_M, Q_A, eval, gravity, field));
      }
    }
    a["applied"] = res.R_A_M.has_value();
    j["mag_alignment"] = a;
  }

  if (cfg.gyro_misalignment) {
    Json a;
    // the truth: ω_m = K_g·ω + b, and frame A is Q_A·(sensor), so T = Q_A·K_g⁻¹
    const Eigen::Matrix3d T_true = Q_A * res.unit.gyr.Matrix().inverse();
    a["true_T"] = MatrixJson(T_true);
    a["before"] = GyroErrorJson(T_true.inverse());  // the raw gyro: ω_m − b = T_true⁻¹·ω_A
    if (!hold_mean_radps) {
      a["status"] = tracker::ToString(CalibStatus::kIllConditioned);
      a["message"] = "no static holds detected";
    } else {
      tracker::GyroAlignmentParams gp;
      // a clipped rate integrates wrong: a sample within one LSB of the range drops its move
      const TriadErrors& ug = res.unit.gyr;
      if (ug.range > 0.0) gp.saturation_radps = std::max(0.5 * ug.range, ug.range - ug.resolution);
      const tracker::GyroAlignmentResult fit = tracker::FitGyroToAccel(
          tracker::MovesBetweenIntervals(res.samples, intervals, acc_rest), *hold_mean_radps, gp);
      a["status"] = tracker::ToString(fit.status);
      a["message"] = fit.message;
      a["iterations"] = fit.iterations;
      a["evaluations"] = fit.evaluations;
      a["moves_used"] = fit.moves_used;
      a["moves_saturated"] = fit.moves_saturated;
      a["rcond"] = fit.rcond;
      a["initial_rms_residual_rad"] = fit.initial_rms_residual_rad;
      if (IsResult(fit.status)) {
        res.gyro_T = fit.T;
        a["T"] = MatrixJson(fit.T);
        a["rms_residual_rad"] = fit.rms_residual_rad;
        a["T_error_frobenius"] = (fit.T - T_true).norm();
        a["T_sigma_frobenius"] = fit.T_sigma.norm();
        a["after"] = GyroErrorJson(fit.T * T_true.inverse());
      }
    }
    a["applied"] = res.gyro_T.has_value();
    j["gyro_alignment"] = a;
  }
  return res;
}

const std::vector<std::string>& BenchCalibrationMetricPaths() {
  static const std::vector<std::string> paths = [] {
    std::vector<std::string> out;
    for (const char* who : {"upper", "fore"}) {
      const std::string p = std::string("bench_calibration.") + who + ".";
      for (const char* k :
           {"duration_s", "coverage.up_covering_deg", "coverage.field_covering_deg"})
        out.push_back(p + k);
      for (const char* k : {"poses", "iterations", "raw.mean_g", "raw.std_g", "corrected.mean_g",
                            "corrected.std_g", "floor_g", "parameter_error.ctc_frobenius",
                            "parameter_error.bias_g", "axis_rotation_deg"})
        out.push_back(p + "accel." + k);
      for (const char* k :
           {"poses", "iterations", "field_norm_uT", "raw.mean_uT", "raw.std_uT",
            "corrected.mean_uT", "corrected.std_uT", "floor_uT", "parameter_error.ctc_frobenius",
            "parameter_error.bias_uT", "axis_rotation_deg"})
        out.push_back(p + "mag." + k);
      for (const char* k : {"poses", "bias_norm_radps", "bias_error_radps"})
        out.push_back(p + "gyro." + k);
      for (const char* k :
           {"poses", "iterations", "true_mag_to_accel_deg", "mag_to_accel_deg", "error_deg",
            "cos_angle", "rms_residual", "initial_rms_residual", "observability.ratio",
            "observability.weakest_sigma_deg", "observability.strongest_sigma_deg"})
        out.push_back(p + "mag_alignment." + k);
      for (const char* k :
           {"moves_used", "moves_saturated", "iterations", "rcond", "rms_residual_rad",
            "initial_rms_residual_rad", "T_error_frobenius", "T_sigma_frobenius"})
        out.push_back(p + "gyro_alignment." + k);
      for (const char* s : {"before", "after"}) {
        for (const char* k : {"max_deg", "rms_deg"})
          out.push_back(p + "mag_alignment.heading_error_vs_accel." + s + "." + k);
        for (const char* k : {"frobenius", "rotation_deg", "scale_max"})
          out.push_back(p + "gyro_alignment." + s + "." + k);
      }
      for (const char* s : {"raw", "corrected", "fit"})
        for (const char* k : {"max_deg", "rms_deg"}) {
          out.push_back(p + "accel.tilt_error." + s + "." + k);
          out.push_back(p + "mag.heading_error." + s + "." + k);
        }
    }
    return out;
  }();
  return paths;
}

}  // namespace armsim::sim
