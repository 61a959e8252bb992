#include "render/plot.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "render/canvas.h"
#include "render/ffmpeg.h"
#include "render/figure.h"
#include "render/frame_readout.h"
#include "render/gl_context.h"
#include "render/renderer.h"
#include "sim/model/mujoco_model.h"

namespace armsim::render {
namespace fs = std::filesystem;

const std::array<Table2Row, 6> kPaperTable2 = {{
    {"elbow", "x", 0.583, 0.552, 0.625},
    {"elbow", "y", 0.238, 1.377, 1.386},
    {"elbow", "z", 0.883, 0.736, 0.882},
    {"wrist", "x", 0.903, 1.639, 1.750},
    {"wrist", "y", 0.416, 1.415, 1.438},
    {"wrist", "z", 0.550, 0.471, 0.567},
}};

void PlotOptions::Validate() const {
  if (width < 200 || width > 4096) throw OptionError("--width must be within 200 … 4096 px");
  if (height < 200 || height > 4096) throw OptionError("--height must be within 200 … 4096 px");
}

namespace {

constexpr Rgb kAxisRgb[3] = {{0.85f, 0.20f, 0.15f}, {0.15f, 0.62f, 0.20f}, {0.15f, 0.35f, 0.85f}};
constexpr Rgb kRunRgb{0.05f, 0.60f, 0.75f};    // armsim: the ghost's cyan, darker for paper
constexpr Rgb kPaperRgb{0.42f, 0.42f, 0.46f};  // the paper: grey
constexpr Rgb kTruthRgb{0.85f, 0.35f, 0.15f};  // the true wrist trail's colour
constexpr Rgb kTargetRgb{0.30f, 0.30f, 0.30f};

float NiceSymmetricTop(const std::vector<std::vector<double>>& series) {
  double m = 0.0;
  for (const auto& s : series)
    for (double v : s)
      if (std::isfinite(v)) m = std::max(m, std::abs(v));
  if (m <= 0.0) return 1.0f;
  const double p = std::pow(10.0, std::floor(std::log10(m)));
  for (double c : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m <= c * p) return static_cast<float>(c * p);
  return static_cast<float>(10.0 * p);
}

/// printf format for tick labels at this step: enough decimals, no more.
const char* FormatForStep(double step) {
  if (step >= 1.0) return "%.0f";
  if (step >= 0.1) return "%.1f";
  if (step >= 0.01) return "%.2f";
  return "%.3f";
}

/// Round axis ranges and tick steps (and their label formats) for both axes.
void NiceAxes(mjvFigure& f, double x_lo, double x_hi, double y_lo, double y_hi) {
  const NiceAxis x = NiceRange(x_lo, x_hi, 6), y = NiceRange(y_lo, y_hi, 5);
  ApplyAxis(f, 0, x);
  ApplyAxis(f, 1, y);
  CopyLabel(f.xformat, FormatForStep(x.step));
  CopyLabel(f.yformat, FormatForStep(y.step));
}

double Metric(const RunData& run, const std::string& joint, const std::string& axis,
              const char* stat) {
  const nlohmann::json& m = run.metrics;
  const std::string key = "position." + joint + "." + axis + "." + stat;
  if (!m.contains("position") || !m["position"].contains(joint) ||
      !m["position"][joint].contains(axis) || !m["position"][joint][axis].contains(stat) ||
      !m["position"][joint][axis][stat].is_number()) {
    throw RunFolderError(run.dir + "/metrics.json: missing number '" + key + "'");
  }
  return m["position"][joint][axis][stat].get<double>();
}

std::string Cm(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, v < 0.01 ? "%.4f" : "%.3f", v);
  return buf;
}

void PositionErrorPlot(Canvas& c, const RunData& run, const std::string& path) {
  c.Clear();
  const EstimateTrack& est = run.estimates.front();
  const char* axis_name[3] = {"X (north/back)", "Y (east/left)", "Z (down)"};
  const int h = c.height() / 2;
  for (int j = 0; j < 2; ++j) {
    const bool wrist = j == 1;
    std::vector<std::vector<double>> err(3, std::vector<double>(run.size()));
    for (std::size_t i = 0; i < run.size(); ++i) {
      const Eigen::Vector3d d = wrist ? est.state[i].wrist_m - run.truth[i].wrist_m
                                      : est.state[i].elbow_m - run.truth[i].elbow_m;
      for (int a = 0; a < 3; ++a) err[a][i] = 100.0 * d[a];
    }
    auto f = MakeFigure();
    LightTheme(*f);
    f->flg_extend = 0;
    const float top = NiceSymmetricTop(err);
    NiceAxes(*f, run.t_s.front(), run.t_s.back(), -top, top);
    // (two spaces in a title split it into subplot titles: single spaces only)
    CopyLabel(f->title, std::string(wrist ? "wrist" : "elbow") +
                            " position error, estimate - truth (cm), NED axes - " +
                            run.scenario_name);
    CopyLabel(f->xlabel, "time (s)");
    for (int a = 0; a < 3; ++a) SetFigureLine(*f, a, run.t_s, err[a], axis_name[a], kAxisRgb[a]);
    mjr_figure({0, wrist ? 0 : h, c.width(), h}, f.get(), &c.con());
  }
  c.Save(path);
}

void OrientationErrorPlot(Canvas& c, const RunData& run, const std::string& path) {
  c.Clear();
  auto f = MakeFigure();
  LightTheme(*f);
  f->flg_extend = 0;
  double m = 0.0;
  for (const auto* s : {&run.err_upper_deg, &run.err_fore_deg})
    for (double v : *s)
      if (std::isfinite(v)) m = std::max(m, v);
  NiceAxes(*f, run.t_s.front(), run.t_s.back(), 0.0, m > 0.0 ? m : 1.0);
  CopyLabel(f->title, "orientation error per segment (deg) - " + run.scenario_name);
  CopyLabel(f->xlabel, "time (s)");
  SetFigureLine(*f, 0, run.t_s, run.err_upper_deg, "upper arm", {0.20f, 0.33f, 0.75f});
  SetFigureLine(*f, 1, run.t_s, run.err_fore_deg, "forearm", {0.85f, 0.35f, 0.15f});
  mjr_figure(c.full(), f.get(), &c.con());
  c.Save(path);
}

void Table2Plot(Canvas& c, const RunData& run, bool paper, const std::string& path) {
  c.Clear();
  const mjrContext& con = c.con();
  const int W = c.width(), H = c.height();
  const int row_h = con.charHeight * 8 / 5;
  const int ncol = paper ? 8 : 5;
  const int margin = W / 20;
  const int col_w = (W - 2 * margin) / ncol;
  const std::array<float, 4> none{0, 0, 0, 0}, head{0.88f, 0.90f, 0.93f, 1.0f},
      band{0.96f, 0.97f, 0.98f, 1.0f}, white{1, 1, 1, 1};
  const int title_h = con.charHeight * 3;  // the big font is about twice the normal one
  int y = H - margin / 2 - title_h;
  c.Label({margin, y, W - 2 * margin, title_h},
          "Table 2: joint position error (cm) - " + run.scenario_name, none, kInk, mjFONT_BIG);
  y -= row_h + row_h / 4;
  // two header rows: group, then column
  const std::vector<std::string> cols =
      paper ? std::vector<std::string>{"joint", "axis", "mean |e|", "std",
                                       "RMS",   "mean", "std",      "RMS"}
            : std::vector<std::string>{"joint", "axis", "mean |e|", "std", "RMS"};
  c.Label({margin + 2 * col_w, y, 3 * col_w, row_h}, "armsim (this run)", head, kInk);
  if (paper) c.Label({margin + 5 * col_w, y, 3 * col_w, row_h}, "paper (Table 2)", head, kInk);
  y -= row_h;
  for (int k = 0; k < ncol; ++k) c.Label({margin + k * col_w, y, col_w, row_h}, cols[k], head);
  std::vector<double> run_rms, paper_rms;
  for (std::size_t r = 0; r < kPaperTable2.size(); ++r) {
    const Table2Row& p = kPaperTable2[r];
    y -= row_h;
    const auto& bg = r % 2 ? band : white;
    const double mean = Metric(run, p.joint, p.axis, "mean_abs_cm");
    const double sd = Metric(run, p.joint, p.axis, "std_cm");
    const double rms = Metric(run, p.joint, p.axis, "rms_cm");
    run_rms.push_back(rms);
    paper_rms.push_back(p.rms_cm);
    std::string axis(p.axis);
    for (char& ch : axis) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    const std::vector<std::string> cells = {p.joint, axis,          Cm(mean),     Cm(sd),
                                            Cm(rms), Cm(p.mean_cm), Cm(p.std_cm), Cm(p.rms_cm)};
    for (int k = 0; k < ncol; ++k) {
      c.Label({margin + k * col_w, y, col_w, row_h}, cells[k], bg, k >= 5 ? kPaperRgb : kInk);
    }
  }
  // RMS per axis as bars: this run beside the paper
  y -= row_h;
  const int fig_h = y - margin / 2;
  if (fig_h > 3 * row_h) {
    auto f = MakeFigure();
    LightTheme(*f);
    f->flg_barplot = 1;
    f->flg_extend = 1;
    f->flg_ticklabel[0] = 0;
    f->gridsize[0] = 2;
    f->linewidth = static_cast<float>(std::max(6, col_w / 6));
    f->range[0][0] = 0.4f;
    f->range[0][1] = 6.6f;
    double top = 0.0;
    for (double v : run_rms) top = std::max(top, v);
    if (paper)
      for (double v : paper_rms) top = std::max(top, v);
    const NiceAxis ya = NiceRange(0.0, top > 0.0 ? top * 1.05 : 1.0, 4);
    ApplyAxis(*f, 1, ya);
    f->flg_extend = 0;
    CopyLabel(f->title, paper ? "RMS error per axis (cm): this run vs. the paper"
                              : "RMS error per axis (cm)");
    CopyLabel(f->yformat, FormatForStep(ya.step));
    std::vector<double> xs, ys, xp, yp;
    const double off = paper ? 0.17 : 0.0;
    for (std::size_t r = 0; r < run_rms.size(); ++r) {
      xs.insert(xs.end(), {r + 1.0 - off, r + 1.0 - off});
      ys.insert(ys.end(), {0.0, run_rms[r]});
      xp.insert(xp.end(), {r + 1.0 + off, r + 1.0 + off});
      yp.insert(yp.end(), {0.0, paper_rms[r]});
    }
    SetFigureLine(*f, 0, xs, ys, "this run", kRunRgb);
    if (paper) SetFigureLine(*f, 1, xp, yp, "paper", kPaperRgb);
    const mjrRect fr{margin, margin / 2 + row_h, W - 2 * margin, fig_h - row_h};
    mjr_figure(fr, f.get(), &con);
    // category labels under the bars, where the figure put its x axis
    const int x0 = f->xaxispixel[0], x1 = f->xaxispixel[1];
    for (std::size_t r = 0; r < kPaperTable2.size(); ++r) {
      const double u = (r + 1.0 - f->xaxisdata[0]) / (f->xaxisdata[1] - f->xaxisdata[0]);
      const int cx = x0 + static_cast<int>(u * (x1 - x0));
      std::string axis(kPaperTable2[r].axis);
      for (char& ch : axis) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      c.Label({cx - col_w / 2, margin / 2, col_w, row_h},
              std::string(kPaperTable2[r].joint) + " " + axis, none);
    }
  }
  c.Save(path);
}

void WristPathPlot(Canvas& c, const RunData& run, const std::string& path) {
  c.Clear();
  // seen from above: to the person's right → (= −east), forward ↑ (= −north), cm
  const auto plane = [](const Eigen::Vector3d& ned) {
    return Eigen::Vector2d(-100.0 * ned.y(), -100.0 * ned.x());
  };
  std::vector<double> tx, ty, ex, ey;
  for (std::size_t i = 0; i < run.size(); ++i) {
    const Eigen::Vector2d a = plane(run.truth[i].wrist_m);
    const Eigen::Vector2d b = plane(run.estimates.front().state[i].wrist_m);
    tx.push_back(a.x()), ty.push_back(a.y()), ex.push_back(b.x()), ey.push_back(b.y());
  }
  const ScenarioInfo info = ResolveScenario(run);
  std::vector<double> gx, gy;
  for (const Eigen::Vector3d& p : info.target_from_shoulder_m) {  // person frame: x fwd, y left
    gx.push_back(-100.0 * p.y());
    gy.push_back(100.0 * p.x());
  }
  if (!gx.empty()) gx.push_back(gx.front()), gy.push_back(gy.front());
  double lo_x = 1e9, hi_x = -1e9, lo_y = 1e9, hi_y = -1e9;
  for (const auto* xs : {&tx, &ex, &gx})
    for (double v : *xs)
      if (std::isfinite(v)) lo_x = std::min(lo_x, v), hi_x = std::max(hi_x, v);
  for (const auto* ys : {&ty, &ey, &gy})
    for (double v : *ys)
      if (std::isfinite(v)) lo_y = std::min(lo_y, v), hi_y = std::max(hi_y, v);
  // equal scales: the same tick step and count on both axes, around the data's middle
  const double span = std::max({hi_x - lo_x, hi_y - lo_y, 1.0}) * 1.1;
  const double step = NiceRange(0.0, span, 6).step;
  const int k = static_cast<int>(std::ceil(span / step));
  const double x0 = std::floor((0.5 * (lo_x + hi_x) - 0.5 * k * step) / step) * step;
  const double y0 = std::floor((0.5 * (lo_y + hi_y) - 0.5 * k * step) / step) * step;
  auto f = MakeFigure();
  LightTheme(*f);
  f->flg_extend = 0;
  ApplyAxis(*f, 0, {x0, x0 + (k + 1) * step, step, k + 2});
  ApplyAxis(*f, 1, {y0, y0 + (k + 1) * step, step, k + 2});
  CopyLabel(f->xformat, FormatForStep(step));
  CopyLabel(f->yformat, FormatForStep(step));
  CopyLabel(f->title, "wrist seen from above (cm): forward up, the person's right to the right");
  CopyLabel(f->xlabel, "cm from the shoulder");
  // mjr_figure draws line 0 last (on top): the estimate, then the truth, then the target
  int line = 0;
  SetFigureLine(*f, line++, ex, ey, run.estimates.front().label, kRunRgb);
  SetFigureLine(*f, line++, tx, ty, "truth", kTruthRgb);
  if (!gx.empty()) SetFigureLine(*f, line++, gx, gy, "target path", kTargetRgb);
  // square plot area, centred
  const int side = std::min(c.width(), c.height());
  mjr_figure({(c.width() - side) / 2, 0, side, side}, f.get(), &c.con());
  c.Save(path);
}

}  // namespace

std::vector<std::string> WritePlots(const RunData& run, const std::string& out_dir,
                                    const PlotOptions& options) {
  options.Validate();
  if (run.size() == 0) throw RunFolderError(run.dir + "/timeseries.csv: no samples");
  // check metrics before drawing anything
  for (const Table2Row& r : kPaperTable2)
    for (const char* stat : {"mean_abs_cm", "std_cm", "rms_cm"}) Metric(run, r.joint, r.axis, stat);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw OutputError(out_dir + ": cannot create the plot folder: " + ec.message());

  Canvas c(options.width, options.height);
  std::vector<std::string> written;
  const auto out = [&](const char* name) { return (fs::path(out_dir) / name).string(); };
  PositionErrorPlot(c, run, out("position_error.png"));
  written.push_back(out("position_error.png"));
  OrientationErrorPlot(c, run, out("orientation_error.png"));
  written.push_back(out("orientation_error.png"));
  Table2Plot(c, run, options.paper, out("table2.png"));
  written.push_back(out("table2.png"));
  WristPathPlot(c, run, out("wrist_path.png"));
  written.push_back(out("wrist_path.png"));
  return written;
}

}  // namespace armsim::render
