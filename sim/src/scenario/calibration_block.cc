#include <yaml-cpp/yaml.h>

#include <string>

#include "scenario/blocks.h"
#include "sim/io/one_line.h"
#include "sim/metrics/metric_catalogue.h"
#include "sim/metrics/scoring.h"

namespace armsim::sim::scenario_blocks {
namespace fs = std::filesystem;

void ReadCalibration(MapReader& r, CalibrationConfig& c) {
  c.enabled = true;
  r.Get("solver", c.solver);
  if (r.Has("objective")) {
    std::string o;
    r.Get("objective", o);
    tracker::CalibObjective v{};
    r.Check(tracker::FromString(o, v), "objective",
            "unknown objective " + Quoted(o) + " (known: signed, abs, squared)");
    c.objective = v;
  }
  if (r.Has("parameterisation")) {
    std::string p;
    r.Get("parameterisation", p);
    tracker::CalibParameterisation v{};
    r.Check(tracker::FromString(p, v), "parameterisation",
            "unknown parameterisation " + Quoted(p) + " (known: full12, upper9)");
    c.parameterisation = v;
  }
  r.Get("imu", c.imu);
  r.Check(c.imu == "upper" || c.imu == "fore", "imu",
          "unknown imu " + Quoted(c.imu) + " (known: upper, fore)");
  r.Get("folds", c.folds);
  tracker::StaticDetectorParams& d = c.detector;
  r.Get("window_s", d.window_s);
  r.Get("acc_noise_mps2", d.acc_noise_mps2);
  r.Get("threshold_factor", d.threshold_factor);
  r.Get("gyr_noise_radps", d.gyr_noise_radps);
  r.Get("min_interval_s", d.min_interval_s);
  ValidateAt(r, [&] { c.Validate(); });
}

void ReadExpect(const Context& ctx, const YAML::Node& list, std::vector<Expectation>& out) {
  if (!list.IsSequence()) ctx.Fail(list, "expect", "expected a list of {metric, min, max}");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = "expect[" + std::to_string(i) + "]";
    MapReader r(ctx, list[i], key);
    Expectation e;
    e.where = ctx.Where(list[i], key);
    r.Get("metric", e.metric);
    if (r.Has("min")) {
      double v = 0.0;
      r.Get("min", v);
      e.min = v;
    }
    if (r.Has("max")) {
      double v = 0.0;
      r.Get("max", v);
      e.max = v;
    }
    r.Finish();  // a misspelt "max" should say so, not "needs min or max"
    if (!r.Has("metric")) r.Check(false, "metric", "required");
    r.Check(IsKnownMetric(e.metric), "metric",
            "unknown metric " + Quoted(e.metric) + " (see docs/metrics.md)");
    if (!e.min && !e.max) r.Check(false, "max", "an expectation needs min or max");
    out.push_back(e);
  }
}

}  // namespace armsim::sim::scenario_blocks
