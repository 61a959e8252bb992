#include "render/run_folder.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string_view>

namespace armsim::render {
namespace fs = std::filesystem;
namespace {

std::string ReadWholeFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw RunFolderError(path.string() +
                         ": missing (not a complete run folder; run `armsim run` "
                         "first)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RunFolderError(path.string() + ": cannot open for reading");
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

/// The columns of timeseries.csv by name; values parsed on demand.
class Table {
 public:
  Table(std::string path, std::string text) : path_(std::move(path)), text_(std::move(text)) {
    std::string_view all(text_);
    std::size_t line_no = 0;
    while (!all.empty()) {
      const std::size_t nl = all.find('\n');
      std::string_view line = all.substr(0, nl);
      all = nl == std::string_view::npos ? std::string_view() : all.substr(nl + 1);
      ++line_no;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (line.empty()) continue;
      if (header_.empty()) {
        for (std::string_view h : SplitFields(line)) header_.emplace_back(h);
        for (std::size_t i = 0; i < header_.size(); ++i) index_[header_[i]] = i;
        continue;
      }
      rows_.push_back(SplitFields(line));
      row_line_.push_back(line_no);
      if (rows_.back().size() != header_.size()) {
        Fail(rows_.size() - 1, "has " + std::to_string(rows_.back().size()) +
                                   " fields, the header has " + std::to_string(header_.size()));
      }
    }
    if (header_.empty()) throw RunFolderError(path_ + ": empty file (no header)");
    if (rows_.empty()) throw RunFolderError(path_ + ": no data rows");
  }

  std::size_t rows() const { return rows_.size(); }
  bool Has(const std::string& name) const { return index_.count(name) != 0; }
  const std::vector<std::string>& header() const { return header_; }

  std::size_t Column(const std::string& name) const {
    auto it = index_.find(name);
    if (it == index_.end()) throw RunFolderError(path_ + ": missing column '" + name + "'");
    return it->second;
  }

  double Value(std::size_t row, std::size_t col) const {
    std::string_view f = rows_[row][col];
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
    if (ec != std::errc() || ptr != f.data() + f.size()) {
      // from_chars does not read "nan"/"inf" spelled by FormatDouble in every libstdc++
      if (f == "nan" || f == "-nan") return std::nan("");
      if (f == "inf") return HUGE_VAL;
      if (f == "-inf") return -HUGE_VAL;
      Fail(row, "column '" + header_[col] + "': not a number: '" + std::string(f) + "'");
    }
    return v;
  }

  std::vector<double> ColumnValues(const std::string& name) const {
    const std::size_t c = Column(name);
    std::vector<double> out(rows_.size());
    for (std::size_t r = 0; r < rows_.size(); ++r) out[r] = Value(r, c);
    return out;
  }

  [[noreturn]] void Fail(std::size_t row, const std::string& what) const {
    throw RunFolderError(path_ + ":" + std::to_string(row_line_[row]) + ": " + what);
  }

 private:
  std::string path_, text_;
  std::vector<std::string> header_;
  std::map<std::string, std::size_t> index_;
  std::vector<std::vector<std::string_view>> rows_;
  std::vector<std::size_t> row_line_;
};

std::vector<ArmState> ReadArmStates(const Table& t, const std::string& who) {
  std::array<std::size_t, 4> qu{}, qf{};
  std::array<std::size_t, 3> el{}, wr{};
  const char* wxyz[] = {"w", "x", "y", "z"};
  const char* xyz[] = {"x", "y", "z"};
  for (int i = 0; i < 4; ++i) {
    qu[i] = t.Column(who + "_q_world_upper_" + wxyz[i]);
    qf[i] = t.Column(who + "_q_world_fore_" + wxyz[i]);
  }
  for (int i = 0; i < 3; ++i) {
    el[i] = t.Column(who + "_elbow_" + xyz[i] + "_m");
    wr[i] = t.Column(who + "_wrist_" + xyz[i] + "_m");
  }
  std::vector<ArmState> out(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    ArmState& s = out[r];
    // stored w, x, y, z (MuJoCo's order); Eigen's constructor takes (w, x, y, z) too
    s.q_world_upper = Eigen::Quaterniond(t.Value(r, qu[0]), t.Value(r, qu[1]), t.Value(r, qu[2]),
                                         t.Value(r, qu[3]));
    s.q_world_fore = Eigen::Quaterniond(t.Value(r, qf[0]), t.Value(r, qf[1]), t.Value(r, qf[2]),
                                        t.Value(r, qf[3]));
    for (const Eigen::Quaterniond* q : {&s.q_world_upper, &s.q_world_fore}) {
      const double n = q->norm();
      if (!(n > 0.5 && n < 1.5)) {
        t.Fail(r, who + " quaternion has norm " + std::to_string(n) + " (expected 1)");
      }
    }
    s.q_world_upper.normalize();
    s.q_world_fore.normalize();
    for (int i = 0; i < 3; ++i) {
      s.elbow_m[i] = t.Value(r, el[i]);
      s.wrist_m[i] = t.Value(r, wr[i]);
    }
  }
  return out;
}

std::string RequireString(const nlohmann::json& m, const std::string& key, const std::string& p) {
  if (!m.contains(key) || !m[key].is_string())
    throw RunFolderError(p + ": missing key '" + key + "' (a string)");
  return m[key].get<std::string>();
}

struct ParsedFolder {
  nlohmann::json metrics;
  std::string metrics_path;
};

ParsedFolder ReadMetrics(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw RunFolderError(dir + ": no such run folder");
  ParsedFolder f;
  f.metrics_path = (fs::path(dir) / "metrics.json").string();
  const std::string text = ReadWholeFile(f.metrics_path);
  try {
    f.metrics = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    throw RunFolderError(f.metrics_path + ": not valid JSON (" + what + ")");
  }
  if (!f.metrics.is_object()) throw RunFolderError(f.metrics_path + ": not a JSON object");
  return f;
}

}  // namespace

RunData ReadRunFolder(const std::string& dir) {
  ParsedFolder f = ReadMetrics(dir);
  RunData run;
  run.dir = dir;
  run.metrics = std::move(f.metrics);
  run.scenario_name = RequireString(run.metrics, "scenario", f.metrics_path);
  run.scenario_file =
      run.metrics.contains("scenario_file") && run.metrics["scenario_file"].is_string()
          ? run.metrics["scenario_file"].get<std::string>()
          : std::string();

  const std::string ts_path = (fs::path(dir) / "timeseries.csv").string();
  const Table t(ts_path, ReadWholeFile(ts_path));
  run.t_s = t.ColumnValues("t_s");
  for (std::size_t r = 1; r < run.t_s.size(); ++r) {
    if (!(run.t_s[r] > run.t_s[r - 1])) t.Fail(r, "t_s is not strictly increasing");
  }
  // a file cut at a line boundary parses: its length is checked against the run's own count
  if (run.metrics.contains("samples") && run.metrics["samples"].is_object() &&
      run.metrics["samples"].contains("total") &&
      run.metrics["samples"]["total"].is_number_unsigned()) {
    const auto total = run.metrics["samples"]["total"].get<std::size_t>();
    if (t.rows() != total)
      throw RunFolderError(ts_path + ": " + std::to_string(t.rows()) + " rows, but " +
                           f.metrics_path + " says the run has " + std::to_string(total) +
                           " (samples.total): the file is incomplete or not this run's");
  }
  run.truth = ReadArmStates(t, "true");
  EstimateTrack own;
  own.label = "estimate";
  if (run.metrics.contains("tracker") && run.metrics["tracker"].contains("variant") &&
      run.metrics["tracker"]["variant"].is_string()) {
    own.label = run.metrics["tracker"]["variant"].get<std::string>();
    // an external tracker (or an `armsim score` folder) by its own name
    if (run.metrics["tracker"].contains("name") && run.metrics["tracker"]["name"].is_string())
      own.label = run.metrics["tracker"]["name"].get<std::string>();
  }
  own.state = ReadArmStates(t, "est");
  run.estimates.push_back(std::move(own));

  // true_<joint>_deg, but not the derived angle columns true_{flexion,carrying,pronation}_deg
  const std::string prefix = "true_", suffix = "_deg";
  for (const std::string& h : t.header()) {
    if (h.size() <= prefix.size() + suffix.size() || h.rfind(prefix, 0) != 0 ||
        h.compare(h.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string joint = h.substr(prefix.size(), h.size() - prefix.size() - suffix.size());
    if (joint == "flexion" || joint == "carrying" || joint == "pronation") continue;
    run.joint_names.push_back(joint);
  }
  if (run.joint_names.empty()) {
    throw RunFolderError(ts_path +
                         ": missing the true_<joint>_deg columns (the model's joint angles); the "
                         "run was written by an older armsim: run it again");
  }
  const std::size_t nj = run.joint_names.size();
  run.joints_rad.resize(t.rows() * nj);
  for (std::size_t j = 0; j < nj; ++j) {
    const std::size_t c = t.Column(prefix + run.joint_names[j] + suffix);
    for (std::size_t r = 0; r < t.rows(); ++r)
      run.joints_rad[r * nj + j] = t.Value(r, c) * std::numbers::pi / 180.0;
  }
  run.err_upper_deg = t.ColumnValues("err_upper_deg");
  run.err_fore_deg = t.ColumnValues("err_fore_deg");
  run.err_elbow_cm = t.ColumnValues("err_elbow_cm");
  run.err_wrist_cm = t.ColumnValues("err_wrist_cm");
  return run;
}

void AddComparison(RunData& run, const std::string& other_dir) {
  RunData other = ReadRunFolder(other_dir);
  const std::string ts_path = (fs::path(other_dir) / "timeseries.csv").string();
  if (other.t_s.size() != run.t_s.size()) {
    throw RunFolderError(ts_path + ": " + std::to_string(other.t_s.size()) + " samples, but " +
                         run.dir + " has " + std::to_string(run.t_s.size()) +
                         " (compare runs of the same motion and rate)");
  }
  for (std::size_t i = 0; i < run.t_s.size(); ++i) {
    if (std::abs(other.t_s[i] - run.t_s[i]) > 1e-9) {
      throw RunFolderError(ts_path + ": sample " + std::to_string(i) +
                           " is at t = " + std::to_string(other.t_s[i]) + " s, not " +
                           std::to_string(run.t_s[i]) + " s as in " + run.dir);
    }
  }
  EstimateTrack e = std::move(other.estimates.front());
  std::string name = fs::path(other_dir).lexically_normal().filename().string();
  if (name.empty()) name = fs::path(other_dir).lexically_normal().parent_path().filename().string();
  e.label = e.label + " (" + name + ")";
  run.estimates.push_back(std::move(e));
}

SamplePoint LocateTime(const std::vector<double>& t_s, double t) {
  SamplePoint p;
  if (t_s.size() < 2 || t <= t_s.front()) return p;
  if (t >= t_s.back()) {
    p.index = t_s.size() - 2;
    p.weight = 1.0;
    return p;
  }
  const auto it = std::upper_bound(t_s.begin(), t_s.end(), t);  // first > t
  p.index = static_cast<std::size_t>(it - t_s.begin()) - 1;
  p.weight = (t - t_s[p.index]) / (t_s[p.index + 1] - t_s[p.index]);
  return p;
}

ArmState Interpolate(const ArmState& a, const ArmState& b, double w) {
  ArmState s;
  s.q_world_upper = a.q_world_upper.slerp(w, b.q_world_upper);
  s.q_world_fore = a.q_world_fore.slerp(w, b.q_world_fore);
  s.elbow_m = (1.0 - w) * a.elbow_m + w * b.elbow_m;
  s.wrist_m = (1.0 - w) * a.wrist_m + w * b.wrist_m;
  return s;
}

ArmState StateAt(const std::vector<ArmState>& track, const SamplePoint& p) {
  if (track.size() < 2) return track.front();
  return Interpolate(track[p.index], track[p.index + 1], p.weight);
}

std::vector<double> JointsAt(const RunData& run, const SamplePoint& p) {
  const std::size_t nj = run.joint_names.size();
  std::vector<double> q(nj);
  const std::size_t i1 = std::min(p.index + 1, run.size() - 1);
  for (std::size_t j = 0; j < nj; ++j) {
    q[j] = (1.0 - p.weight) * run.joints_rad[p.index * nj + j] +
           p.weight * run.joints_rad[i1 * nj + j];
  }
  return q;
}

}  // namespace armsim::render
