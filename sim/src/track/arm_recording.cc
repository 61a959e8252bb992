#include "sim/track/arm_recording.h"

#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "sim/calibration/calibration_file.h"
#include "sim/calibration/calibration_run.h"
#include "sim/io/atomic_file.h"
#include "sim/io/csv_format.h"
#include "sim/io/errors.h"
#include "sim/io/recording_checks.h"
#include "tracker/rotation.h"
#include "tracker/sample_health.h"

namespace armsim::sim {
namespace {

constexpr double kGravity_mps2 = kStandardGravity_mps2;  // calibrations are in g

}  // namespace

const char* const kArmCsvHeader =
    "t_s,elbow_x_m,elbow_y_m,elbow_z_m,wrist_x_m,wrist_y_m,wrist_z_m,flexion_deg,carrying_deg,"
    "pronation_deg,q_world_upper_w,q_world_upper_x,q_world_upper_y,q_world_upper_z,"
    "q_world_fore_w,q_world_fore_x,q_world_fore_y,q_world_fore_z\n";

const std::vector<std::string>& ArmColumns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c;
    const std::string h = kArmCsvHeader;
    for (std::size_t b = 0, e; b < h.size(); b = e + 1) {
      e = h.find_first_of(",\n", b);
      c.push_back(h.substr(b, e - b));
    }
    return c;
  }();
  return columns;
}

void AppendArmValues(const tracker::ArmEstimate& e, std::vector<double>& out) {
  out.push_back(e.t_s);
  for (const Eigen::Vector3d* v : {&e.pose.elbow_m, &e.pose.wrist_m})
    out.insert(out.end(), v->data(), v->data() + 3);
  for (double a : {e.angles.flexion_rad, e.angles.carrying_rad, e.angles.pronation_rad})
    out.push_back(a * tracker::kDegPerRad);
  for (const Eigen::Quaterniond* q : {&e.q_world_upper, &e.q_world_fore}) {
    const double sign = q->w() < 0.0 ? -1.0 : 1.0;  // w ≥ 0, as the CSV writes it
    for (double c : {q->w(), q->x(), q->y(), q->z()}) out.push_back(sign * c);
  }
}

ImuRecording LoadImuRecording(const std::string& path, const std::string& calibration_path,
                              const RecordingFormat& format) {
  ImuRecording r;
  r.path = path;
  try {
    r.samples = ReadImuCsv(path, TrackedRecordingCsvOptions(format), &r.report);
    CheckImuUnits(path, r.samples, r.report);
  } catch (const std::runtime_error& e) {  // the reader's and ImuUnitsError's one line
    throw InputError(e.what());
  }
  const std::size_t n = r.samples.size();
  CheckSomeFinite(path, r.report, n);
  if (std::string w = NonFiniteWarning(path, r.report); !w.empty()) r.warnings.push_back(w);
  const TimeSteps steps = StepsOf(r.samples, r.report.lines);
  CheckPlausibleStep(path, steps.median_s, format.time_unit_s);
  if (std::string w = GapWarning(path, steps.gaps, steps.median_s); !w.empty())
    r.warnings.push_back(w);
  tracker::SampleHealth health;
  FaultStats faults;
  for (std::size_t i = 0; i < n; ++i) faults.Add(health.Check(r.samples[i]), r.report.lines[i]);
  for (std::string& w : FaultWarnings(path, faults)) r.warnings.push_back(std::move(w));
  if (!calibration_path.empty()) {
    CalibrationFile cal;
    try {
      cal = LoadCalibrationFile(calibration_path);
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
    for (tracker::ImuSample& s : r.samples) cal.Correct(s, kGravity_mps2);
  }
  return r;
}

std::string TrackArmRecording(const ImuRecording& upper, const ImuRecording& fore,
                              const tracker::ArmTrackerParams& params, const std::string& out_dir) {
  std::vector<tracker::ArmEstimate> est;
  try {
    est = tracker::TrackArm(upper.samples, fore.samples, params);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("tracking the arm: ") + e.what());
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw OutputError(out_dir + ": cannot create output folder: " + ec.message());
  const std::string path = (std::filesystem::path(out_dir) / "arm.csv").string();
  AtomicFileWriter out(path);
  out.Write(kArmCsvHeader);
  constexpr std::size_t kMaxRow = 18 * (kMaxCsvField + 1);
  for (const auto& e : est) {
    char* p = out.Reserve(kMaxRow);
    p = WriteShortest(p, e.t_s);
    for (const Eigen::Vector3d* v : {&e.pose.elbow_m, &e.pose.wrist_m})
      for (int k = 0; k < 3; ++k) *p++ = ',', p = WriteFixed(p, (*v)[k], 6);
    for (double a : {e.angles.flexion_rad, e.angles.carrying_rad, e.angles.pronation_rad})
      *p++ = ',', p = WriteFixed(p, a * tracker::kDegPerRad, 4);
    p = WriteQuatWxyz(p, e.q_world_upper);
    p = WriteQuatWxyz(p, e.q_world_fore);
    *p++ = '\n';
    out.Advance(p);
  }
  out.Commit();
  return path;
}

}  // namespace armsim::sim
