#pragma once

// Internal to armsim::sim: the YAML reading shared by the scenario and sweep parsers — typed
// getters that name the key on error (FILE:LINE:COL: key: message), and a check that every key in
// a mapping was understood.
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "sim/io/file_names.h"
#include "sim/io/one_line.h"
#include "sim/model/arm_model.h"
#include "sim/motion/motion_spec.h"
#include "sim/scenario/scenario.h"

namespace armsim::sim::yaml_reader {

/// Where the errors of one scenario file point: file:line:col, or the --set that put the value.
class Context {
 public:
  /// `dir`: where the file's relative paths start (default: the file's folder; a scenario read
  /// back from a run folder's metrics.json gives the folder it was run from)
  explicit Context(std::string file, std::string dir = {})
      : file_(std::move(file)),
        dir_(dir.empty() ? std::filesystem::path(file_).parent_path().string() : std::move(dir)) {}
  std::set<std::string> overridden;

  [[noreturn]] void Fail(const YAML::Node& at, const std::string& key,
                         const std::string& msg) const {
    const std::string where = Where(at, key);
    if (where == "--set " + key) throw ScenarioError(where + ": " + msg);
    throw ScenarioError(where + ": " + key + ": " + msg);
  }
  std::string Where(const YAML::Node& at, const std::string& key) const {
    for (std::string k = key;;) {  // a value that came from --set (or lies under one)
      if (overridden.count(k)) return "--set " + k;
      const auto dot = k.rfind('.');
      if (dot == std::string::npos) break;
      k.resize(dot);
    }
    const YAML::Mark mk = at.Mark();
    if (mk.is_null()) return file_;
    return file_ + ":" + std::to_string(mk.line + 1) + ":" + std::to_string(mk.column + 1);
  }
  const std::string& file() const { return file_; }
  const std::string& dir() const { return dir_; }
  /// A path the file names: as it is when absolute, else from dir().
  std::string Resolve(const std::string& path) const {
    const std::filesystem::path p(path);
    return p.is_absolute() ? p.string()
                           : (std::filesystem::path(dir_) / p).lexically_normal().string();
  }

 private:
  std::string file_, dir_;
};

inline std::string Join(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

/// fs::is_regular_file / fs::is_directory without the throw: a path from the file (a model, a
/// preset, a base scenario) may be anything, and a name too long for the system must read as
/// "not found" with the file's location, not as a bare filesystem_error (found by fuzz_scenario).
inline bool IsFile(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec);
}
inline bool IsDirectory(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_directory(p, ec);
}
using sim::NotARegularFile;  // sim/io/file_names.h

/// The largest scenario or sweep file read, bytes: yaml-cpp holds about 70 bytes per byte of
/// YAML, so this keeps a load under ~150 MB (a scenario at the keyframe limit is ~1 MB).
inline constexpr std::uintmax_t kMaxYamlFileBytes = std::uintmax_t{2} << 20;

/// The text of the scenario or sweep file `path` (`what`: "scenario", "sweep"); ScenarioError
/// for anything but a regular file of at most kMaxYamlFileBytes, or an empty one.
inline std::string ReadYamlFile(const std::string& path, const char* what) {
  if (const std::string why = NotARegularFile(path); why.rfind("not found", 0) == 0)
    throw ScenarioError(path + ": cannot open " + what + " file (" + why + ")");
  else if (!why.empty())
    throw ScenarioError(path + ": " + why + " (expected a " + what + " file)");
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxYamlFileBytes)
    throw ScenarioError(path + ": " + std::to_string(size) + " bytes: a " + what +
                        " file is at most " + std::to_string(kMaxYamlFileBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot open " + what + " file");
  std::string text(static_cast<std::size_t>(ec ? 0 : size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw ScenarioError(path + ": " + what + " file is empty");
  return text;
}

/// Parses the text of `path` (ReadYamlFile's); a syntax error is "PATH:LINE:COL: YAML syntax
/// error: ...". yaml-cpp stops at a nesting depth of a few hundred and calls it "bad file": said
/// here as what it is.
inline YAML::Node ParseYaml(const std::string& path, const std::string& text) {
  try {
    return YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw ScenarioError(
        path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
        ": YAML nested more than " + std::to_string(e.depth() - 1) +
        " levels deep (lists or mappings inside each other); a scenario needs a few");
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                        std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
}

inline bool Exists(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::exists(p, ec);
}

/// Reads one YAML mapping: typed getters that name the key on error, and a check that every key
/// in the file was understood.
class MapReader {
 public:
  /// `scalar_key`: the key a single value in place of the mapping most likely meant (a
  /// `tracker.constraints: none` meant `tracker.constraints.mode: none`): named in the error.
  MapReader(const Context& ctx, const YAML::Node& node, std::string path,
            const char* scalar_key = nullptr)
      : ctx_(ctx), node_(node), path_(std::move(path)) {
    if (node.IsMap()) return;
    std::string what = "expected a mapping of keys";
    if (node.IsScalar() && scalar_key != nullptr) {
      what += ", got " + Quoted(node.Scalar()) + ": did you mean " + path_ + "." + scalar_key +
              ": " + OneLine(node.Scalar(), kMaxQuotedBytes) + "?";
    }
    ctx_.Fail(node, path_.empty() ? "(top level)" : path_, what);
  }
  /// Checks the keys (Finish) unless an exception is already on its way. A function that
  /// returns a value must call Finish() itself before returning: when a destructor throws after
  /// the return value is built, clang never destroys that value (a leak fuzz_sweep found).
  ~MapReader() noexcept(false) {
    if (std::uncaught_exceptions() == 0) Finish();
  }

  /// Read-only lookup: operator[] on a non-const node would insert the key.
  YAML::Node At(const char* key) const {
    const YAML::Node& c = node_;
    return c[key];
  }
  bool Has(const char* key) {
    used_.insert(key);
    return static_cast<bool>(At(key));
  }
  YAML::Node Node(const char* key) {
    used_.insert(key);
    return At(key);
  }
  std::string Key(const char* key) const { return Join(path_, key); }
  const Context& ctx() const { return ctx_; }

  void Get(const char* key, double& out) {
    if (Has(key)) out = Number(At(key), Key(key));
  }
  void Get(const char* key, int& out) {
    if (!Has(key)) return;
    const double v = Number(At(key), Key(key));
    if (v != std::floor(v) || std::abs(v) > 1e9)
      ctx_.Fail(At(key), Key(key), "expected an integer");
    out = static_cast<int>(v);
  }
  void Get(const char* key, bool& out) {
    if (!Has(key)) return;
    const YAML::Node n = At(key);
    if (!n.IsScalar()) ctx_.Fail(n, Key(key), "expected true or false");
    const std::string s = n.Scalar();
    if (s == "true")
      out = true;
    else if (s == "false")
      out = false;
    else
      ctx_.Fail(n, Key(key), "expected true or false, got " + Quoted(s));
  }
  /// A seed: a non-negative integer that a double holds exactly (≤ 2^53).
  // digits are read exactly (0 … 2^64 − 1); any other number must be a whole one ≤ 2^53, where
  // a double holds every integer (a larger one would be a rounded, different seed)
  void GetSeed(const char* key, std::uint64_t& out) {
    if (!Has(key)) return;
    const YAML::Node n = At(key);
    if (n.IsScalar() && !n.Scalar().empty() &&
        n.Scalar().find_first_not_of("0123456789") == std::string::npos) {
      const std::string& s = n.Scalar();
      const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
      if (ec != std::errc() || end != s.data() + s.size())
        ctx_.Fail(n, Key(key),
                  "a seed is at most 18446744073709551615 (2^64 − 1), got " + Quoted(s));
      return;
    }
    const double v = Number(n, Key(key));
    if (v < 0 || v != std::floor(v) || v > 9.007199254740992e15)
      ctx_.Fail(n, Key(key),
                "expected a whole number 0 … 2^64 − 1 in digits (or a number ≤ 2^53), got " +
                    Quoted(n.Scalar()));
    out = static_cast<std::uint64_t>(v);
  }
  void Get(const char* key, std::string& out) {
    if (!Has(key)) return;
    const YAML::Node n = At(key);
    if (!n.IsScalar()) ctx_.Fail(n, Key(key), "expected a string");
    out = n.Scalar();
  }
  void Get(const char* key, Eigen::Vector3d& out) {
    if (!Has(key)) return;
    const YAML::Node n = At(key);
    if (!n.IsSequence() || n.size() != 3) ctx_.Fail(n, Key(key), "expected a list of 3 numbers");
    for (int i = 0; i < 3; ++i) out[i] = Number(n[i], Key(key) + "[" + std::to_string(i) + "]");
  }
  void Get(const char* key, JointAnglesDeg& out) {
    if (!Has(key)) return;
    const YAML::Node n = At(key);
    if (!n.IsMap()) ctx_.Fail(n, Key(key), "expected a mapping joint_name: degrees");
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string name = it->first.Scalar();
      if (ArmModel::JointIndex(name) < 0) {
        std::string known;
        for (const char* j : kArmJointNames) known += std::string(known.empty() ? "" : ", ") + j;
        ctx_.Fail(it->first, Key(key) + "." + name, "unknown joint (known: " + known + ")");
      }
      out[name] = Number(it->second, Key(key) + "." + name);
    }
  }

  double Number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) ctx_.Fail(n, key, "expected a number");
    const std::string& s = n.Scalar();
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    static const std::set<std::string> kYamlNonFinite = {
        ".nan", ".NaN", ".NAN", ".inf", ".Inf", ".INF", "-.inf", "-.Inf", "-.INF", "+.inf"};
    if (kYamlNonFinite.count(s)) ctx_.Fail(n, key, "must be finite, got " + Quoted(s));
    if (s.empty() || end == s.c_str() || *end != '\0')
      ctx_.Fail(n, key, "expected a number, got " + Quoted(s));
    if (!std::isfinite(v)) ctx_.Fail(n, key, "must be finite, got " + Quoted(s));
    return v;
  }

  /// Range checks with the key's location.
  void Check(bool ok, const char* key, const std::string& msg) const {
    if (!ok) ctx_.Fail(At(key) ? At(key) : node_, Key(key), msg);
  }

  void Finish() {
    if (finished_) return;
    finished_ = true;
    std::set<std::string> seen;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (!seen.insert(k).second) ctx_.Fail(it->first, Join(path_, k), "duplicate key");
      if (!used_.count(k)) ctx_.Fail(it->first, Join(path_, k), "unknown key");
    }
  }

 private:
  const Context& ctx_;
  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
  bool finished_ = false;
};

}  // namespace armsim::sim::yaml_reader
