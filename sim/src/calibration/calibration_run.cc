#include "sim/calibration/calibration_run.h"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

#include "calibration_json.h"
#include "sim/calibration/calibration_file.h"
#include "sim/calibration/gyro_calibration.h"
#include "sim/calibration/mag_calibration.h"
#include "sim/io/errors.h"
#include "sim/io/file_names.h"
#include "sim/io/imu_csv.h"
#include "sim/io/one_line.h"
#include "sim/io/recording_checks.h"
#include "tracker/calib_solvers.h"
#include "tracker/param_error.h"

namespace armsim::sim {

void CalibrationConfig::Validate() const {
  const tracker::ParamCheck check("CalibrationConfig");
  check.Require(solver == "lm" || solver == "acor" || solver == "aco_paper", "solver",
                "unknown solver " + Quoted(solver) + " (known: lm, acor, aco_paper)");
  check.Require(solver != "lm" || !objective || *objective == tracker::CalibObjective::kSquared,
                "objective",
                std::string("solver lm minimises squared only (got '") +
                    (objective ? tracker::ToString(*objective) : "") + "')");
  check.Require(folds >= 2 && folds <= 50, "folds", "must be in [2, 50]", folds);
  check.Require(bootstrap >= 0 && bootstrap <= 10000, "bootstrap", "must be in [0, 10000]",
                bootstrap);
  check.Require(noise_from_rest_s >= 0.0 && noise_from_rest_s <= 60.0, "noise_from_rest_s",
                "must be in [0, 60] s", noise_from_rest_s);
  check.Nested("detector", detector);
}
namespace {

using tracker::CalibObjective;
using tracker::CalibParameterisation;
using tracker::CalibrationResult;
using tracker::CalibStatus;

constexpr double kGravity = kStandardGravity_mps2;  // the model's |g| (models/arm.xml)
// the initial rest: enough samples for a variance (σ within ≈ ±25 % at 10), and a bound on how
// much livelier than the recording's quietest tenth it may be. Noise-only windows differ by less
// than 3× between that tenth and their 99.9th percentile (χ² with ≥ 27 degrees of freedom), and
// a pose's quantisation adds at most q²/4 per axis; a recording that starts moving is 100× and
// more above.
constexpr std::size_t kMinRestSamples = 10;
constexpr double kMaxRestRatio = 4.0;

/// A pose in which an accelerometer axis reads the recording's extreme on that axis for at least
/// half of its samples while another axis of the same pose varies is clipped: noise at rest
/// spreads every axis's readings over several values, a part at full scale holds one on the
/// clipped axis, and the extreme is where a clipped axis sits (motion between the poses reaches
/// it too). A pose in which no axis varies (a noise-free recording, a part quiet enough to sit on
/// one code) cannot tell and is not refused. A clipped pose's average would enter the fit as a
/// wrong magnitude, so the recording is refused (InputError naming the pose, axis and value).
void CheckPosesNotSaturated(const std::string& path, const std::vector<tracker::ImuSample>& samples,
                            const std::vector<tracker::StaticInterval>& intervals) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const auto& s : samples) {
    if (!s.acc_mps2.allFinite()) continue;
    lo = lo.cwiseMin(s.acc_mps2);
    hi = hi.cwiseMax(s.acc_mps2);
  }
  std::size_t i = 0;
  for (std::size_t k = 0; k < intervals.size(); ++k) {
    const auto& iv = intervals[k];
    while (i < samples.size() && samples[i].t_s < iv.t_begin_s) ++i;
    std::size_t n = 0;
    std::array<std::size_t, 3> at_lo{}, at_hi{};
    Eigen::Vector3d pose_lo = Eigen::Vector3d::Constant(INFINITY), pose_hi = -pose_lo;
    for (std::size_t m = i; m < samples.size() && samples[m].t_s <= iv.t_end_s; ++m, ++n) {
      const Eigen::Vector3d& acc = samples[m].acc_mps2;
      for (int a = 0; a < 3; ++a) {
        at_lo[a] += acc[a] == lo[a];
        at_hi[a] += acc[a] == hi[a];
      }
      if (acc.allFinite()) pose_lo = pose_lo.cwiseMin(acc), pose_hi = pose_hi.cwiseMax(acc);
    }
    const Eigen::Vector3d spread = pose_hi - pose_lo;
    for (int a = 0; a < 3; ++a) {
      if (!(spread[(a + 1) % 3] > 0.0 || spread[(a + 2) % 3] > 0.0)) continue;  // cannot tell
      for (const auto& [count, value] : {std::pair{at_lo[a], lo[a]}, std::pair{at_hi[a], hi[a]}}) {
        if (n >= 2 && 2 * count >= n) {
          throw InputError(path + ": static pose " + std::to_string(k + 1) + " (t " +
                           FormatNumber(iv.t_begin_s, "%.3f") + "-" +
                           FormatNumber(iv.t_end_s, "%.3f") + " s): acc_" + "xyz"[a] +
                           " holds the recording's extreme " + FormatNumber(value, "%.6g") +
                           " m/s² on " + std::to_string(count) + " of " + std::to_string(n) +
                           " samples: the part is saturated there; record with a wider range "
                           "or leave that orientation out");
        }
      }
    }
  }
}

CalibObjective EffectiveObjective(const CalibrationConfig& c) {
  if (c.objective) return *c.objective;
  return c.solver == "aco_paper" ? CalibObjective::kAbs : CalibObjective::kSquared;
}
CalibParameterisation EffectiveParameterisation(const CalibrationConfig& c) {
  if (c.parameterisation) return *c.parameterisation;
  return c.solver == "aco_paper" ? CalibParameterisation::kFull12 : CalibParameterisation::kUpper9;
}

CalibrationResult Fit(const CalibrationConfig& c, const std::vector<Eigen::Vector3d>& poses,
                      std::uint64_t seed) {
  if (c.solver == "lm") {
    tracker::LmParams p;
    p.parameterisation = EffectiveParameterisation(c);
    return tracker::FitLm(poses, p, seed);
  }
  if (c.solver == "acor") {
    tracker::AcorParams p;
    p.parameterisation = EffectiveParameterisation(c);
    p.objective = EffectiveObjective(c);
    return tracker::FitAcor(poses, p, seed);
  }
  tracker::AcoPaperParams p;
  p.parameterisation = EffectiveParameterisation(c);
  p.objective = EffectiveObjective(c);
  return tracker::FitAcoPaper(poses, p, seed);
}

Json StatsJson(const tracker::MagnitudeStats& s) {
  return Json{{"mean_g", s.mean}, {"std_g", s.std}};
}

using calibration_json::IsResult;
using calibration_json::MatrixJson;
using calibration_json::VectorJson;

// The parameters' spread over fits to resampled pose sets (Efron's bootstrap: the poses drawn
// with replacement, as many as there are): σ of each entry of the upper-triangular correction Ĉ
// and of b. A resample whose fit fails is counted and left out.
Json BootstrapJson(const CalibrationConfig& cfg, const std::vector<Eigen::Vector3d>& poses,
                   std::uint64_t seed, const tracker::AccelCalibration& fitted) {
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::uniform_int_distribution<std::size_t> pick(0, poses.size() - 1);
  Eigen::Matrix3d c_sum = Eigen::Matrix3d::Zero(), c_sq = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b_sum = Eigen::Vector3d::Zero(), b_sq = Eigen::Vector3d::Zero();
  int ok = 0, failed = 0;
  std::vector<Eigen::Vector3d> sample(poses.size());
  for (int r = 0; r < cfg.bootstrap; ++r) {
    for (auto& p : sample) p = poses[pick(rng)];
    const CalibrationResult res = Fit(cfg, sample, seed + 101 + static_cast<std::uint64_t>(r));
    if (!IsResult(res.status)) {
      ++failed;
      continue;
    }
    const Eigen::Matrix3d c = tracker::UpperTriangularCorrection(res.calibration.C);
    c_sum += c;
    c_sq += c.cwiseProduct(c);
    b_sum += res.calibration.b_g;
    b_sq += res.calibration.b_g.cwiseProduct(res.calibration.b_g);
    ++ok;
  }
  Json u{{"method", "bootstrap over the poses (drawn with replacement, refitted)"},
         {"resamples", cfg.bootstrap},
         {"failed", failed}};
  if (ok >= 2) {
    const double n = ok;
    const auto sd = [n](double sum, double sq) {
      return std::sqrt(std::max(0.0, (sq - sum * sum / n) / (n - 1.0)));
    };
    Eigen::Matrix3d c_sd;
    Eigen::Vector3d b_sd;
    for (int i = 0; i < 3; ++i) {
      b_sd[i] = sd(b_sum[i], b_sq[i]);
      for (int k = 0; k < 3; ++k) c_sd(i, k) = sd(c_sum(i, k), c_sq(i, k));
    }
    u["C_upper"] = MatrixJson(tracker::UpperTriangularCorrection(fitted.C));
    u["C_upper_sd"] = MatrixJson(c_sd);
    u["b_g_sd"] = VectorJson(b_sd);
  }
  return u;
}

}  // namespace

Json RunCalibration(const CalibrationConfig& cfg, const std::vector<tracker::ImuSample>& measured,
                    const TriadErrors& true_acc, std::uint64_t seed,
                    std::optional<tracker::AccelCalibration>* fitted) {
  if (fitted != nullptr) fitted->reset();
  Json j;
  j["solver"] = cfg.solver;
  j["objective"] = tracker::ToString(EffectiveObjective(cfg));
  j["parameterisation"] = tracker::ToString(EffectiveParameterisation(cfg));
  j["imu"] = cfg.imu;
  j["folds"] = cfg.folds;

  const std::vector<tracker::StaticInterval> intervals =
      tracker::DetectStatic(measured, cfg.detector);
  const std::vector<Eigen::Vector3d> poses = tracker::PoseAveragesG(intervals, kGravity);
  j["poses"] = poses.size();
  Json listed = Json::array();
  for (const tracker::StaticInterval& iv : intervals) {
    listed.push_back(Json{{"t_begin_s", iv.t_begin_s},
                          {"t_end_s", iv.t_end_s},
                          {"samples", iv.samples},
                          {"acc_mean_g", VectorJson(iv.acc_mean_mps2 / kGravity)}});
  }
  j["intervals"] = listed;

  const auto t0 = std::chrono::steady_clock::now();
  const CalibrationResult res = Fit(cfg, poses, seed);
  j["time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j["status"] = tracker::ToString(res.status);
  j["message"] = res.message;
  j["iterations"] = res.iterations;
  j["evaluations"] = res.evaluations;

  // the true instance: a_m = K a + b, bias in g
  const tracker::AccelCalibration truth =
      tracker::AccelCalibration::FromK(true_acc.Matrix(), true_acc.bias / kGravity);
  j["true"] = Json{{"K", MatrixJson(truth.K)}, {"b_g", VectorJson(truth.b_g)}};
  if (poses.empty()) return j;

  const Eigen::Matrix3Xd packed = tracker::PackPoses(poses);
  j["raw"] = StatsJson(tracker::ComputeMagnitudeStats(poses));
  // every pose is held out once, so the floor is over all poses
  j["floor_g"] = tracker::ComputeMagnitudeStats(poses, truth).std;

  if (IsResult(res.status)) {
    const tracker::AccelCalibration& cal = res.calibration;
    if (fitted != nullptr) *fitted = cal;
    j["objective_value"] = res.objective;
    j["corrected"] = StatsJson(tracker::ComputeMagnitudeStats(poses, cal));
    j["K"] = MatrixJson(cal.K);
    j["b_g"] = VectorJson(cal.b_g);
    j["parameter_error"] =
        Json{{"ctc_frobenius", (cal.C.transpose() * cal.C - truth.C.transpose() * truth.C).norm()},
             {"bias_g", (cal.b_g - truth.b_g).norm()}};
    if (cfg.bootstrap > 0) j["uncertainty"] = BootstrapJson(cfg, poses, seed, cal);
  }

  // k-fold: pose i belongs to fold i mod k (the poses are in recording order, which walks the
  // sphere, so interleaving spreads every fold over it)
  if (static_cast<int>(poses.size()) >= cfg.folds) {
    std::vector<double> held;
    int failed = 0;
    for (int f = 0; f < cfg.folds; ++f) {
      std::vector<Eigen::Vector3d> train, test;
      for (std::size_t i = 0; i < poses.size(); ++i)
        (static_cast<int>(i % cfg.folds) == f ? test : train).push_back(poses[i]);
      const CalibrationResult r = Fit(cfg, train, seed + 1 + static_cast<std::uint64_t>(f));
      if (!IsResult(r.status)) {
        ++failed;
        continue;
      }
      for (const auto& p : test) held.push_back(r.calibration.Correct(p).norm());
    }
    Json h{{"failed_folds", failed}};
    if (failed == 0) {
      const tracker::MagnitudeStats s = tracker::ComputeMagnitudeStats(
          Eigen::Map<const Eigen::VectorXd>(held.data(), static_cast<Eigen::Index>(held.size())));
      h["mean_g"] = s.mean;
      h["std_g"] = s.std;
    }
    j["heldout"] = h;
  }
  return j;
}

std::vector<tracker::ImuSample> ApplyAccelCalibration(const tracker::AccelCalibration& cal,
                                                      std::vector<tracker::ImuSample> samples,
                                                      double gravity_mps2) {
  for (auto& s : samples) CorrectAccelSample(cal, s, gravity_mps2);
  return samples;
}

void CorrectAccelSample(const tracker::AccelCalibration& cal, tracker::ImuSample& s,
                        double gravity_mps2) {
  s.acc_mps2 = gravity_mps2 * cal.Correct(s.acc_mps2 / gravity_mps2);
}

const std::vector<std::string>& CalibrationMetricPaths() {
  static const std::vector<std::string> paths = {"calibration.poses",
                                                 "calibration.iterations",
                                                 "calibration.evaluations",
                                                 "calibration.time_s",
                                                 "calibration.folds",
                                                 "calibration.objective_value",
                                                 "calibration.raw.mean_g",
                                                 "calibration.raw.std_g",
                                                 "calibration.corrected.mean_g",
                                                 "calibration.corrected.std_g",
                                                 "calibration.heldout.mean_g",
                                                 "calibration.heldout.std_g",
                                                 "calibration.heldout.failed_folds",
                                                 "calibration.floor_g",
                                                 "calibration.parameter_error.ctc_frobenius",
                                                 "calibration.parameter_error.bias_g"};
  return paths;
}

Json CalibrateRecording(const std::string& csv_path, const CalibrationConfig& cfg,
                        std::uint64_t seed, const RecordingFormat& format) {
  std::vector<tracker::ImuSample> samples;
  std::vector<std::string> warnings;
  try {
    ImuCsvOptions opt;
    opt.require_mag = false;
    opt.format = format;
    ImuCsvReport report;
    samples = ReadImuCsv(csv_path, opt, &report);
    CheckImuUnits(csv_path, samples, report);  // a recording in g or deg/s is refused
    // gaps in time: said, not fatal (a user's recording may pause between poses)
    const TimeSteps steps = StepsOf(samples, report.lines);
    CheckPlausibleStep(csv_path, steps.median_s, format.time_unit_s);
    if (steps.gaps.count > 0)
      warnings.push_back(GapWarning(csv_path, steps.gaps, steps.median_s,
                                    "samples are missing there, and a static pose that spans a "
                                    "gap may join two orientations; check the recording"));
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  CalibrationConfig used = cfg;
  Json rest_json;
  if (cfg.noise_from_rest_s > 0.0) {
    const tracker::InitialRest rest = tracker::MeasureInitialRest(
        samples, cfg.noise_from_rest_s, cfg.detector.window_s, kMinRestSamples);
    const std::string first = "its first " + FormatNumber(rest.duration_s, "%.3g") + " s";
    if (rest.samples < kMinRestSamples) {
      throw InputError(csv_path + ": " + std::to_string(rest.samples) +
                       " finite samples: too few to measure the accelerometer's noise at rest "
                       "(need " +
                       std::to_string(kMinRestSamples) + "); give --acc-noise");
    }
    if (!(rest.quiet_ratio <= kMaxRestRatio)) {
      throw InputError(csv_path +
                       ": the recording does not start at rest: the moving variance of " + first +
                       " is " + FormatNumber(rest.quiet_ratio, "%.3g") +
                       " times that of its quietest tenth; the detector takes the noise from an "
                       "initial rest (hold the sensor still at the start), or give --acc-noise");
    }
    used.detector.acc_noise_mps2 = rest.DetectorSigma();
    rest_json = Json{{"seconds", rest.duration_s},
                     {"samples", rest.samples},
                     {"sigma_mps2", rest.sigma_mps2},
                     {"quantum_mps2", rest.quantum_mps2},
                     {"quiet_ratio", rest.quiet_ratio}};
  }
  // a user's recording has no known truth: the harness's floor and parameter error do not apply
  const std::vector<tracker::StaticInterval> intervals =
      tracker::DetectStatic(samples, used.detector);
  CheckPosesNotSaturated(csv_path, samples, intervals);
  const bool has_mag =  // a recording without mag columns reads (0, 0, 0): no field
      std::any_of(samples.begin(), samples.end(), [](const tracker::ImuSample& s) {
        return s.mag_uT.allFinite() && s.mag_uT.squaredNorm() > 0.0;
      });
  if (cfg.mag_required && !has_mag)
    throw InputError(csv_path +
                     ": no magnetometer samples (columns mag_*), but the magnetometer "
                     "was asked for (--sensor mag)");
  std::optional<tracker::AccelCalibration> fitted;
  Json j = RunCalibration(used, samples, TriadErrors{}, seed, &fitted);
  if (cfg.gyro && fitted)
    j["gyro"] = RunGyroCalibration(samples, intervals, *fitted, cfg.folds, cfg.gyro_move_bias);
  if (cfg.mag && has_mag && fitted)
    j["mag"] = RunMagCalibration(samples, intervals, *fitted, cfg.folds);
  j["detector"] = Json{{"window_s", used.detector.window_s},
                       {"acc_noise_mps2", used.detector.acc_noise_mps2},
                       {"acc_noise_from", cfg.noise_from_rest_s > 0.0 ? "initial rest" : "given"},
                       {"threshold_factor", used.detector.threshold_factor},
                       {"min_interval_s", used.detector.min_interval_s}};
  if (!rest_json.is_null()) j["detector"]["initial_rest"] = rest_json;
  for (const char* k : {"true", "floor_g", "parameter_error"}) j.erase(k);
  j["input"] = csv_path;
  j["samples"] = samples.size();
  j["warnings"] = warnings;
  AddCalibrationFileHeader(j);
  return j;
}

}  // namespace armsim::sim
