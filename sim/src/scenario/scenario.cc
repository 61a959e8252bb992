#include "sim/scenario/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "scenario/blocks.h"
#include "sim/io/one_line.h"
#include "sim/scenario/data_paths.h"

namespace armsim::sim {
namespace fs = std::filesystem;

namespace scenario_blocks {

void FailAt(MapReader& r, const tracker::ParamError& e, std::initializer_list<KeyFor> keys) {
  std::string key = e.leaf();
  std::string message = e.requirement();
  double scale = 1.0;
  const char* unit = "";
  for (const KeyFor& k : keys) {
    if (key == k.field) {
      key = k.key, scale = k.scale, unit = k.unit;
      break;
    }
  }
  if (std::string(unit) == "°") {  // the library's bounds in radians, as the file's degrees
    for (const auto& [rad, deg] :
         {std::pair{"2*pi", "360°"}, std::pair{"pi/2", "90°"}, std::pair{"pi", "180°"}}) {
      for (auto at = message.find(rad); at != std::string::npos; at = message.find(rad, at))
        message.replace(at, std::string(rad).size(), deg);
    }
  }
  if (e.got()) message += " (got " + Num(*e.got() * scale) + unit + ")";
  r.Check(false, key.c_str(), message);
  throw std::logic_error("MapReader::Check(false) returned");  // not reached
}

}  // namespace scenario_blocks

std::string AbsoluteFolder(const std::string& dir) {
  std::error_code ec;
  std::string abs =
      fs::absolute(dir.empty() ? fs::path(".") : fs::path(dir), ec).lexically_normal().string();
  if (abs.size() > 1 && abs.back() == '/') abs.pop_back();
  return abs;
}

namespace {

using scenario_blocks::ReadCalibration;
using scenario_blocks::ReadExpect;
using scenario_blocks::ReadImu;
using scenario_blocks::ReadMotion;
using scenario_blocks::ReadTracker;
using yaml_reader::Context;
using yaml_reader::MapReader;

/// --set a.b.c=value: replaces (or adds) the node at that path.
void ApplyOverride(YAML::Node root, const std::string& text, Context& ctx) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError("--set " + text + ": expected key.path=value");
  const std::string path = text.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::DeepRecursion& e) {
    throw ScenarioError("--set " + path + ": bad value: nested more than " +
                        std::to_string(e.depth() - 1) + " levels deep");
  } catch (const YAML::Exception& e) {
    throw ScenarioError("--set " + path + ": bad value: " + e.msg);
  }
  // the path: keys separated by '.', each key with optional list indices (keyframes[2])
  struct Part {
    std::string key;
    std::vector<std::size_t> index;
  };
  std::vector<Part> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) {
    Part part;
    const auto bracket = p.find('[');
    part.key = p.substr(0, bracket);
    if (part.key.empty()) throw ScenarioError("--set " + path + ": empty key in path");
    for (std::size_t at = bracket; at != std::string::npos;) {
      const auto close = p.find(']', at);
      const std::string digits = close == std::string::npos ? "" : p.substr(at + 1, close - at - 1);
      if (digits.empty() || digits.size() > 9 ||
          digits.find_first_not_of("0123456789") != std::string::npos ||
          (close + 1 < p.size() && p[close + 1] != '['))
        throw ScenarioError("--set " + path + ": " + Quoted(p) +
                            ": a list item is written key[N], N from 0");
      part.index.push_back(std::stoul(digits));
      at = close + 1 < p.size() ? close + 1 : std::string::npos;
    }
    parts.push_back(part);
  }
  // the node of key `part` under `node`, then its list items; lists are never grown
  const auto item = [&](YAML::Node node, const Part& part) {
    std::string where = part.key;
    for (std::size_t k : part.index) {
      if (!node.IsSequence())
        throw ScenarioError("--set " + path + ": " + Quoted(where) + " is not a list");
      if (k >= node.size())
        throw ScenarioError("--set " + path + ": " + Quoted(where) + " has " +
                            std::to_string(node.size()) + " items (0 … " +
                            std::to_string(node.size() - 1) + ")");
      node.reset(node[k]);
      where += "[" + std::to_string(k) + "]";
    }
    return node;
  };
  YAML::Node at = root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = at[parts[i].key];
    if (!next) {
      if (!parts[i].index.empty())
        throw ScenarioError("--set " + path + ": " + Quoted(parts[i].key) + " is not in the file");
      at[parts[i].key] = YAML::Node(YAML::NodeType::Map);
      next = at[parts[i].key];
    }
    next.reset(item(next, parts[i]));  // rebinds (operator= would assign into the node)
    if (!next.IsMap())
      throw ScenarioError("--set " + path + ": " + Quoted(parts[i].key) + " is not a mapping");
    at.reset(next);
  }
  const Part& last = parts.back();
  if (last.index.empty()) {
    at[last.key] = value;
  } else {
    YAML::Node list = at[last.key];
    if (!list)
      throw ScenarioError("--set " + path + ": " + Quoted(last.key) + " is not in the file");
    Part up = last;
    up.index.pop_back();
    YAML::Node parent = item(list, up);
    if (!parent.IsSequence() || last.index.back() >= parent.size())
      (void)item(parent, Part{last.key, {last.index.back()}});  // the error: not a list, too short
    parent[last.index.back()] = value;
  }
  ctx.overridden.insert(path);
}

}  // namespace

std::string ImuConfig::Description() const {
  std::string d = IsIdeal() ? "ideal" : accel_preset + "+" + gyro_preset + "+" + mag_preset;
  if (!errors.timing.IsIdeal()) d += "+timing";
  if (!soft_tissue.IsOff()) d += "+tissue:" + soft_tissue_preset;
  return d;
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  return LoadScenarioText(path, yaml_reader::ReadYamlFile(path, "scenario"), overrides);
}

Scenario LoadScenarioText(const std::string& path, const std::string& text,
                          const std::vector<std::string>& overrides, const std::string& dir) {
  if (text.size() > yaml_reader::kMaxYamlFileBytes)
    throw ScenarioError(path + ": a scenario is at most " +
                        std::to_string(yaml_reader::kMaxYamlFileBytes) + " bytes");
  Context ctx(path, dir);
  YAML::Node root = yaml_reader::ParseYaml(path, text);
  if (!root.IsMap()) ctx.Fail(root, "(top level)", "a scenario is a mapping of keys");
  // a sweep file given to run or validate
  if (const YAML::Node& croot = root; croot["base"] && croot["axes"] && !croot["motion"])
    throw ScenarioError(path +
                        ": a sweep file (it has base: and axes:), not a scenario: run it with "
                        "armsim sweep " +
                        path);
  for (const auto& o : overrides) ApplyOverride(root, o, ctx);

  Scenario sc;
  {  // the scenario as run, every --set applied: metrics.json keeps it (armsim rerun)
    YAML::Emitter out;
    out << root;
    sc.resolved_yaml = std::string(out.c_str()) + "\n";
  }
  sc.file = path;
  sc.dir = AbsoluteFolder(ctx.dir());
  sc.source_text = text;
  sc.overrides = overrides;
  sc.name = fs::path(path).stem().string();
  MapReader top(ctx, root, "");
  top.Get("name", sc.name);
  top.Get("description", sc.description);
  top.GetSeed("seed", sc.seed);
  sc.model = DefaultModelPath();
  if (top.Has("model")) {
    std::string m;
    top.Get("model", m);
    // relative to the scenario file, so a scenario folder can be moved as a whole
    sc.model = ctx.Resolve(m);
    if (const std::string why = yaml_reader::NotARegularFile(sc.model);
        why.rfind("not found", 0) == 0)
      ctx.Fail(top.Node("model"), "model", "model file not found: " + sc.model);
    else if (!why.empty())
      ctx.Fail(top.Node("model"), "model", "model file " + sc.model + " " + why);
  }
  if (top.Has("sim")) {
    MapReader r(ctx, top.Node("sim"), "sim");
    r.Get("internal_rate_hz", sc.internal_rate_hz);
    r.Check(sc.internal_rate_hz >= 1000.0 && sc.internal_rate_hz <= 100000.0, "internal_rate_hz",
            "must be in [1000, 100000] Hz");
  }
  if (top.Has("scoring")) {
    MapReader r(ctx, top.Node("scoring"), "scoring");
    r.Get("warmup_s", sc.warmup_s);
    r.Check(sc.warmup_s >= 0.0, "warmup_s", "must be ≥ 0");
  }
  ReadMotion(ctx, root, top, sc);
  if (top.Has("imu")) {
    MapReader r(ctx, top.Node("imu"), "imu");
    if (r.Has("upper")) {
      MapReader u(ctx, r.Node("upper"), "imu.upper");
      ReadImu(u, sc.upper);
    }
    if (r.Has("fore")) {
      MapReader f(ctx, r.Node("fore"), "imu.fore");
      ReadImu(f, sc.fore);
    }
  }
  for (const ImuConfig* imu : {&sc.upper, &sc.fore}) {
    const double ratio = sc.internal_rate_hz / imu->rate_hz;
    if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
      const std::string key =
          std::string("imu.") + (imu == &sc.upper ? "upper" : "fore") + ".rate_hz";
      const YAML::Node& croot = root;
      ctx.Fail(croot["imu"] ? croot["imu"] : croot, key,
               "must divide sim.internal_rate_hz (" + scenario_blocks::Num(sc.internal_rate_hz) +
                   ") exactly");
    }
  }
  if (top.Has("arm")) {
    MapReader r(ctx, top.Node("arm"), "arm");
    ArmConfig& a = sc.arm;
    r.Get("laxity_rms_deg", a.laxity_rms_deg);
    if (r.Has("laxity_band_hz")) {
      const YAML::Node n = r.At("laxity_band_hz");
      if (!n.IsSequence() || n.size() != 2)
        ctx.Fail(n, "arm.laxity_band_hz", "expected [low, high] in Hz");
      a.laxity_band_hz = {r.Number(n[0], "arm.laxity_band_hz"),
                          r.Number(n[1], "arm.laxity_band_hz")};
    }
    r.Get("laxity_components", a.laxity_components);
    r.Check(a.laxity_rms_deg >= 0.0 && a.laxity_rms_deg <= 5.0, "laxity_rms_deg",
            "must be in [0, 5]°");
    r.Check(a.laxity_band_hz[0] > 0.0 && a.laxity_band_hz[1] >= a.laxity_band_hz[0] &&
                a.laxity_band_hz[1] <= 20.0,
            "laxity_band_hz", "must satisfy 0 < low ≤ high ≤ 20 Hz");
    r.Check(a.laxity_components >= 1 && a.laxity_components <= 100, "laxity_components",
            "must be in [1, 100]");
  }
  if (top.Has("magnetic")) {
    MapReader r(ctx, top.Node("magnetic"), "magnetic");
    FieldSources& f = sc.magnetic;
    if (r.Has("dipoles")) {
      const YAML::Node list = r.Node("dipoles");
      if (!list.IsSequence()) ctx.Fail(list, "magnetic.dipoles", "expected a list of dipoles");
      if (list.size() > 100)
        ctx.Fail(list, "magnetic.dipoles", std::to_string(list.size()) + " dipoles: at most 100");
      std::size_t i = 0;
      for (auto it = list.begin(); it != list.end(); ++it, ++i) {
        MapReader d(ctx, *it, "magnetic.dipoles[" + std::to_string(i) + "]");
        MagneticDipole dip;
        d.Check(d.Has("position_m"), "position_m", "required");
        d.Check(d.Has("moment_Am2"), "moment_Am2", "required");
        d.Get("position_m", dip.position_m);
        d.Get("moment_Am2", dip.moment_Am2);
        d.Check(dip.position_m.allFinite() && dip.position_m.norm() <= 100.0, "position_m",
                "must be finite, within 100 m of the shoulder");
        d.Check(dip.moment_Am2.allFinite() && dip.moment_Am2.norm() <= 1000.0, "moment_Am2",
                "must be finite, at most 1000 A·m²");
        f.dipoles.push_back(dip);
      }
    }
    if (r.Has("gradient_uT_per_m")) {
      const YAML::Node n = r.At("gradient_uT_per_m");
      if (!n.IsSequence() || n.size() != 3)
        ctx.Fail(n, "magnetic.gradient_uT_per_m", "expected 3 rows of 3 numbers");
      for (int i = 0; i < 3; ++i) {
        if (!n[i].IsSequence() || n[i].size() != 3)
          ctx.Fail(n[i], "magnetic.gradient_uT_per_m", "expected 3 rows of 3 numbers");
        for (int j = 0; j < 3; ++j)
          f.gradient_uT_per_m(i, j) = r.Number(n[i][j], "magnetic.gradient_uT_per_m");
      }
      r.Check(f.gradient_uT_per_m.cwiseAbs().maxCoeff() <= 1000.0, "gradient_uT_per_m",
              "must be within ±1000 µT/m per entry");
    }
  }
  if (top.Has("tracker")) {
    MapReader r(ctx, top.Node("tracker"), "tracker");
    ReadTracker(r, sc.tracker);
    r.Check(!sc.tracker.calibrate || top.Has("calibration"), "calibrate",
            "needs a calibration: block (the fit it applies)");
  }
  if (top.Has("calibration")) {
    MapReader r(ctx, top.Node("calibration"), "calibration");
    ReadCalibration(r, sc.calibration);
  }
  if (sc.tracker.calibrate) {
    const ImuConfig& imu = sc.calibration.imu == "fore" ? sc.fore : sc.upper;
    if (imu.file_calibration) {
      const YAML::Node& croot = root;
      ctx.Fail(croot["tracker"], "tracker.calibrate",
               "imu." + sc.calibration.imu +
                   " already has a calibration_file: it would be corrected twice");
    }
  }
  if (top.Has("compare")) {
    const YAML::Node list = top.Node("compare");
    if (!list.IsSequence() || list.size() == 0)
      ctx.Fail(list, "compare", "expected a non-empty list of {name, tracker}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = "compare[" + std::to_string(i) + "]";
      MapReader r(ctx, list[i], key);
      ComparisonEntry c;
      r.Get("name", c.name);
      if (c.name.empty()) r.Check(false, "name", "required (a label for the comparison table)");
      for (const ComparisonEntry& other : sc.compare)
        r.Check(other.name != c.name, "name", "duplicate name " + Quoted(c.name));
      // a complete tracker block of its own: nothing is inherited from `tracker:`
      if (r.Has("tracker")) {
        MapReader t(ctx, r.Node("tracker"), key + ".tracker");
        ReadTracker(t, c.tracker);
        t.Check(!c.tracker.calibrate || top.Has("calibration"), "calibrate",
                "needs a calibration: block (the fit it applies)");
      }
      sc.compare.push_back(c);
    }
  }
  {  // the run's own fit (tracker.calibrate) is to the measured samples: not on top of a bench fit
    const ImuConfig& imu = sc.calibration.imu == "fore" ? sc.fore : sc.upper;
    const bool calibrates =
        sc.tracker.calibrate ||
        std::any_of(sc.compare.begin(), sc.compare.end(),
                    [](const ComparisonEntry& c) { return c.tracker.calibrate; });
    if (calibrates && imu.bench_calibration.enabled && imu.bench_calibration.accel) {
      const YAML::Node& croot = root;
      ctx.Fail(croot["imu"][sc.calibration.imu]["bench_calibration"],
               "imu." + sc.calibration.imu + ".bench_calibration",
               "corrects the accelerometer that tracker.calibrate corrects: it would be corrected "
               "twice (set its accel: false)");
    }
  }
  if (top.Has("expect")) ReadExpect(ctx, top.Node("expect"), sc.expect);
  top.Finish();
  return sc;
}

}  // namespace armsim::sim
