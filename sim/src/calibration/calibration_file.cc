#include "sim/calibration/calibration_file.h"

#include <Eigen/LU>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "sim/calibration/calibration_run.h"
#include "sim/io/file_names.h"

namespace armsim::sim {
namespace {

Eigen::Matrix3d ReadMatrix(const Json& j, const char* key) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) m(i, k) = j.at(key).at(i).at(k).get<double>();
  if (!m.allFinite() || std::abs(m.determinant()) < 1e-6)
    throw std::invalid_argument(std::string(key) + " must be finite and invertible");
  return m;
}

Eigen::Vector3d ReadVector(const Json& j, const char* key) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = j.at(key).at(i).get<double>();
  if (!v.allFinite()) throw std::invalid_argument(std::string(key) + " must be finite");
  return v;
}

// a block is applied when its fit gave a result; one that failed is kept in the file (it says
// why) and skipped
bool Fitted(const Json& block) {
  const std::string s = block.value("status", std::string());
  return s == "converged" || s == "iteration_cap" || s == "stalled";
}

}  // namespace

void CalibrationFile::Correct(tracker::ImuSample& s, double gravity_mps2) const {
  CorrectAccelSample(accel, s, gravity_mps2);
  if (gyro) s.gyr_radps = gyro->T * (s.gyr_radps - gyro->bias_radps);
  // a recording without a magnetometer reads (0, 0, 0): no field, and nothing to correct
  if (mag && s.mag_uT.squaredNorm() > 0.0)
    s.mag_uT = mag->norm * (mag->R_A_M * mag->fit.Correct(s.mag_uT / mag->norm));
}

std::string CalibrationFile::Describe() const {
  if (gyro && mag) return "accelerometer, gyroscope and magnetometer";
  if (gyro) return "accelerometer and gyroscope";
  if (mag) return "accelerometer and magnetometer";
  return "accelerometer";
}

CalibrationFile LoadCalibrationFile(const std::string& path) {
  if (const std::string why = NotARegularFile(path); !why.empty() && why.rfind("not found", 0) != 0)
    throw std::runtime_error(path + ": " + why + " (expected a calibration JSON file)");
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  try {
    const Json j = Json::parse(in);
    if (!j.is_object()) throw std::invalid_argument("not a JSON object");
    CalibrationFile f;
    if (j.contains("version")) {
      if (j.value("format", std::string()) != kCalibrationFormat)
        throw std::invalid_argument(std::string("format must be \"") + kCalibrationFormat + "\"");
      f.version = j.at("version").get<int>();
      if (f.version < 1 || f.version > kCalibrationVersion)
        throw std::invalid_argument("version " + std::to_string(f.version) +
                                    " is not one this build reads (1 to " +
                                    std::to_string(kCalibrationVersion) + ")");
    }
    if (!j.contains("K") && j.contains("status"))
      throw std::invalid_argument(
          "its fit ended " +
          (j["status"].is_string() ? j["status"].get<std::string>() : j["status"].dump()) +
          " and gave no K, b_g");
    f.accel = tracker::AccelCalibration::FromK(ReadMatrix(j, "K"), ReadVector(j, "b_g"));
    if (j.contains("gyro") && Fitted(j["gyro"])) {
      GyroCorrection g;
      g.bias_radps = ReadVector(j["gyro"], "bias_radps");
      g.T = ReadMatrix(j["gyro"], "T");
      f.gyro = g;
    }
    if (j.contains("mag") && Fitted(j["mag"])) {
      const Json& m = j["mag"];
      MagCorrection c;
      c.fit = tracker::AccelCalibration::FromK(ReadMatrix(m, "K"), ReadVector(m, "b"));
      c.norm = m.at("norm").get<double>();
      if (!(c.norm > 0.0) || !std::isfinite(c.norm))
        throw std::invalid_argument("mag.norm must be > 0");
      if (m.contains("alignment") && Fitted(m["alignment"]))
        c.R_A_M = ReadMatrix(m["alignment"], "R_A_M");
      f.mag = c;
    }
    return f;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not a calibration (need K [3][3] and b_g [3]): " + e.what());
  }
}

void AddCalibrationFileHeader(Json& j) {
  j["format"] = kCalibrationFormat;
  j["version"] = kCalibrationVersion;
  j["units"] = Json{{"accelerometer", "g (K, b_g); the samples in m/s²"},
                    {"gyroscope", "rad/s"},
                    {"magnetometer", "the recording's own unit, normalised by mag.norm"}};
  j["model"] = Json{
      {"accelerometer",
       "a_m = K·a + b (the paper's eq. 3), a in g; correction a = C·(a_m − b), C = K⁻¹"},
      {"gyroscope",
       "ω = T·(ω_m − b): T scale, cross-axis coupling and rotation into the corrected "
       "accelerometer's frame"},
      {"magnetometer",
       "m = |B|·R_A_M·C·(m_m/|B| − b): C, b the ellipsoid fit of the normalised field (hard and "
       "soft iron), R_A_M the rotation into the accelerometer's frame"}};
}

}  // namespace armsim::sim
