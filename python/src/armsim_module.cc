// _armsim: the C++ side of the Python module `armsim` (python/armsim/__init__.py wraps it; the
// user-facing API and its documentation are there and in docs/python.md).
//
// Tables cross the boundary as raw float64 bytes plus column names, so that this extension needs
// numpy only where numpy arrays come in (track, filter); the Python side views the bytes as
// numpy structured arrays. Every long call releases the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "sim/io/errors.h"
#include "sim/io/imu_csv.h"
#include "sim/io/json.h"
#include "sim/model/frames.h"
#include "sim/run/provenance.h"
#include "sim/run/run.h"
#include "sim/run/run_columns.h"
#include "sim/scenario/scenario.h"
#include "sim/track/arm_recording.h"
#include "tracker/arm_pipeline.h"
#include "tracker/euler_kf.h"
#include "tracker/imu_sample.h"
#include "tracker/quat_filter.h"
#include "tracker/quat_smoother.h"
#include "tracker/variants.h"

namespace py = pybind11;
using namespace armsim;

namespace {

py::bytes Bytes(const std::vector<double>& v) {
  return py::bytes(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
}

// A table for the Python side: {"columns": [...], "rows": N, "data": bytes (row-major float64)}.
py::dict Table(const std::vector<std::string>& columns, const std::vector<double>& values) {
  py::dict t;
  t["columns"] = columns;
  t["rows"] = columns.empty() ? 0 : values.size() / columns.size();
  t["data"] = Bytes(values);
  return t;
}

py::dict ImuTable(const std::vector<tracker::ImuSample>& samples) {
  std::vector<double> v;
  v.reserve(samples.size() * sim::ImuColumns().size());
  for (const auto& s : samples) sim::AppendImuValues(s, v);
  return Table(sim::ImuColumns(), v);
}

py::dict RunScenarioForPython(const std::string& path, std::optional<std::uint64_t> seed,
                              const std::vector<std::string>& overrides,
                              const std::optional<std::string>& out) {
  sim::RunResult r;
  std::vector<double> ts;
  {
    py::gil_scoped_release release;
    const sim::Scenario sc = sim::LoadScenario(path, overrides);
    r = sim::RunScenario(sc, seed);
    if (out) sim::WriteRunOutputs(r, *out);
    ts.reserve(r.truth.size() * sim::TimeseriesColumns().size());
    for (std::size_t i = 0; i < r.truth.size(); ++i)
      sim::AppendTimeseriesValues(r.truth[i], r.estimate[i], ts);
  }
  py::dict d;
  d["name"] = r.scenario.name;
  d["scenario"] = r.scenario.file;
  d["seed"] = r.seed;
  d["metrics_json"] = sim::DumpJson(r.metrics);
  d["failures"] = r.failures;
  d["warnings"] = r.warnings;
  d["timeseries"] = Table(sim::TimeseriesColumns(), ts);
  d["upper"] = ImuTable(r.upper);
  d["fore"] = ImuTable(r.fore);
  return d;
}

// An N×3 array of float64 (numpy converts lists and other dtypes).
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The samples of one IMU from its columns; `name` names it in errors. Times must be finite and
// strictly increasing. Without `mag` the field reads 0 (only a filter that ignores it runs).
std::vector<tracker::ImuSample> Samples(const std::string& name, const Array& t, const Array& gyr,
                                        const Array& acc, const std::optional<Array>& mag) {
  if (t.ndim() != 1) throw std::invalid_argument(name + ".t_s: must be 1-D");
  const py::ssize_t n = t.shape(0);
  auto check3 = [&](const Array& a, const char* what) {
    if (a.ndim() != 2 || a.shape(0) != n || a.shape(1) != 3)
      throw std::invalid_argument(name + "." + what + ": must be N x 3 with N = " +
                                  std::to_string(n) + " (the times' length)");
  };
  check3(gyr, "gyr");
  check3(acc, "acc");
  if (mag) check3(*mag, "mag");
  if (n < 2) throw std::invalid_argument(name + ": needs at least 2 samples");
  std::vector<tracker::ImuSample> s(static_cast<std::size_t>(n));
  auto tv = t.unchecked<1>();
  auto gv = gyr.unchecked<2>(), av = acc.unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    tracker::ImuSample& x = s[static_cast<std::size_t>(i)];
    x.t_s = tv(i);
    if (!std::isfinite(x.t_s) || (i > 0 && !(x.t_s > tv(i - 1))))
      throw std::invalid_argument(name + ".t_s[" + std::to_string(i) +
                                  "]: times must be finite and strictly increasing");
    for (int k = 0; k < 3; ++k) {
      x.gyr_radps[k] = gv(i, k), x.acc_mps2[k] = av(i, k);
      x.mag_uT[k] = mag ? mag->unchecked<2>()(i, k) : 0.0;  // no magnetometer: unused
    }
  }
  return s;
}

// The rad/s and m/s² checks armsim track runs on a file (deg/s gyro, accelerometer in g).
void CheckUnits(const std::string& name, const std::vector<tracker::ImuSample>& s) {
  sim::ImuCsvReport report;
  report.lines.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) report.lines[i] = static_cast<std::uint32_t>(i);
  try {
    sim::CheckImuUnits(name, s, report);  // a message's "name:K" is row K
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
}

tracker::GyroSamples GyroSamplesOf(const std::string& name) {
  tracker::GyroSamples g;
  if (!tracker::GyroSamplesFromString(name, g))
    throw std::invalid_argument("gyro_samples " + name +
                                ": unknown (known: interval_mean, instantaneous)");
  return g;
}

py::dict TrackArmForPython(const Array& tu, const Array& gu, const Array& au, const Array& mu,
                           const Array& tf, const Array& gf, const Array& af, const Array& mf,
                           const std::string& variant, double upper_length_m, double fore_length_m,
                           const std::string& gyro_samples) {
  std::optional<tracker::ArmTrackerParams> params = tracker::ArmTrackerVariant(variant);
  if (!params)
    throw std::invalid_argument("variant " + variant +
                                ": unknown (known: " + tracker::ArmTrackerVariantList() + ")");
  for (double len : {upper_length_m, fore_length_m})
    if (!(std::isfinite(len) && len > 0.0 && len <= 2.0))
      throw std::invalid_argument("segment lengths must be in (0, 2] m");
  params->geometry.upper_length_m = upper_length_m;
  params->geometry.fore_length_m = fore_length_m;
  const tracker::GyroSamples samples = GyroSamplesOf(gyro_samples);
  for (tracker::SegmentFilterParams* seg : {&params->upper, &params->fore})
    if (auto* q = std::get_if<tracker::QuatFilterParams>(seg)) q->gyro_samples = samples;
  std::vector<tracker::ImuSample> upper = Samples("upper", tu, gu, au, mu);
  std::vector<tracker::ImuSample> fore = Samples("fore", tf, gf, af, mf);
  std::vector<double> v;
  {
    py::gil_scoped_release release;
    CheckUnits("upper", upper);
    CheckUnits("fore", fore);
    const std::vector<tracker::ArmEstimate> est = tracker::TrackArm(upper, fore, *params);
    v.reserve(est.size() * sim::ArmColumns().size());
    for (const auto& e : est) sim::AppendArmValues(e, v);
  }
  return Table(sim::ArmColumns(), v);
}

// rows t_s, qw, qx, qy, qz (w ≥ 0) from sensor → NED per sample (NaN: no estimate)
std::vector<double> QuatRows(const std::vector<tracker::ImuSample>& s,
                             const std::vector<Eigen::Quaterniond>& q_ned, bool enu) {
  std::vector<double> q;
  q.reserve(s.size() * 5);
  for (std::size_t i = 0; i < s.size(); ++i) {
    q.push_back(s[i].t_s);
    Eigen::Quaterniond r = q_ned[i];
    if (enu && !std::isnan(r.w())) r = sim::QuatEnuFromNed() * r;
    const double sign = r.w() < 0.0 ? -1.0 : 1.0;
    for (double c : {r.w(), r.x(), r.y(), r.z()}) q.push_back(sign * c);
  }
  return q;
}

template <class Filter>
std::vector<Eigen::Quaterniond> RunFilter(Filter filter, const std::vector<tracker::ImuSample>& s) {
  const double nan = std::nan("");
  std::vector<Eigen::Quaterniond> q;
  q.reserve(s.size());
  for (const auto& x : s) {
    filter.Update(x);
    q.push_back(filter.state().initialised ? filter.q_world_sensor()
                                           : Eigen::Quaterniond(nan, nan, nan, nan));
  }
  return q;
}

py::dict FilterForPython(const Array& t, const Array& gyr, const Array& acc,
                         const std::optional<Array>& mag, const std::string& filter, bool enu,
                         const std::string& gyro_samples, bool offline,
                         const std::string& offline_heading) {
  const tracker::GyroSamples samples_kind = GyroSamplesOf(gyro_samples);
  std::vector<tracker::ImuSample> s = Samples("imu", t, gyr, acc, mag);
  if (filter != "quat" && filter != "euler" && filter != "euler_paper")
    throw std::invalid_argument("filter " + filter + ": unknown (known: quat, euler, euler_paper)");
  if (!mag && filter != "quat")
    throw std::invalid_argument("filter " + filter + ": needs mag (only quat runs without one)");
  if (offline && filter != "quat")
    throw std::invalid_argument("offline smooths the quat filter; filter " + filter +
                                " has no offline form");
  tracker::OfflineHeading heading = tracker::OfflineHeading::kForward;
  if (!tracker::OfflineHeadingFromString(offline_heading, heading)) {
    throw std::invalid_argument("offline_heading " + offline_heading +
                                ": unknown (known: forward, smoothed)");
  }
  std::vector<Eigen::Quaterniond> q;
  {
    py::gil_scoped_release release;
    CheckUnits("imu", s);
    if (filter == "quat") {
      tracker::QuatFilterParams p;
      p.use_mag = mag.has_value();
      p.gyro_samples = samples_kind;
      q = offline ? tracker::SmoothOrientation(p, s, heading)
                  : RunFilter(tracker::QuatFilter(p), s);
    } else {
      tracker::EulerKfParams p;
      if (filter == "euler_paper") {
        p.heading = tracker::HeadingMode::kPaper;
        p.integration = tracker::GyroIntegration::kFirstOrder;
      }
      q = RunFilter(tracker::EulerKf(p), s);
    }
  }
  return Table({"t_s", "qw", "qx", "qy", "qz"}, QuatRows(s, q, enu));
}

}  // namespace

PYBIND11_MODULE(_armsim, m) {
  m.doc() = "armsim's C++ core; use the armsim package (python/armsim) instead.";
  m.attr("__version__") = sim::ArmsimVersion();
  m.attr("git_describe") = sim::ArmsimGitDescribe();
  // metrics.json's command_line: the Python process's (sys.argv, after the interpreter)
  {
    std::vector<std::string> argv = {"python3"};
    py::object sys_argv = py::module_::import("sys").attr("argv");
    for (py::handle a : sys_argv) argv.push_back(py::str(a));
    std::vector<const char*> c;
    for (const std::string& a : argv) c.push_back(a.c_str());
    sim::RecordCommandLine(static_cast<int>(c.size()), c.data());
  }

  // Bad input is a ValueError (scenario, file and array errors name what is wrong, as the CLI's
  // one-line messages do); a failed write an OSError.
  static py::exception<sim::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<sim::ScenarioError> scenario_error(m, "ScenarioError", input_error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const sim::ScenarioError& e) {
      PyErr_SetString(scenario_error.ptr(), e.what());
    } catch (const sim::InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const sim::OutputError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const std::invalid_argument& e) {  // arrays and parameters the library refuses
      PyErr_SetString(input_error.ptr(), e.what());
    }
  });

  m.def("run", &RunScenarioForPython, py::arg("path"), py::arg("seed") = py::none(),
        py::arg("overrides") = std::vector<std::string>{}, py::arg("out") = py::none());
  m.def("track_arm", &TrackArmForPython, py::arg("t_upper"), py::arg("gyr_upper"),
        py::arg("acc_upper"), py::arg("mag_upper"), py::arg("t_fore"), py::arg("gyr_fore"),
        py::arg("acc_fore"), py::arg("mag_fore"), py::arg("variant"), py::arg("upper_length_m"),
        py::arg("fore_length_m"), py::arg("gyro_samples"));
  m.def("filter", &FilterForPython, py::arg("t"), py::arg("gyr"), py::arg("acc"),
        py::arg("mag").none(true), py::arg("filter"), py::arg("enu"), py::arg("gyro_samples"),
        py::arg("offline"), py::arg("offline_heading"));
  m.def("imu_columns", [] { return sim::ImuColumns(); });
  m.def("timeseries_columns", [] { return sim::TimeseriesColumns(); });
  m.def("arm_columns", [] { return sim::ArmColumns(); });
  m.def("arm_variants", [] { return tracker::ArmTrackerVariantNames(); });
}
