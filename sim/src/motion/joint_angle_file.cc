#include "sim/motion/joint_angle_file.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>

#include "sim/io/errors.h"
#include "sim/io/one_line.h"

namespace armsim::sim {
namespace {

std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && (s[b] == ' ' || s[b] == '\t')) ++b;
  return s.substr(b);
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(Trim(line.substr(start, comma == std::string::npos ? comma : comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

[[noreturn]] void Fail(const std::string& path, std::size_t line, const std::string& what) {
  throw InputError(path + ":" + std::to_string(line) + ": " + what);
}

/// The longest line a joint-angle file may have: a header of every joint is ~110 bytes, a row of
/// full-precision numbers ~170; a file without line ends is refused before it fills memory.
constexpr std::size_t kMaxLineBytes = 4096;

/// One line into `line` (without its '\n'); false at the end of the file. Throws past
/// kMaxLineBytes.
bool ReadLine(std::istream& in, std::string& line, const std::string& path, std::size_t line_no) {
  line.clear();
  for (int c = in.get(); c != EOF; c = in.get()) {
    if (c == '\n') return true;
    if (line.size() == kMaxLineBytes)
      Fail(path, line_no,
           "line longer than " + std::to_string(kMaxLineBytes) + " bytes: not a joint-angle CSV");
    line.push_back(static_cast<char>(c));
  }
  return !line.empty();
}

std::string KnownJoints() {
  std::string s;
  for (const char* n : kArmJointNames) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

}  // namespace

JointAngleTrack ReadJointAngleCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open joint-angle file");
  JointAngleTrack tr;
  tr.path = path;
  std::string text;
  std::size_t line_no = 0, t_col = 0;
  std::vector<int> joint_of;  // per column: ArmJoint, −1 for t_s
  bool header = false;
  while (ReadLine(in, text, path, line_no + 1)) {
    ++line_no;
    const std::string row = Trim(text);
    if (row.empty() || row[0] == '#') continue;
    const std::vector<std::string> f = Fields(row);
    if (!header) {
      header = true;
      joint_of.assign(f.size(), -2);
      for (std::size_t c = 0; c < f.size(); ++c) {
        const std::string col = "column " + std::to_string(c + 1) + " " + Quoted(f[c]);
        if (f[c] == "t_s") {
          if (t_col != 0) Fail(path, line_no, col + ": t_s appears twice");
          t_col = c + 1;
          joint_of[c] = -1;
          continue;
        }
        const int j = ArmModel::JointIndex(f[c]);
        if (j < 0)
          Fail(path, line_no,
               col + ": not a joint of the arm model (known: t_s, " + KnownJoints() + ")");
        if (tr.has[j]) Fail(path, line_no, col + ": appears twice");
        tr.has[j] = true;
        tr.column[j] = c + 1;
        joint_of[c] = j;
      }
      if (t_col == 0) Fail(path, line_no, "header: no t_s column (time in seconds)");
      if (f.size() < 2) Fail(path, line_no, "header: no joint column besides t_s");
      continue;
    }
    if (f.size() != joint_of.size())
      Fail(path, line_no,
           std::to_string(f.size()) + " fields, the header has " + std::to_string(joint_of.size()));
    if (tr.t_s.size() >= kMaxJointAngleSamples)
      Fail(path, line_no,
           "more than " + std::to_string(kMaxJointAngleSamples) +
               " samples (split the recording into several scenarios)");
    std::array<double, kArmDof> q{};
    double t = 0.0;
    for (std::size_t c = 0; c < f.size(); ++c) {
      double v = 0.0;
      const char* b = f[c].data();
      const auto [end, ec] = std::from_chars(b, b + f[c].size(), v);
      const std::string name = joint_of[c] < 0 ? "t_s" : kArmJointNames[joint_of[c]];
      if (ec != std::errc() || end != b + f[c].size() || f[c].empty())
        Fail(path, line_no, "column " + Quoted(name) + ": not a number: " + Quoted(f[c]));
      if (!std::isfinite(v))
        Fail(path, line_no, "column " + Quoted(name) + ": not a finite number: " + Quoted(f[c]));
      if (joint_of[c] < 0)
        t = v;
      else
        q[joint_of[c]] = v;
    }
    if (!tr.t_s.empty() && !(t > tr.t_s.back()))
      Fail(path, line_no,
           "column 't_s': time " + FormatNumber(t, "%g") + " s does not increase (previous " +
               FormatNumber(tr.t_s.back(), "%g") + " s)");
    tr.t_s.push_back(t);
    tr.deg.push_back(q);
    tr.line.push_back(line_no);
  }
  if (!header) throw InputError(path + ": empty joint-angle file (no header)");
  if (tr.t_s.size() < 2)
    throw InputError(path + ": " + std::to_string(tr.t_s.size()) +
                     " samples: a trajectory needs at least 2");
  return tr;
}

std::pair<std::size_t, std::size_t> JointAngleWindow(const JointAngleTrack& tr, double start_s,
                                                     double end_s) {
  std::size_t first = 0, last = tr.t_s.size();
  while (first < tr.t_s.size() && tr.t_s[first] < start_s) ++first;
  if (end_s >= 0.0)
    while (last > first && tr.t_s[last - 1] > end_s) --last;
  if (last < first + 2)
    throw InputError(tr.path + ": the window start_s…end_s holds " + std::to_string(last - first) +
                     " samples: at least 2 are needed");
  return {first, last - 1};
}

}  // namespace armsim::sim
