// armsim_calib_table: the accuracy table of docs/calibration.md. For each solver × objective ×
// parameterisation, over `seeds` synthetic trials (tests/tracker/calib_synthetic.h: ADXL345-like
// K and b, poses on a Fibonacci sphere, σ per axis on each pose average), prints the median and
// worst held-out std relative to the floor, the median and worst tilt error, the median time and
// the termination reasons.
//
// usage: armsim_calib_table [seeds=20] [poses=30] [sigma_g=0.01]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "calib_synthetic.h"
#include "tracker/calib_solvers.h"

namespace {

using namespace armsim::tracker;
using Solve = std::function<CalibrationResult(const std::vector<Eigen::Vector3d>&, std::uint64_t)>;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 20;
  const int poses = argc > 2 ? std::atoi(argv[2]) : 30;
  const double sigma_g = argc > 3 ? std::atof(argv[3]) : 0.01;
  struct Row {
    std::string solver;
    CalibObjective objective;
    CalibParameterisation p;
    Solve solve;
  };
  std::vector<Row> rows;
  rows.push_back({"linear", CalibObjective::kSquared, CalibParameterisation::kUpper9,
                  [](const auto& x, std::uint64_t) { return FitEllipsoidLinear(x); }});
  for (CalibParameterisation p : {CalibParameterisation::kUpper9, CalibParameterisation::kFull12}) {
    LmParams lm;
    lm.parameterisation = p;
    rows.push_back({"lm", CalibObjective::kSquared, p,
                    [lm](const auto& x, std::uint64_t s) { return FitLm(x, lm, s); }});
  }
  for (CalibObjective o :
       {CalibObjective::kSquared, CalibObjective::kAbs, CalibObjective::kSigned}) {
    for (CalibParameterisation p :
         {CalibParameterisation::kUpper9, CalibParameterisation::kFull12}) {
      AcorParams acor;
      acor.parameterisation = p;
      acor.objective = o;
      rows.push_back(
          {"acor", o, p, [acor](const auto& x, std::uint64_t s) { return FitAcor(x, acor, s); }});
    }
  }
  for (CalibObjective o :
       {CalibObjective::kAbs, CalibObjective::kSquared, CalibObjective::kSigned}) {
    for (CalibParameterisation p :
         {CalibParameterisation::kFull12, CalibParameterisation::kUpper9}) {
      AcoPaperParams aco;
      aco.parameterisation = p;
      aco.objective = o;
      rows.push_back({"aco_paper", o, p,
                      [aco](const auto& x, std::uint64_t s) { return FitAcoPaper(x, aco, s); }});
    }
  }

  std::printf("seeds %d, poses %d, sigma %.4g g per axis per pose average; held-out 300 poses\n",
              seeds, poses, sigma_g);
  std::printf(
      "expected held-out ratio of an exact 9-parameter least-squares fit: sqrt(1 + 9/N) = "
      "%.3f\n\n",
      std::sqrt(1.0 + 9.0 / poses));
  std::printf(
      "| solver | objective | param | std/floor median | std/floor worst | tilt median (deg) | "
      "tilt worst (deg) | in-sample mean/std (g) | time median (ms) | evaluations median | "
      "termination |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<calib_synthetic::Trial> trials;
  for (int s = 1; s <= seeds; ++s) {
    trials.push_back(calib_synthetic::MakeTrial(static_cast<std::uint64_t>(s), poses, sigma_g));
  }
  for (const Row& row : rows) {
    std::vector<double> ratio, tilt, ms, evals, fit_mean, fit_std;
    std::map<std::string, int> reasons;
    for (int s = 1; s <= seeds; ++s) {
      const auto& t = trials[static_cast<std::size_t>(s - 1)];
      const auto t0 = std::chrono::steady_clock::now();
      const CalibrationResult r = row.solve(t.fit_poses_g, static_cast<std::uint64_t>(s));
      const auto t1 = std::chrono::steady_clock::now();
      ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      ++reasons[ToString(r.status)];
      if (r.status == CalibStatus::kIllConditioned) continue;
      ratio.push_back(ComputeMagnitudeStats(t.held_out_g, r.calibration).std / t.floor_std_g);
      tilt.push_back(calib_synthetic::TiltError_rad(r.calibration, t.truth) * 180.0 / M_PI);
      evals.push_back(static_cast<double>(r.evaluations));
      const MagnitudeStats in = ComputeMagnitudeStats(t.fit_poses_g, r.calibration);
      fit_mean.push_back(in.mean);
      fit_std.push_back(in.std);
    }
    std::string why;
    for (const auto& [k, v] : reasons)
      why += (why.empty() ? "" : ", ") + k + " " + std::to_string(v);
    if (ratio.empty()) {
      std::printf("| %s | %s | %s | – | – | – | – | – | %.2f | – | %s |\n", row.solver.c_str(),
                  ToString(row.objective), ToString(row.p), Median(ms), why.c_str());
      continue;
    }
    std::printf("| %s | %s | %s | %.3f | %.3f | %.3f | %.3f | %.4f / %.4f | %.2f | %.0f | %s |\n",
                row.solver.c_str(), ToString(row.objective), ToString(row.p), Median(ratio),
                *std::max_element(ratio.begin(), ratio.end()), Median(tilt),
                *std::max_element(tilt.begin(), tilt.end()), Median(fit_mean), Median(fit_std),
                Median(ms), Median(evals), why.c_str());
  }
  // the raw sensor, for the paper's Table 1 comparison
  std::vector<double> raw_mean, raw_std;
  for (const auto& t : trials) {
    const MagnitudeStats m = ComputeMagnitudeStats(t.fit_poses_g);
    raw_mean.push_back(m.mean);
    raw_std.push_back(m.std);
  }
  std::printf("\nraw (uncalibrated) |a| of the fit poses: median mean %.4f g, median std %.4f g\n",
              Median(raw_mean), Median(raw_std));
  return 0;
}
