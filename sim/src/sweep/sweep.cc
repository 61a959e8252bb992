#include "sim/sweep/sweep.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "scenario/yaml_reader.h"
#include "sim/io/atomic_file.h"
#include "sim/io/one_line.h"
#include "sim/metrics/metric_catalogue.h"
#include "sim/metrics/scoring.h"
#include "sim/sensors/sensor_model.h"

namespace armsim::sim {
namespace fs = std::filesystem;
namespace {

using yaml_reader::Context;
using yaml_reader::Exists;
using yaml_reader::MapReader;

/// A node as one line of YAML flow text: what `--set key=value` (ApplyOverride) parses back.
std::string FlowText(const YAML::Node& n) {
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

std::string Where(const Context& ctx, const YAML::Node& n) {
  const YAML::Mark mk = n.Mark();
  if (mk.is_null()) return ctx.file();
  return ctx.file() + ":" + std::to_string(mk.line + 1) + ":" + std::to_string(mk.column + 1);
}

/// `linspace` / `logspace`: {from, to, num}; the ends are the given numbers exactly.
std::vector<std::string> Range(MapReader& r, bool log) {
  double from = 0.0, to = 0.0;
  int num = 0;
  for (const char* k : {"from", "to", "num"})
    if (!r.Has(k)) r.Check(false, k, "required");
  r.Get("from", from);
  r.Get("to", to);
  r.Get("num", num);
  r.Check(num >= 1 && num <= 100000, "num", "must be in [1, 100000]");
  if (log) {
    r.Check(from > 0.0, "from", "a logspace needs from > 0");
    r.Check(to > 0.0, "to", "a logspace needs to > 0");
  }
  std::vector<std::string> out;
  for (int i = 0; i < num; ++i) {
    double v = from;
    if (i == num - 1 && num > 1) {
      v = to;
    } else if (i > 0) {
      const double f = static_cast<double>(i) / (num - 1);
      v = log ? std::pow(10.0, std::log10(from) + f * (std::log10(to) - std::log10(from)))
              : from + f * (to - from);
    }
    out.push_back(FormatDouble(v));
  }
  return out;
}

SweepAxis ReadAxis(const Context& ctx, const YAML::Node& node, const std::string& key) {
  MapReader r(ctx, node, key);
  SweepAxis a;
  a.where = Where(ctx, node);
  if (r.Has("key") == r.Has("keys")) r.Check(false, "key", "give exactly one of key or keys");
  if (r.Has("key")) {
    std::string k;
    r.Get("key", k);
    a.keys.push_back(k);
  } else {
    const YAML::Node list = r.Node("keys");
    if (!list.IsSequence() || list.size() == 0)
      ctx.Fail(list, r.Key("keys"), "expected a non-empty list of scenario key paths");
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!list[i].IsScalar())
        ctx.Fail(list[i], r.Key("keys") + "[" + std::to_string(i) + "]", "expected a key path");
      a.keys.push_back(list[i].Scalar());
    }
  }
  for (std::size_t i = 0; i < a.keys.size(); ++i) {
    const std::string& k = a.keys[i];
    const bool ok = !k.empty() && k.front() != '.' && k.back() != '.' &&
                    k.find("..") == std::string::npos && k.find('=') == std::string::npos &&
                    k.find_first_of(" \t") == std::string::npos;
    r.Check(ok, a.keys.size() == 1 ? "key" : "keys",
            Quoted(k) + " is not a dotted scenario key path (e.g. imu.upper.gyro.noise_density)");
  }
  a.name = a.keys.front();
  r.Get("name", a.name);
  r.Check(!a.name.empty() && a.name.find_first_of(",\"\n") == std::string::npos, "name",
          "must be non-empty, without commas, quotes or newlines (it is a CSV column)");
  const int given = int(r.Has("values")) + int(r.Has("linspace")) + int(r.Has("logspace"));
  if (given != 1) r.Check(false, "values", "give exactly one of values, linspace or logspace");
  if (r.Has("values")) {
    const YAML::Node list = r.Node("values");
    if (!list.IsSequence()) ctx.Fail(list, r.Key("values"), "expected a list of values");
    if (list.size() == 0) ctx.Fail(list, r.Key("values"), "is empty: an axis needs ≥ 1 value");
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (list[i].IsNull())
        ctx.Fail(list[i], r.Key("values") + "[" + std::to_string(i) + "]", "is empty (null)");
      a.values.push_back(FlowText(list[i]));
    }
  } else {
    a.log = r.Has("logspace");
    MapReader range(ctx, r.Node(a.log ? "logspace" : "linspace"),
                    r.Key(a.log ? "logspace" : "linspace"));
    a.values = Range(range, a.log);
  }
  if (r.Has("labels")) {
    const YAML::Node list = r.Node("labels");
    if (!list.IsSequence() || list.size() != a.values.size())
      ctx.Fail(list, r.Key("labels"),
               "expected a list of " + std::to_string(a.values.size()) + " labels, one per value");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = r.Key("labels") + "[" + std::to_string(i) + "]";
      if (!list[i].IsScalar()) ctx.Fail(list[i], key, "expected a label");
      const std::string label = list[i].Scalar();
      if (label.empty() || label.find_first_of(",\"\n") != std::string::npos)
        ctx.Fail(list[i], key, "must be non-empty, without commas, quotes or newlines");
      for (const std::string& other : a.labels)
        if (other == label) ctx.Fail(list[i], key, "repeats label " + Quoted(label));
      a.labels.push_back(label);
    }
  }
  r.Finish();  // before the return: see ~MapReader
  return a;
}

std::vector<std::string> AxisOverrides(const SweepAxis& a, const std::string& value) {
  std::vector<std::string> out;
  for (const std::string& k : a.keys) out.push_back(k + "=" + value);
  return out;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

std::string ScenarioMessage(const ScenarioError& e) { return e.what(); }

}  // namespace

std::size_t SweepSpec::PointCount() const {
  if (axes.empty()) return 0;
  if (zip) return axes.front().values.size();
  std::size_t n = 1;
  for (const SweepAxis& a : axes) n *= a.values.size();
  return n;
}

std::vector<std::size_t> SweepSpec::PointIndices(std::size_t p) const {
  std::vector<std::size_t> idx(axes.size(), p);
  if (zip) return idx;
  for (std::size_t i = axes.size(); i-- > 0;) {  // the last axis runs fastest
    idx[i] = p % axes[i].values.size();
    p /= axes[i].values.size();
  }
  return idx;
}

std::vector<std::string> SweepSpec::VariantNames() const {
  std::vector<std::string> out;
  for (const SweepVariant& v : variants) out.push_back(v.name);
  if (out.empty()) out.push_back("scenario");
  return out;
}

std::uint64_t RunSeed(std::uint64_t sweep_seed, std::size_t index) {
  // stream 1 000 000 + k: apart from the streams a run derives from its own seed
  return DeriveSeed(sweep_seed, 1000000 + static_cast<std::uint64_t>(index)) &
         ((std::uint64_t{1} << 53) - 1);
}

SweepRun ExpandRun(const SweepSpec& spec, std::size_t index) {
  SweepRun r;
  r.index = index;
  r.point = index / static_cast<std::size_t>(spec.repeats);
  r.repeat = static_cast<int>(index % static_cast<std::size_t>(spec.repeats));
  r.seed = RunSeed(spec.seed, index);
  r.overrides = spec.set;
  const std::vector<std::size_t> idx = spec.PointIndices(r.point);
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    r.values.push_back(spec.axes[i].Shown(idx[i]));
    for (const std::string& o : AxisOverrides(spec.axes[i], spec.axes[i].values[idx[i]]))
      r.overrides.push_back(o);
  }
  return r;
}

namespace {

/// The overrides that make variant 0 the scenario's tracker and the others its compare: list.
std::vector<std::string> VariantOverrides(const SweepSpec& spec) {
  std::vector<std::string> out;
  if (spec.variants.empty()) return out;
  out.push_back("tracker=" + spec.variants.front().tracker_yaml);
  if (spec.variants.size() > 1) {
    YAML::Node list(YAML::NodeType::Sequence);
    for (std::size_t k = 1; k < spec.variants.size(); ++k) {
      YAML::Node e(YAML::NodeType::Map);
      e["name"] = spec.variants[k].name;
      e["tracker"] = YAML::Load(spec.variants[k].tracker_yaml);
      list.push_back(e);
    }
    out.push_back("compare=" + FlowText(list));
  }
  return out;
}

}  // namespace

Scenario SweepScenario(const SweepSpec& spec, const SweepRun& run) {
  std::vector<std::string> o = run.overrides;
  for (const std::string& v : VariantOverrides(spec)) o.push_back(v);
  Scenario sc = LoadScenario(spec.base, o);
  if (spec.variants.size() < 2) sc.compare.clear();  // the base's own list is not the sweep's
  sc.expect.clear();  // the base's bounds are for its own values, not every point's
  sc.seed = run.seed;
  return sc;
}

SweepSpec LoadSweep(const std::string& path) {
  SweepSpec spec;
  spec.file = path;
  spec.name = fs::path(path).stem().string();
  const std::string text = yaml_reader::ReadYamlFile(path, "sweep");
  const YAML::Node root = yaml_reader::ParseYaml(path, text);
  const Context ctx(path);
  if (!root.IsMap()) ctx.Fail(root, "(top level)", "a sweep is a mapping of keys");
  {
    MapReader top(ctx, root, "");
    top.Get("name", spec.name);
    top.Get("description", spec.description);
    if (!top.Has("base")) top.Check(false, "base", "required: the base scenario file");
    std::string base;
    top.Get("base", base);
    const fs::path bp(base);
    spec.base = bp.is_absolute() ? bp.string()
                                 : (fs::path(path).parent_path() / bp).lexically_normal().string();
    const std::string why = yaml_reader::NotARegularFile(spec.base);
    top.Check(why.empty(), "base",
              why.rfind("not found", 0) == 0 ? "scenario file not found: " + spec.base
                                             : "scenario file " + spec.base + " " + why);
    if (top.Has("set")) {
      const YAML::Node set = top.Node("set");
      if (!set.IsMap()) ctx.Fail(set, "set", "expected a mapping of scenario key paths to values");
      for (auto it = set.begin(); it != set.end(); ++it)
        spec.set.push_back(it->first.Scalar() + "=" + FlowText(it->second));
    }
    if (!top.Has("axes")) top.Check(false, "axes", "required: a list of axes");
    const YAML::Node axes = top.Node("axes");
    if (!axes.IsSequence() || axes.size() == 0)
      ctx.Fail(axes, "axes",
               "expected a non-empty list of axes ({key, values | linspace | logspace})");
    std::set<std::string> names, keys;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      const std::string key = "axes[" + std::to_string(i) + "]";
      spec.axes.push_back(ReadAxis(ctx, axes[i], key));
      if (!names.insert(spec.axes.back().name).second)
        ctx.Fail(axes[i], key + ".name",
                 "duplicate axis name " + Quoted(spec.axes.back().name) + "");
      for (const std::string& k : spec.axes.back().keys)
        if (!keys.insert(k).second) ctx.Fail(axes[i], key, "key " + Quoted(k) + " is on two axes");
    }
    std::string mode = "grid";
    top.Get("mode", mode);
    top.Check(mode == "grid" || mode == "zip", "mode", "expected grid or zip, got " + Quoted(mode));
    spec.zip = mode == "zip";
    if (spec.zip)
      for (std::size_t i = 1; i < spec.axes.size(); ++i)
        if (spec.axes[i].values.size() != spec.axes[0].values.size())
          ctx.Fail(axes[i], "axes[" + std::to_string(i) + "]",
                   "mode zip needs axes of one length (" +
                       std::to_string(spec.axes[0].values.size()) + " ≠ " +
                       std::to_string(spec.axes[i].values.size()) + ")");
    top.Get("repeats", spec.repeats);
    top.Check(spec.repeats >= 1 && spec.repeats <= 1000000, "repeats", "must be in [1, 1000000]");
    top.GetSeed("seed", spec.seed);
    top.Check(spec.RunCount() <= 100000000, "axes", "more than 10^8 runs");
    if (top.Has("variants")) {
      const YAML::Node list = top.Node("variants");
      if (!list.IsSequence() || list.size() == 0)
        ctx.Fail(list, "variants", "expected a non-empty list of {name, tracker}");
      std::set<std::string> seen;
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string key = "variants[" + std::to_string(i) + "]";
        MapReader v(ctx, list[i], key);
        SweepVariant sv;
        v.Get("name", sv.name);
        v.Check(!sv.name.empty() && sv.name.find_first_of(",\"\n") == std::string::npos, "name",
                "required, without commas, quotes or newlines");
        if (!seen.insert(sv.name).second)
          v.Check(false, "name", "duplicate variant " + Quoted(sv.name));
        if (!v.Has("tracker")) v.Check(false, "tracker", "required: a tracker mapping");
        const YAML::Node t = v.Node("tracker");
        if (!t.IsMap())
          ctx.Fail(t, key + ".tracker", "expected a tracker mapping (docs/scenarios.md)");
        sv.tracker_yaml = FlowText(t);
        spec.variants.push_back(sv);
      }
    }
    if (top.Has("plot")) {
      MapReader p(ctx, top.Node("plot"), "plot");
      if (p.Has("metrics")) {
        const YAML::Node list = p.Node("metrics");
        if (!list.IsSequence() || list.size() == 0)
          ctx.Fail(list, "plot.metrics", "expected a non-empty list of metric paths");
        for (std::size_t i = 0; i < list.size(); ++i) {
          const std::string m = list[i].IsScalar() ? list[i].Scalar() : "";
          if (!IsKnownMetric(m))
            ctx.Fail(list[i], "plot.metrics[" + std::to_string(i) + "]",
                     "unknown metric " + Quoted(m) + " (docs/metrics.md)");
          spec.plot_metrics.push_back(m);
        }
      }
      p.Get("band", spec.band);
      p.Get("log_y", spec.plot_log_y);
      p.Check(spec.band == "iqr" || spec.band == "minmax" || spec.band == "std", "band",
              "expected iqr, minmax or std, got " + Quoted(spec.band));
    }
  }
  if (spec.plot_metrics.empty())
    spec.plot_metrics = {"position.wrist.rmse_3d_cm", "position.elbow.rmse_3d_cm",
                         "orientation.upper.rmse_deg", "orientation.fore.rmse_deg"};

  // Every axis value and every variant, one at a time, on the base: an unknown key path or a value
  // the scenario rejects is a bad sweep file, found before any run starts.
  auto check = [&](const std::vector<std::string>& extra, const std::string& where,
                   const std::string& what) {
    std::vector<std::string> o = spec.set;
    o.insert(o.end(), extra.begin(), extra.end());
    try {
      LoadScenario(spec.base, o);
    } catch (const ScenarioError& e) {
      throw ScenarioError(where + ": " + what + ": " + ScenarioMessage(e));
    }
  };
  check({}, path, "base " + spec.base);
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    const SweepAxis& a = spec.axes[i];
    for (const std::string& v : a.values)
      check(AxisOverrides(a, v), a.where,
            "axes[" + std::to_string(i) + "] " + a.keys.front() + "=" + v);
  }
  for (std::size_t k = 0; k < spec.variants.size(); ++k) {
    SweepSpec one = spec;
    one.variants = {spec.variants[k]};
    check(VariantOverrides(one), path,
          "variants[" + std::to_string(k) + "] " + spec.variants[k].name);
  }
  return spec;
}

std::string SweepFingerprint(const SweepSpec& spec) {
  std::string s = "armsim-sweep-1\n" + ReadText(spec.base) + "\n";
  for (const std::string& o : spec.set) s += "set " + o + "\n";
  for (const SweepAxis& a : spec.axes) {
    s += "axis " + a.name;
    for (const std::string& k : a.keys) s += " " + k;
    for (const std::string& v : a.values) s += " | " + v;
    for (const std::string& l : a.labels) s += " label " + l;  // none: as before labels existed
    s += "\n";
  }
  s += std::string(spec.zip ? "zip" : "grid") + " repeats " + std::to_string(spec.repeats) +
       " seed " + std::to_string(spec.seed) + "\n";
  for (const SweepVariant& v : spec.variants)
    s += "variant " + v.name + " " + v.tracker_yaml + "\n";
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a, 64 bit
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace armsim::sim
