#include "sim/motion/motion_builder.h"

#include <cmath>
#include <cstdio>

#include "sim/io/errors.h"
#include "sim/io/one_line.h"
#include "sim/model/arm_ik.h"
#include "tracker/rotation.h"

namespace armsim::sim {
namespace {

using tracker::kPi;
constexpr double kRad = kPi / 180.0;

std::string Fmt(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

/// Applies named joint angles (deg) onto q (rad), checking each against the model's range.
void ApplyJoints(const mjModel* m, const ArmModel& arm, const JointAnglesDeg& joints,
                 Eigen::VectorXd& q, const std::string& where) {
  for (const auto& [name, deg] : joints) {
    const int j = ArmModel::JointIndex(name);
    if (j < 0) throw MotionError(where + ": unknown joint " + Quoted(name));
    const int id = arm.jnt_id[j];
    const double lo = m->jnt_range[2 * id], hi = m->jnt_range[2 * id + 1];
    const double rad = deg * kRad;
    if (m->jnt_limited[id] && (rad < lo - 1e-12 || rad > hi + 1e-12))
      throw MotionError(where + ": joint " + Quoted(name) + " " +
                        Fmt("%g° is outside its range %.1f…%.1f°", deg, lo / kRad, hi / kRad));
    q[j] = rad;
  }
}

Eigen::VectorXd ModelRestPose(const mjModel* m, const ArmModel& arm) {
  Eigen::VectorXd q(kArmDof);
  for (int j = 0; j < kArmDof; ++j) q[j] = m->qpos0[arm.qpos_adr[j]];
  return q;
}

std::unique_ptr<Motion> Build(const mjModel* m, const KeyframesMotionSpec& spec) {
  ArmModel arm(m);
  if (spec.keyframes.empty()) throw MotionError("keyframes: at least one keyframe is needed");
  std::vector<Waypoint> wps;
  Eigen::VectorXd q = ModelRestPose(m, arm);
  double t = 0.0;
  for (std::size_t i = 0; i < spec.keyframes.size(); ++i) {
    const KeyframeSpec& k = spec.keyframes[i];
    ApplyJoints(m, arm, k.joints_deg, q, "keyframes[" + std::to_string(i) + "]");
    if (i > 0) t += k.move_s;
    wps.push_back({t, q});
    if (k.hold_s > 0.0) {
      t += k.hold_s;
      wps.push_back({t, q});
    }
  }
  if (wps.size() == 1) wps.push_back({1.0, q});  // a single pose: hold it for one second
  return std::make_unique<MinimumJerkMotion>(std::move(wps));
}

std::unique_ptr<Motion> Build(const mjModel* m, const ElbowCyclesMotionSpec& spec) {
  ArmModel arm(m);
  Eigen::VectorXd lo = ModelRestPose(m, arm);
  ApplyJoints(m, arm, spec.posture_deg, lo, "elbow_cycles.posture_deg");
  Eigen::VectorXd hi = lo;
  ApplyJoints(m, arm, {{"elbow_flexion", spec.flexion_min_deg}}, lo,
              "elbow_cycles.flexion_min_deg");
  ApplyJoints(m, arm, {{"elbow_flexion", spec.flexion_max_deg}}, hi,
              "elbow_cycles.flexion_max_deg");
  std::vector<Waypoint> wps;
  double t = 0.0;
  wps.push_back({t, lo});
  if (spec.hold_start_s > 0.0) wps.push_back({t += spec.hold_start_s, lo});
  for (int c = 0; c < spec.count; ++c) {
    wps.push_back({t += 0.5 * spec.period_s, hi});
    wps.push_back({t += 0.5 * spec.period_s, lo});
  }
  if (spec.hold_end_s > 0.0) wps.push_back({t += spec.hold_end_s, lo});
  return std::make_unique<MinimumJerkMotion>(std::move(wps));
}

std::unique_ptr<Motion> Build(const mjModel* m, const WristPathMotionSpec& spec) {
  if (spec.path != "square") throw MotionError("wrist_path: unknown path " + Quoted(spec.path));
  ArmIk ik(m);
  const double moving_s = spec.laps * spec.lap_time_s + spec.ramp_s;
  // a run is held to far fewer (sim/scenario/run_size.h); this keeps the count an int
  if (!(IkKnotCount(spec) <= 1e9))
    throw MotionError("wrist_path: " + FormatNumber(IkKnotCount(spec), "%.3g") +
                      " IK knots (laps × lap_time_s × ik_rate_hz): too many to solve");
  const int n = static_cast<int>(IkKnotCount(spec));
  const double dt = moving_s / (n - 1);
  std::vector<Eigen::VectorXd> knots;
  knots.reserve(n);
  // a mid-range start so the first solve converges from afar; later knots warm-start
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kArmDof);
  q[kShoulderFlexion] = 45.0 * kRad;
  q[kElbowFlexion] = 90.0 * kRad;
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    const double s = SquarePathDistance(spec, t);
    const IkTarget target{SquarePathPoint(spec, s), spec.swivel_deg * kRad,
                          spec.carrying_deg * kRad, spec.pronation_deg * kRad};
    if (auto err = ik.Solve(target, q)) {
      throw MotionError(Fmt("wrist_path unreachable at t = %.2f s (path %.3f m along): ",
                            spec.hold_start_s + t, s) +
                        *err);
    }
    knots.push_back(q);
  }
  return std::make_unique<SplineMotion>(std::move(knots), dt, spec.hold_start_s, spec.hold_end_s);
}

}  // namespace

double SquarePathLength(const WristPathMotionSpec& spec) {
  const double r = spec.corner_radius_m;
  return 4.0 * (spec.side_m - 2.0 * r) + 2.0 * kPi * r;
}

Eigen::Vector3d SquarePathPoint(const WristPathMotionSpec& spec, double s_m) {
  const double len = SquarePathLength(spec);
  double s = std::fmod(s_m, len);
  if (s < 0.0) s += len;
  const double h = 0.5 * spec.side_m, r = spec.corner_radius_m, a = h - r;
  // counter-clockwise from above, from the middle of the near side (−x): first along −y.
  // Four straight+corner pairs; pair k is the near side rotated by k·90° about z.
  double x = 0.0, y = 0.0;
  auto rot = [](double px, double py, int k, double& ox, double& oy) {
    // rotate by k·90° counter-clockwise: near side (−x) → right side (−y) → far (+x) → left (+y)
    static const int c[4] = {1, 0, -1, 0}, sn[4] = {0, 1, 0, -1};
    ox = c[k] * px - sn[k] * py;
    oy = sn[k] * px + c[k] * py;
  };
  // the first half-side is split: start at (−h, 0), run to (−h, −a); then corner, and so on.
  double left = s;
  bool done = false;
  for (int k = 0; k < 4 && !done; ++k) {
    const double straight = (k == 0) ? a : 2.0 * a;
    const double y0 = (k == 0) ? 0.0 : a;  // straight runs from (−h, y0) to (−h, −a) in pair frame
    if (left <= straight) {
      rot(-h, y0 - left, k, x, y);
      done = true;
      break;
    }
    left -= straight;
    const double arc = 0.5 * kPi * r;
    if (left <= arc) {
      const double ang = kPi + left / r;  // corner centre (−a, −a), from angle π toward 3π/2
      rot(-a + r * std::cos(ang), -a + r * std::sin(ang), k, x, y);
      done = true;
      break;
    }
    left -= arc;
  }
  if (!done) rot(-h, a - left, 0, x, y);  // last half of the near side, back to the start
  if (spec.clockwise) y = -y;
  return spec.center_m + Eigen::Vector3d(x, y, 0.0);
}

double SquarePathDistance(const WristPathMotionSpec& spec, double t_s) {
  const double v = SquarePathLength(spec) / spec.lap_time_s;
  const double total = spec.laps * SquarePathLength(spec);
  const double ramp = spec.ramp_s;
  const double moving = spec.laps * spec.lap_time_s + ramp;
  // ∫ of the minimum-jerk blend: 2.5τ⁴ − 3τ⁵ + τ⁶ (= ½ at τ = 1)
  auto g = [](double tau) {
    const double t4 = tau * tau * tau * tau;
    return t4 * (2.5 - 3.0 * tau + tau * tau);
  };
  if (t_s <= 0.0) return 0.0;
  if (t_s >= moving) return total;
  if (ramp > 0.0 && t_s < ramp) return v * ramp * g(t_s / ramp);
  if (ramp > 0.0 && t_s > moving - ramp) return total - v * ramp * g((moving - t_s) / ramp);
  return v * (0.5 * ramp) + v * (t_s - ramp);
}

namespace {

/// The window of the file a joint_angles spec plays: sample indices [first, last].
std::pair<std::size_t, std::size_t> Window(const JointAnglesMotionSpec& spec) {
  try {
    return JointAngleWindow(*spec.track, spec.start_s, spec.end_s);
  } catch (const InputError& e) {
    throw MotionError(std::string("joint_angles: ") + e.what());
  }
}

/// The knots (rad) of the window [first, last], every joint in range: a sample beyond a joint's
/// range by at most clamp_tolerance_deg is moved onto it (and counted in `clamps`), by more it is
/// refused. `knots` null: only counted (metrics.json's clamping block, without a second copy).
void WindowKnots(const mjModel* m, const JointAnglesMotionSpec& spec, std::size_t first,
                 std::size_t last, std::array<JointClamp, kArmDof>& clamps,
                 std::vector<Eigen::VectorXd>* knots) {
  const ArmModel arm(m);
  const JointAngleTrack& tr = *spec.track;
  Eigen::VectorXd held = ModelRestPose(m, arm);
  ApplyJoints(m, arm, spec.posture_deg, held, "joint_angles.posture_deg");
  if (knots != nullptr) knots->reserve(last - first + 1);
  clamps = {};
  for (std::size_t i = first; i <= last; ++i) {
    Eigen::VectorXd q = held;
    for (int j = 0; j < kArmDof; ++j) {
      if (!tr.has[j]) continue;
      const double deg = tr.deg[i][j];
      const int id = arm.jnt_id[j];
      double lo = -1e300, hi = 1e300;
      if (m->jnt_limited[id])
        lo = m->jnt_range[2 * id] / kRad, hi = m->jnt_range[2 * id + 1] / kRad;
      const double excess = std::max(lo - deg, deg - hi);
      if (excess > spec.clamp_tolerance_deg)
        throw MotionError(
            tr.path + ":" + std::to_string(tr.line[i]) + ": column " + Quoted(kArmJointNames[j]) +
            ": " + Fmt("%g° is beyond the joint's range %.1f…%.1f° by more than ", deg, lo, hi) +
            Fmt("clamp_tolerance_deg (%g°)", spec.clamp_tolerance_deg));
      if (excess > 0.0) {
        ++clamps[j].samples;
        clamps[j].max_deg = std::max(clamps[j].max_deg, excess);
      }
      q[j] = std::clamp(deg, lo, hi) * kRad;
    }
    if (knots != nullptr) knots->push_back(std::move(q));
  }
}

std::unique_ptr<Motion> Build(const mjModel* m, const JointAnglesMotionSpec& spec) {
  if (!spec.track) throw MotionError("joint_angles: no file was read");
  const auto [first, last] = Window(spec);
  std::array<JointClamp, kArmDof> clamps;
  std::vector<Eigen::VectorXd> knots;
  WindowKnots(m, spec, first, last, clamps, &knots);
  const Eigen::VectorXd start = knots.front(), end = knots.back();
  std::vector<double> t(spec.track->t_s.begin() + static_cast<long>(first),
                        spec.track->t_s.begin() + static_cast<long>(last) + 1);
  auto hold = [](const Eigen::VectorXd& q, double s) -> std::unique_ptr<Motion> {
    return std::make_unique<MinimumJerkMotion>(std::vector<Waypoint>{{0.0, q}, {s, q}});
  };
  const SampledTrajectoryMotion play(std::move(t), std::move(knots), spec.speed, spec.ramp_s);
  std::vector<std::unique_ptr<Motion>> parts;
  if (spec.rest_s > 0.0) parts.push_back(hold(start, spec.rest_s));
  for (int k = 0; k < spec.repeat; ++k) {
    parts.push_back(std::make_unique<SampledTrajectoryMotion>(play));  // shares the spline
    if (spec.rest_s > 0.0) parts.push_back(hold(end, spec.rest_s));
    if (k + 1 < spec.repeat) {
      parts.push_back(std::make_unique<MinimumJerkMotion>(
          std::vector<Waypoint>{{0.0, end}, {spec.return_s, start}}));
      if (spec.rest_s > 0.0) parts.push_back(hold(start, spec.rest_s));
    }
  }
  return std::make_unique<SequenceMotion>(std::move(parts));
}

}  // namespace

std::array<JointClamp, kArmDof> JointAngleClamps(const mjModel* m,
                                                 const JointAnglesMotionSpec& spec) {
  std::array<JointClamp, kArmDof> clamps;
  if (spec.track) {
    const auto [first, last] = Window(spec);
    WindowKnots(m, spec, first, last, clamps, nullptr);
  }
  return clamps;
}

namespace {

std::unique_ptr<Motion> BuildSingle(const mjModel* m, const SingleMotionSpec& spec) {
  return std::visit([m](const auto& s) { return Build(m, s); }, spec);
}

std::unique_ptr<Motion> Build(const mjModel* m, const SequenceMotionSpec& spec) {
  if (spec.parts.empty()) throw MotionError("sequence: at least one part is needed");
  std::vector<std::unique_ptr<Motion>> out;
  Eigen::VectorXd end(kArmDof), start(kArmDof), qd(kArmDof), qdd(kArmDof);
  for (std::size_t k = 0; k < spec.parts.size(); ++k) {
    std::unique_ptr<Motion> part;
    try {
      part = BuildSingle(m, spec.parts[k]);
    } catch (const MotionError& e) {
      throw MotionError("parts[" + std::to_string(k) + "] (" + spec.kinds[k] + "): " + e.what());
    }
    if (k > 0) {  // hold the previous part's end, then move onto this part's start
      part->Evaluate(0.0, start.data(), qd.data(), qdd.data());
      std::vector<Waypoint> w{{0.0, end}};
      if (spec.rest_s > 0.0) w.push_back({spec.rest_s, end});
      w.push_back({spec.rest_s + spec.move_s, start});
      out.push_back(std::make_unique<MinimumJerkMotion>(std::move(w)));
    }
    part->Evaluate(part->duration_s(), end.data(), qd.data(), qdd.data());
    out.push_back(std::move(part));
  }
  return std::make_unique<SequenceMotion>(std::move(out));
}

}  // namespace

std::unique_ptr<Motion> BuildMotion(const mjModel* m, const MotionSpec& spec) {
  return std::visit([m](const auto& s) { return Build(m, s); }, spec);
}

namespace {

double Duration(const KeyframesMotionSpec& spec) {  // as Build(KeyframesMotionSpec) lays it out
  double t = 0.0;
  std::size_t waypoints = 0;
  for (std::size_t i = 0; i < spec.keyframes.size(); ++i) {
    if (i > 0) t += spec.keyframes[i].move_s;
    ++waypoints;
    if (spec.keyframes[i].hold_s > 0.0) t += spec.keyframes[i].hold_s, ++waypoints;
  }
  return waypoints == 1 ? 1.0 : t;
}
double Duration(const ElbowCyclesMotionSpec& spec) {
  return spec.hold_start_s + spec.count * spec.period_s + spec.hold_end_s;
}
double Duration(const WristPathMotionSpec& spec) {
  return spec.hold_start_s + spec.laps * spec.lap_time_s + spec.ramp_s + spec.hold_end_s;
}
double Duration(const JointAnglesMotionSpec& spec) {  // as Build(JointAnglesMotionSpec) lays it out
  if (!spec.track) return 0.0;
  const auto [first, last] = Window(spec);
  const double play = (spec.track->t_s[last] - spec.track->t_s[first]) / spec.speed + spec.ramp_s;
  return spec.rest_s + spec.repeat * (play + spec.rest_s) +
         (spec.repeat - 1) * (spec.return_s + spec.rest_s);
}

double DurationSingle(const SingleMotionSpec& spec) {
  return std::visit([](const auto& s) { return Duration(s); }, spec);
}
double Duration(const SequenceMotionSpec& spec) {  // as Build(SequenceMotionSpec) lays it out
  double t = 0.0;
  for (const SingleMotionSpec& p : spec.parts) t += DurationSingle(p);
  return t + (spec.parts.empty() ? 0.0 : (spec.parts.size() - 1.0) * (spec.rest_s + spec.move_s));
}

}  // namespace

double MotionDurationS(const MotionSpec& spec, const CalibrationPostureSpec& posture) {
  return posture.duration_s() + std::visit([](const auto& s) { return Duration(s); }, spec);
}

double IkKnotCount(const WristPathMotionSpec& spec) {
  return std::max(2.0,
                  std::ceil((spec.laps * spec.lap_time_s + spec.ramp_s) * spec.ik_rate_hz) + 1);
}

Eigen::VectorXd HangingPose() { return Eigen::VectorXd::Zero(kArmDof); }

Eigen::VectorXd ReferencePose() {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kArmDof);
  q[kShoulderFlexion] = 90.0 * kRad;
  return q;
}

std::unique_ptr<Motion> WithCalibrationPosture(const mjModel* m, std::unique_ptr<Motion> inner,
                                               const CalibrationPostureSpec& posture) {
  if (!posture.enabled) return inner;
  if (!(posture.hang_s > 0.0) || !(posture.move_s > 0.0) || !(posture.reference_s > 0.0))
    throw MotionError("calibration_posture: hold and move times must be > 0");
  if (inner->dof() != kArmDof) throw MotionError("calibration_posture: motion is not the arm's");
  const ArmModel arm(m);
  const Eigen::VectorXd hang = HangingPose(), ref = ReferencePose();
  for (const auto* pose : {&hang, &ref}) {
    for (int j = 0; j < kArmDof; ++j) {
      const int id = arm.jnt_id[j];
      const double lo = m->jnt_range[2 * id], hi = m->jnt_range[2 * id + 1];
      if (m->jnt_limited[id] && ((*pose)[j] < lo - 1e-12 || (*pose)[j] > hi + 1e-12))
        throw MotionError(
            std::string("calibration_posture: joint '") + kArmJointNames[j] + "' " +
            Fmt("%g° is outside its range %.1f…%.1f°", (*pose)[j] / kRad, lo / kRad, hi / kRad));
    }
  }
  Eigen::VectorXd start(kArmDof), qd(kArmDof), qdd(kArmDof);
  inner->Evaluate(0.0, start.data(), qd.data(), qdd.data());
  double t = 0.0;
  std::vector<Waypoint> wps;
  wps.push_back({t, hang});
  wps.push_back({t += posture.hang_s, hang});
  wps.push_back({t += posture.move_s, ref});
  wps.push_back({t += posture.reference_s, ref});
  wps.push_back({t += posture.move_s, start});
  return std::make_unique<PrefixedMotion>(std::make_unique<MinimumJerkMotion>(std::move(wps)),
                                          std::move(inner));
}

std::unique_ptr<Motion> BuildMotion(const mjModel* m, const MotionSpec& spec,
                                    const CalibrationPostureSpec& posture) {
  return WithCalibrationPosture(m, BuildMotion(m, spec), posture);
}

}  // namespace armsim::sim
