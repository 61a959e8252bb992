#pragma once

// Internal to armsim::sim: the YAML reading shared by the scenario and sweep parsers — typed
// getters that name the key on error (FILE:LINE:COL: key: message), and a check that every key in
// a mapping was understood.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <set>
#include <string>

#include "sim/model/arm_model.h"
#include "sim/motion/motion_spec.h"
#include "sim/scenario/scenario.h"
#include "sim/io/one_line.h"

namespace armsim::sim::yaml_reader {

/// Where the errors of one scenario file point: file:line:col, or the --set that put the value.
class Context {
 public:
  explicit Context(std::string file) : file_(std::move(file)) {}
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

 private:
  std::string file_;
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
inline bool Exists(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::exists(p, ec);
}

/// Reads one YAML mapping: typed getters that name the key on error, and a check that every key
/// in the file was understood.
class MapReader {
 public:
  MapReader(const Context& ctx, const YAML::Node& node, std::string path)
      : ctx_(ctx), node_(node), path_(std::move(path)) {
    if (!node.IsMap())
      ctx_.Fail(node, path_.empty() ? "(top level)" : path_, "expected a mapping of keys");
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
  void GetSeed(const char* key, std::uint64_t& out) {
    if (!Has(key)) return;
    const double v = Number(At(key), Key(key));
    if (v < 0 || v != std::floor(v) || v > 9.007199254740992e15)
      ctx_.Fail(At(key), Key(key), "expected a non-negative integer");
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
