#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>

#include "scenario/blocks.h"
#include "sim/io/errors.h"
#include "sim/io/one_line.h"

namespace armsim::sim::scenario_blocks {
namespace fs = std::filesystem;

namespace {

// keyframes in one scenario: ~50 bytes of YAML each, loaded at ~70× (yaml_reader.h)
constexpr std::size_t kMaxKeyframes = 20000;

void ReadKeyframes(MapReader& r, KeyframesMotionSpec& spec) {
  if (!r.Has("keyframes")) r.Check(false, "keyframes", "required for kind keyframes");
  const YAML::Node list = r.Node("keyframes");
  if (!list.IsSequence() || list.size() == 0)
    r.ctx().Fail(list, r.Key("keyframes"), "expected a non-empty list of keyframes");
  if (list.size() > kMaxKeyframes)
    r.ctx().Fail(list, r.Key("keyframes"),
                 std::to_string(list.size()) + " keyframes: at most " +
                     std::to_string(kMaxKeyframes) + " (a longer motion is several scenarios)");
  spec.keyframes.reserve(list.size());
  std::size_t i = 0;
  for (auto it = list.begin(); it != list.end(); ++it, ++i) {  // not list[i]: a lookup each
    MapReader k(r.ctx(), *it, r.Key("keyframes") + "[" + std::to_string(i) + "]");
    KeyframeSpec kf;
    k.Get("joints_deg", kf.joints_deg);
    k.Get("move_s", kf.move_s);
    k.Get("hold_s", kf.hold_s);
    k.Check(kf.move_s > 0.0 || i == 0, "move_s", "must be > 0 (got " + Num(kf.move_s) + ")");
    k.Check(kf.hold_s >= 0.0, "hold_s", "must be ≥ 0 (got " + Num(kf.hold_s) + ")");
    spec.keyframes.push_back(kf);
  }
}

void ReadElbowCycles(MapReader& r, ElbowCyclesMotionSpec& s) {
  r.Get("posture_deg", s.posture_deg);
  r.Get("flexion_min_deg", s.flexion_min_deg);
  r.Get("flexion_max_deg", s.flexion_max_deg);
  r.Get("count", s.count);
  r.Get("period_s", s.period_s);
  r.Get("hold_start_s", s.hold_start_s);
  r.Get("hold_end_s", s.hold_end_s);
  r.Check(s.posture_deg.count("elbow_flexion") == 0, "posture_deg",
          "elbow_flexion is set by flexion_min_deg/flexion_max_deg, not the posture");
  r.Check(s.flexion_max_deg > s.flexion_min_deg, "flexion_max_deg", "must exceed flexion_min_deg");
  // the upper ends keep the motion's length finite and its time stamps exact (with a period of
  // 1e300 s, t + period rounds to t and the waypoint times stop increasing)
  r.Check(s.count >= 1 && s.count <= 100000, "count", "must be in [1, 100000]");
  r.Check(s.period_s > 0.0 && s.period_s <= 3600.0, "period_s", "must be in (0, 3600] s");
  r.Check(s.hold_start_s >= 0.0 && s.hold_start_s <= 3600.0, "hold_start_s",
          "must be in [0, 3600] s");
  r.Check(s.hold_end_s >= 0.0 && s.hold_end_s <= 3600.0, "hold_end_s", "must be in [0, 3600] s");
}

void ReadWristPath(MapReader& r, WristPathMotionSpec& s) {
  r.Get("path", s.path);
  r.Get("side_m", s.side_m);
  r.Get("center_m", s.center_m);
  r.Get("corner_radius_m", s.corner_radius_m);
  r.Get("clockwise", s.clockwise);
  r.Get("lap_time_s", s.lap_time_s);
  r.Get("laps", s.laps);
  r.Get("ramp_s", s.ramp_s);
  r.Get("hold_start_s", s.hold_start_s);
  r.Get("hold_end_s", s.hold_end_s);
  r.Get("swivel_deg", s.swivel_deg);
  r.Get("pronation_deg", s.pronation_deg);
  r.Get("carrying_deg", s.carrying_deg);
  r.Get("ik_rate_hz", s.ik_rate_hz);
  r.Check(s.path == "square", "path", "unknown path " + Quoted(s.path) + " (known: square)");
  r.Check(s.side_m > 0.0 && s.side_m <= 1.0, "side_m", "must be in (0, 1] m");
  r.Check(s.corner_radius_m >= 0.0 && s.corner_radius_m < 0.5 * s.side_m, "corner_radius_m",
          "must be in [0, side_m/2)");
  r.Check(s.lap_time_s > 0.0, "lap_time_s", "must be > 0");
  r.Check(s.laps >= 1, "laps", "must be ≥ 1");
  r.Check(s.ramp_s >= 0.0 && s.ramp_s <= s.laps * s.lap_time_s, "ramp_s",
          "must be in [0, laps·lap_time_s]");
  r.Check(s.hold_start_s >= 0.0, "hold_start_s", "must be ≥ 0");
  r.Check(s.hold_end_s >= 0.0, "hold_end_s", "must be ≥ 0");
  r.Check(std::abs(s.swivel_deg) <= 90.0, "swivel_deg", "must be within ±90°");
  r.Check(s.ik_rate_hz >= 10.0 && s.ik_rate_hz <= 10000.0, "ik_rate_hz",
          "must be in [10, 10000] Hz");
}

void ReadJointAngles(MapReader& r, JointAnglesMotionSpec& s) {
  if (!r.Has("file")) r.Check(false, "file", "required for kind joint_angles");
  r.Get("file", s.file);
  r.Get("format", s.format);
  r.Get("posture_deg", s.posture_deg);
  r.Get("start_s", s.start_s);
  r.Get("end_s", s.end_s);
  r.Get("speed", s.speed);
  r.Get("repeat", s.repeat);
  r.Get("rest_s", s.rest_s);
  r.Get("ramp_s", s.ramp_s);
  r.Get("return_s", s.return_s);
  r.Get("clamp_tolerance_deg", s.clamp_tolerance_deg);
  r.Check(s.format == "armsim", "format",
          "unknown format " + Quoted(s.format) +
              " (known: armsim — t_s and columns named after the model's joints, degrees)");
  r.Check(std::isfinite(s.start_s), "start_s", "must be finite");
  r.Check(std::isfinite(s.end_s), "end_s", "must be finite");
  r.Check(s.end_s < 0.0 || s.end_s > s.start_s, "end_s",
          "must exceed start_s (or be < 0: the end)");
  r.Check(s.speed >= 0.1 && s.speed <= 10.0, "speed", "must be in [0.1, 10]");
  r.Check(s.repeat >= 1 && s.repeat <= 1000, "repeat", "must be in [1, 1000]");
  r.Check(s.rest_s >= 0.0 && s.rest_s <= 3600.0, "rest_s", "must be in [0, 3600] s");
  r.Check(s.ramp_s > 0.0 && s.ramp_s <= 10.0, "ramp_s", "must be in (0, 10] s");
  r.Check(s.return_s > 0.0 && s.return_s <= 60.0, "return_s", "must be in (0, 60] s");
  r.Check(s.clamp_tolerance_deg >= 0.0 && s.clamp_tolerance_deg <= 45.0, "clamp_tolerance_deg",
          "must be in [0, 45]°");
  r.Check(s.posture_deg.size() <= kArmDof, "posture_deg", "names more joints than the arm has");
  const std::string path = r.ctx().Resolve(s.file);
  r.Check(IsFile(path), "file", "cannot open joint-angle file " + Quoted(path));
  try {
    s.track = std::make_shared<const JointAngleTrack>(ReadJointAngleCsv(path));
  } catch (const InputError& e) {
    throw ScenarioError(e.what());  // names the data file, its line and column
  }
  for (const auto& [name, deg] : s.posture_deg) {
    const int j = ArmModel::JointIndex(name);
    r.Check(j >= 0, "posture_deg", "unknown joint " + Quoted(name));
    r.Check(!s.track->has[j], "posture_deg",
            "joint " + Quoted(name) + " is a column of the file: the file sets it");
  }
  // the played window must hold both speed ramps
  std::pair<std::size_t, std::size_t> w;
  try {
    w = JointAngleWindow(*s.track, s.start_s, s.end_s);
  } catch (const InputError& e) {
    r.Check(false, "start_s", e.what());
  }
  const double played = (s.track->t_s[w.second] - s.track->t_s[w.first]) / s.speed;
  r.Check(s.ramp_s <= played, "ramp_s",
          "must not exceed the played window (" + Num(played) + " s)");
}

constexpr const char* kKnownKinds = "keyframes, elbow_cycles, wrist_path, joint_angles, sequence";

/// A motion of one of the single kinds into `out`; false for another kind.
bool ReadSingle(MapReader& r, const std::string& kind, SingleMotionSpec& out) {
  const auto read = [&](auto spec, auto reader) {
    reader(r, spec);
    out = std::move(spec);
    return true;
  };
  if (kind == "keyframes") return read(KeyframesMotionSpec{}, ReadKeyframes);
  if (kind == "elbow_cycles") return read(ElbowCyclesMotionSpec{}, ReadElbowCycles);
  if (kind == "wrist_path") return read(WristPathMotionSpec{}, ReadWristPath);
  if (kind == "joint_angles") return read(JointAnglesMotionSpec{}, ReadJointAngles);
  return false;
}

// the most parts one sequence may chain (each is a motion of its own)
constexpr std::size_t kMaxSequenceParts = 1000;

void ReadSequence(MapReader& r, SequenceMotionSpec& s) {
  r.Get("rest_s", s.rest_s);
  r.Get("move_s", s.move_s);
  r.Check(s.rest_s >= 0.0 && s.rest_s <= 3600.0, "rest_s", "must be in [0, 3600] s");
  r.Check(s.move_s > 0.0 && s.move_s <= 60.0, "move_s", "must be in (0, 60] s");
  if (!r.Has("parts")) r.Check(false, "parts", "required for kind sequence");
  const YAML::Node list = r.Node("parts");
  if (!list.IsSequence() || list.size() == 0)
    r.ctx().Fail(list, r.Key("parts"), "expected a non-empty list of motions");
  if (list.size() > kMaxSequenceParts)
    r.ctx().Fail(
        list, r.Key("parts"),
        std::to_string(list.size()) + " parts: at most " + std::to_string(kMaxSequenceParts));
  std::size_t i = 0;
  for (auto it = list.begin(); it != list.end(); ++it, ++i) {
    MapReader p(r.ctx(), *it, r.Key("parts") + "[" + std::to_string(i) + "]");
    std::string kind;
    if (!p.Has("kind")) p.Check(false, "kind", "required (" + std::string(kKnownKinds) + ")");
    p.Get("kind", kind);
    p.Check(kind != "sequence", "kind", "a part cannot itself be a sequence");
    SingleMotionSpec part;
    if (!ReadSingle(p, kind, part))
      p.Check(false, "kind",
              "unknown motion kind " + Quoted(kind) + " (known: " + kKnownKinds + ")");
    s.parts.push_back(std::move(part));
    s.kinds.push_back(kind);
  }
}

}  // namespace

void ReadMotion(const Context& ctx, const YAML::Node& root, MapReader& top, Scenario& sc) {
  if (!top.Has("motion"))
    ctx.Fail(root, "motion",
             "required (kind: keyframes | elbow_cycles | wrist_path | joint_angles | sequence)");
  {
    const YAML::Node mn = top.Node("motion");
    sc.motion_where = ctx.Where(mn, "motion");
    MapReader r(ctx, mn, "motion");
    r.Get("kind", sc.motion_kind);
    if (r.Has("calibration_posture") && r.At("calibration_posture").IsMap()) {
      // the posture with its own timing: a mapping means it is played
      CalibrationPostureSpec& p = sc.calibration_posture;
      p.enabled = true;
      MapReader c(ctx, r.At("calibration_posture"), r.Key("calibration_posture"));
      c.Get("hang_s", p.hang_s);
      c.Get("move_s", p.move_s);
      c.Get("reference_s", p.reference_s);
      // the alignment looks for both holds in the first 15 s (tracker::AlignmentParams::search_s)
      // and needs each held ≥ 1 s plus its 0.5 s averaging window
      c.Check(p.hang_s >= 1.5 && p.hang_s <= 5.0, "hang_s", "must be in [1.5, 5] s");
      c.Check(p.move_s >= 0.5 && p.move_s <= 3.0, "move_s", "must be in [0.5, 3] s");
      c.Check(p.reference_s >= 1.5 && p.reference_s <= 5.0, "reference_s", "must be in [1.5, 5] s");
    } else {
      r.Get("calibration_posture", sc.calibration_posture.enabled);
    }
    SingleMotionSpec single;
    if (sc.motion_kind == "sequence") {
      SequenceMotionSpec s;
      ReadSequence(r, s);
      sc.motion = std::move(s);
    } else if (ReadSingle(r, sc.motion_kind, single)) {
      std::visit([&](auto& s) { sc.motion = std::move(s); }, single);
    } else {
      r.Check(false, "kind",
              "unknown motion kind '" + sc.motion_kind + "' (known: " + kKnownKinds + ")");
    }
  }
}

}  // namespace armsim::sim::scenario_blocks
