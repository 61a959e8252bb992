#include "sim/run/export.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string_view>
#include <system_error>

#include "run/run_folder_csv.h"
#include "sim/io/csv_format.h"
#include "sim/io/errors.h"
#include "sim/io/output_folder.h"
#include "sim/model/arm_model.h"

namespace armsim::sim {
namespace fs = std::filesystem;
using run_folder::Header;
using run_folder::Lines;
using run_folder::Number;
using run_folder::Split;

namespace {

constexpr std::size_t kBlock = 1 << 16;  // bytes staged before a write

// OpenSense names an IMU after the model body it is on; the arm is a right arm
constexpr const char* kImuNames[2] = {"humerus_r_imu", "radius_r_imu"};

void Append(std::string& s, double v) {
  char buf[kMaxCsvField + 1];
  s.append(buf, std::isfinite(v) ? WriteShortest(buf, v) : WriteText(buf, "null"));
}

Header ReadHeader(Lines& lines, const std::string& path) {
  std::string_view line;
  if (!lines.Next(line)) throw InputError(path + ": empty (a run folder's CSV has a header)");
  return Header(line);
}

// Each row of a CSV as numbers, checked against the header's width.
template <class F>
std::size_t ForEachRow(Lines& lines, const Header& h, const std::string& path, F&& f) {
  std::string_view line;
  std::vector<double> v(h.names.size());
  std::size_t rows = 0;
  while (lines.Next(line)) {
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(lines.number());
    const auto cells = Split(line);
    if (cells.size() != h.names.size())
      throw InputError(where + ": has " + std::to_string(cells.size()) +
                       " fields, the header has " + std::to_string(h.names.size()));
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const std::string_view c = cells[k];
      v[k] = c == "nan"    ? std::nan("")
             : c == "inf"  ? HUGE_VAL
             : c == "-inf" ? -HUGE_VAL
                           : Number(c, where);
    }
    f(v);
    ++rows;
  }
  return rows;
}

void JsonLines(const std::string& path, AtomicFileWriter& out) {
  Lines lines(path);
  const Header h = ReadHeader(lines, path);
  std::vector<std::string> keys;  // "\"name\":" once
  for (const std::string& n : h.names) keys.push_back("\"" + n + "\":");
  std::string block;
  ForEachRow(lines, h, path, [&](const std::vector<double>& v) {
    block += '{';
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (k > 0) block += ',';
      block += keys[k];
      Append(block, v[k]);
    }
    block += "}\n";
    if (block.size() >= kBlock) out.Write(block), block.clear();
  });
  out.Write(block);
}

void CopyFile(const std::string& path, AtomicFileWriter& out) {
  Lines lines(path);
  std::string_view line;
  std::string block;
  while (lines.Next(line)) {
    block.append(line);
    block += '\n';
    if (block.size() >= kBlock) out.Write(block), block.clear();
  }
  out.Write(block);
}

void AppendQuat(std::string& s, Eigen::Quaterniond q) {
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  s += '\t';
  Append(s, q.w());
  for (double c : {q.x(), q.y(), q.z()}) s += ',', Append(s, c);
}

void OpenSim(const std::string& dir, const Json& metrics, OutputFolder& out,
             std::vector<std::string>& files, std::size_t& rows) {
  const std::string path = (fs::path(dir) / "timeseries.csv").string();
  double rate_hz = 0.0;
  std::size_t total = 0;
  try {
    rate_hz = metrics.at("imu").at("upper").at("rate_hz").get<double>();
    total = metrics.at("samples").at("total").get<std::size_t>();
  } catch (const Json::exception& e) {
    throw InputError(dir + "/metrics.json: not a run's metrics.json (" + e.what() + ")");
  }
  Lines lines(path);
  const Header h = ReadHeader(lines, path);
  const char* wxyz[4] = {"w", "x", "y", "z"};
  std::size_t q[2][2][4];  // [true, est][upper, fore][w x y z]
  for (int who = 0; who < 2; ++who)
    for (int seg = 0; seg < 2; ++seg)
      for (int c = 0; c < 4; ++c)
        q[who][seg][c] = h.Need(std::string(who == 0 ? "true" : "est") + "_q_world_" +
                                    (seg == 0 ? "upper" : "fore") + "_" + wxyz[c],
                                path);
  std::vector<std::pair<std::string, std::size_t>> angles;  // .mot column, timeseries column
  for (const char* joint : kArmJointNames)
    angles.emplace_back(joint, h.Need(std::string("true_") + joint + "_deg", path));
  for (const auto& [name, column] : {std::pair{"est_elbow_flexion", "est_flexion_deg"},
                                     std::pair{"est_elbow_carrying", "est_carrying_deg"},
                                     std::pair{"est_forearm_pronation", "est_pronation_deg"}})
    angles.emplace_back(name, h.Need(column, path));
  const std::size_t t_col = h.Need("t_s", path);

  char rate[64];
  std::snprintf(rate, sizeof rate, "DataRate=%.6f\n", rate_hz);
  const std::string sto_header = std::string(rate) +
                                 "DataType=Quaternion\nversion=3\nOpenSimVersion=4.5\nendheader\n"
                                 "time\t" +
                                 kImuNames[0] + "\t" + kImuNames[1] + "\n";
  AtomicFileWriter& est = out.Stage("orientations_est.sto");
  AtomicFileWriter& truth = out.Stage("orientations_true.sto");
  AtomicFileWriter& mot = out.Stage("joint_angles.mot");
  std::string b_est = sto_header, b_true = sto_header;
  std::string b_mot = "joint_angles\nversion=1\nnRows=" + std::to_string(total) +
                      "\nnColumns=" + std::to_string(angles.size() + 1) +
                      "\ninDegrees=yes\nendheader\ntime";
  for (const auto& a : angles) b_mot += '\t', b_mot += a.first;
  b_mot += '\n';
  const Eigen::Quaterniond g = OpenSimGroundFromNed();
  rows = ForEachRow(lines, h, path, [&](const std::vector<double>& v) {
    for (int who = 0; who < 2; ++who) {
      std::string& b = who == 0 ? b_true : b_est;
      Append(b, v[t_col]);
      for (int seg = 0; seg < 2; ++seg) {
        const std::size_t* c = q[who][seg];
        AppendQuat(b, g * Eigen::Quaterniond(v[c[0]], v[c[1]], v[c[2]], v[c[3]]));
      }
      b += '\n';
    }
    Append(b_mot, v[t_col]);
    for (const auto& a : angles) b_mot += '\t', Append(b_mot, v[a.second]);
    b_mot += '\n';
    for (auto [b, w] :
         {std::pair{&b_est, &est}, std::pair{&b_true, &truth}, std::pair{&b_mot, &mot}})
      if (b->size() >= kBlock) w->Write(*b), b->clear();
  });
  if (rows != total)
    throw InputError(path + ": " + std::to_string(rows) +
                     " rows, but metrics.json says the run "
                     "has " +
                     std::to_string(total) + " (samples.total): incomplete or not this run's");
  est.Write(b_est), truth.Write(b_true), mot.Write(b_mot);
  files = {"orientations_est.sto", "orientations_true.sto", "joint_angles.mot"};
}

}  // namespace

std::optional<ExportFormat> ParseExportFormat(const std::string& name) {
  if (name == "opensim") return ExportFormat::kOpenSim;
  if (name == "json-lines") return ExportFormat::kJsonLines;
  if (name == "csv") return ExportFormat::kCsv;
  return std::nullopt;
}

const char* ExportFormatList() { return "opensim, json-lines, csv"; }

Eigen::Quaterniond OpenSimGroundFromNed() {
  // ground x = south = −north, y = up = −down, z = the person's right = west = −east
  Eigen::Matrix3d r;
  r << -1, 0, 0, 0, 0, -1, 0, -1, 0;
  return Eigen::Quaterniond(r).normalized();
}

ExportResult ExportRun(const std::string& run_dir, ExportFormat format,
                       const std::string& out_dir) {
  const Json metrics = run_folder::ReadJsonFile((fs::path(run_dir) / "metrics.json").string());
  ExportResult r;
  OutputFolder out(out_dir);
  if (format == ExportFormat::kOpenSim) {
    OpenSim(run_dir, metrics, out, r.files, r.rows);
  } else {
    for (const char* stem : {"timeseries", "imu_upper", "imu_fore"}) {
      const std::string in = (fs::path(run_dir) / (std::string(stem) + ".csv")).string();
      std::error_code ec;  // an `armsim score` folder has no IMU files
      if (std::string(stem) != "timeseries" && !fs::exists(in, ec)) continue;
      const std::string name =
          std::string(stem) + (format == ExportFormat::kCsv ? ".csv" : ".jsonl");
      if (format == ExportFormat::kCsv)
        CopyFile(in, out.Stage(name));
      else
        JsonLines(in, out.Stage(name));
      r.files.push_back(name);
    }
    try {
      r.rows = metrics.at("samples").at("total").get<std::size_t>();
    } catch (const Json::exception&) {
      r.rows = 0;
    }
  }
  out.Publish();
  return r;
}

}  // namespace armsim::sim
