#include "sim/run/run.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "sim/run/comparison.h"
#include "test_util.h"

namespace armsim::sim {
namespace {

// Whole chain with ideal sensors: almost exact (the same bounds as the scenarios' expect: entries)
constexpr double kPi = 3.14159265358979323846;
constexpr double kWristIdeal_cm = 0.3;
constexpr double kElbowIdeal_cm = 0.2;
constexpr double kOrientationIdeal_deg = 0.3;

Json WithoutTiming(Json m) {
  m.erase("timing");
  return m;
}

TEST(RunScenario, PaperSquareIdealIsAlmostExact) {
  const Scenario sc = LoadScenario(testing::SourcePath("scenarios/paper_square.yaml"));
  const RunResult run = RunScenario(sc);
  const Json& m = run.metrics;
  EXPECT_LT(m["position"]["wrist"]["rmse_3d_cm"].get<double>(), kWristIdeal_cm);
  EXPECT_LT(m["position"]["elbow"]["rmse_3d_cm"].get<double>(), kElbowIdeal_cm);
  EXPECT_LT(m["orientation"]["upper"]["rmse_deg"].get<double>(), kOrientationIdeal_deg);
  EXPECT_LT(m["orientation"]["fore"]["rmse_deg"].get<double>(), kOrientationIdeal_deg);
  EXPECT_TRUE(m["expect"]["passed"].get<bool>());
  EXPECT_EQ(run.upper.size(), run.truth.size());
  EXPECT_EQ(run.upper.size(), 23u * 25u + 1u);  // 23 s at 25 Hz
  // the IMU stream is what the tracker saw: the file round-trips it exactly
  const std::string csv = ImuCsv(run.upper);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), kImuCsvHeader);
}

// The sensors measure while the arm plays (sim/sensors/sensor_model.h, MeasureStream). These rows
// are those of the whole-record computation, which holds the whole internal-rate record and
// measures it afterwards: the streamed samples must be the same numbers, bit for bit, with every
// part of the signal path that reads the record out of order — the parts' own filters (ADXL345,
// L3G4200D presets), jitter, clock offset and drift, and dropped samples.
TEST(RunScenario, StreamedSensorsGiveTheWholeRecordSamples) {
  const std::string t = "imu.fore.timing.";
  const Scenario sc =
      LoadScenario(testing::SourcePath("scenarios/paper_square_sensor_errors.yaml"),
                   {t + "jitter_s=0.003", t + "clock_drift_ppm=500", t + "clock_offset_s=0.02",
                    t + "drop_probability=0.05", "imu.upper.timing.jitter_s=0.01",
                    // the rows are for the posture's default 2 s holds (the file's own are 4 s)
                    "motion.calibration_posture=true"});
  const RunResult run = RunScenario(sc);
  ASSERT_EQ(run.upper.size(), 751u);
  ASSERT_EQ(run.fore.size(), 719u);  // 5 % dropped
  auto row = [](const tracker::ImuSample& x) { return ImuCsv({x}).substr(ImuCsv({}).size()); };
  EXPECT_EQ(row(run.upper.front()),
            "0,0.07636,-0.04016536,-0.15760703999999998,-10.249928,0.458952,2.371252,"
            "43.761411,29.174274,-1.284402\n");
  EXPECT_EQ(row(run.upper.back()),
            "30,0.0771236,-0.03985992,-0.15653799999999998,-9.637992,3.212664,0.114738,"
            "49.082505000000005,14.220165000000001,9.633015\n");
  EXPECT_EQ(row(run.fore.front()),
            "0,0.13622624,0.14691664,0.01618832,-11.129586,-1.797562,1.415102,42.20178,"
            "28.440330000000003,0.275229\n");
  EXPECT_EQ(row(run.fore[298]),
            "12.56,0.1382116,-0.03863816,-0.11851071999999999,-0.57369,-10.632388,-1.9123,"
            "-26.238498,43.669668,10.825674000000001\n");
  EXPECT_EQ(row(run.fore.back()),
            "30,0.14004424,0.1466112,0.01878456,1.032642,-10.823618,-0.95615,"
            "-32.018307,38.715546,11.467875000000001\n");
}

std::string FileText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(RunScenario, StreamedRunWritesWhatAKeptRunWrites) {
  // a forearm clock that drifts, starts late and drops samples (its estimates pair with truth
  // ticks apart from their index), eight compared trackers; and a run whose trackers calibrate
  // on the run's own fit (they run after the playback, on the samples kept for the fit)
  const std::string t = "imu.fore.timing.";
  Scenario errors = LoadScenario(
      testing::SourcePath("scenarios/paper_square_sensor_errors.yaml"),
      {t + "clock_drift_ppm=500", t + "clock_offset_s=0.02", t + "drop_probability=0.05"});
  errors.compare = DefaultComparison(errors.tracker);
  Scenario calibration = LoadScenario(testing::SourcePath("scenarios/paper_calibration.yaml"),
                                      {"tracker.calibrate=true"});
  const auto scratch =
      std::filesystem::temp_directory_path() / ("armsim_run_test_" + std::to_string(::getpid()));
  for (const Scenario* sc : {&errors, &calibration}) {
    SCOPED_TRACE(sc->name);
    const auto kept_dir = scratch / (sc->name + "_kept"), streamed_dir = scratch / sc->name;
    const RunResult kept = RunScenario(*sc, RunOptions{});
    WriteRunOutputs(kept, kept_dir.string());

    std::filesystem::create_directories(streamed_dir);
    std::ofstream(streamed_dir / "metrics.json") << "{\"stale\": true}\n";
    OutputFolder folder(streamed_dir.string());
    RunOptions o;
    o.out = &folder;
    o.keep_series = false;
    const RunResult streamed = RunScenario(*sc, o);
    // until the folder is published it holds the previous run, and none of the new files
    EXPECT_EQ(FileText(streamed_dir / "metrics.json"), "{\"stale\": true}\n");
    EXPECT_FALSE(std::filesystem::exists(streamed_dir / "timeseries.csv"));
    EXPECT_TRUE(streamed.upper.empty() && streamed.fore.empty() && streamed.truth.empty() &&
                streamed.estimate.empty());
    WriteRunOutputs(streamed, folder);
    for (const char* f : {"imu_upper.csv", "imu_fore.csv", "timeseries.csv"})
      EXPECT_EQ(FileText(streamed_dir / f), FileText(kept_dir / f)) << f;
    auto untimed = [](Json m) {
      if (m.contains("calibration")) m["calibration"].erase("time_s");  // the fit's wall time
      return WithoutTiming(std::move(m));
    };
    EXPECT_EQ(untimed(streamed.metrics).dump(), untimed(kept.metrics).dump());
    EXPECT_EQ(kept.estimate.size(), kept.truth.size());
    EXPECT_GT(kept.estimate.size(), 100u);
  }
  std::filesystem::remove_all(scratch);
}

// A part whose range the motion exceeds: metrics give each sensor's share of samples at full
// scale and the run warns; a part with room gives 0 and no warning. The square's forearm turns at
// up to ≈ 0.5 rad/s: a ±0.3 rad/s gyro clips part of it, ±2000 °/s none of it.
TEST(RunScenario, SaturatedPartsAreCountedAndWarned) {
  const std::string path = testing::SourcePath("scenarios/paper_square.yaml");
  const RunResult clipped =
      RunScenario(LoadScenario(path, {"imu.fore.gyro={preset: l3g4200d, range: 0.3}"}));
  const Json& f = clipped.metrics["imu"]["fore"]["saturated_fraction"];
  EXPECT_GT(f["gyro"].get<double>(), 0.05);
  EXPECT_LT(f["gyro"].get<double>(), 0.95);
  EXPECT_EQ(f["accel"].get<double>(), 0.0);
  EXPECT_EQ(clipped.metrics["imu"]["upper"]["saturated_fraction"]["gyro"].get<double>(), 0.0);
  ASSERT_EQ(clipped.warnings.size(), 1u);
  EXPECT_NE(clipped.warnings[0].find("imu.fore.gyro (l3g4200d*) is at full scale (±0.3 rad/s)"),
            std::string::npos)
      << clipped.warnings[0];
  EXPECT_EQ(clipped.metrics["warnings"].size(), 1u);
  const RunResult wide = RunScenario(LoadScenario(path, {"imu.fore.gyro=l3g4200d_2000dps"}));
  EXPECT_EQ(wide.metrics["imu"]["fore"]["saturated_fraction"]["gyro"].get<double>(), 0.0);
  EXPECT_TRUE(wide.warnings.empty());
}

// A joint-angle file played on the model: the true elbow flexion is the file's column at every
// sample of the constant-speed part of the play (first play: after rest_s and half the ramp), and
// metrics say nothing needed clamping. The file is a real drinking movement.
TEST(RunScenario, JointAngleFileDrivesTheModel) {
  const Scenario sc = LoadScenario(testing::SourcePath("scenarios/drinking_elbow.yaml"));
  const auto& spec = std::get<JointAnglesMotionSpec>(sc.motion);
  const RunResult run = RunScenario(sc);
  const JointAngleTrack& tr = *spec.track;
  const double rate = sc.upper.rate_hz, offset = spec.rest_s + 0.5 * spec.ramp_s;
  double sq = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < tr.t_s.size(); ++i) {
    const double t = offset + tr.t_s[i];
    if (tr.t_s[i] < spec.ramp_s || tr.t_s[i] > tr.t_s.back() - spec.ramp_s) continue;
    const auto k = static_cast<std::size_t>(std::lround(t * rate));
    ASSERT_LT(k, run.truth.size());
    ASSERT_NEAR(run.truth[k].t_s, t, 1e-9);
    const double d =
        run.truth[k].flexion_rad * 180.0 / 3.14159265358979323846 - tr.deg[i][kElbowFlexion];
    sq += d * d, ++n;
  }
  ASSERT_GT(n, 400u);
  EXPECT_LT(std::sqrt(sq / n), 1e-6);
  const Json& mo = run.metrics["motion"];
  EXPECT_EQ(mo["kind"], "joint_angles");
  EXPECT_EQ(mo["clamped"]["elbow_flexion"]["samples"].get<std::size_t>(), 0u);
  EXPECT_FALSE(mo["clamped"].contains("shoulder_flexion"));  // not a column of the file
}

// the generic hinge chain: the arm's names on two 0.20 m links, a hinge that bends both ways
// (the human elbow does not), and an IMU placed beyond a link is refused naming the key
class HingeChain : public testing::ScratchTest {};

TEST_F(HingeChain, PlaysWithTheArmsNamesAndItsOwnGeometry) {
  const std::string model = testing::SourcePath("models/hinge_chain.xml");
  ModelPtr m = LoadModel(model);
  const ArmModel arm(m.get());
  EXPECT_NEAR(arm.upper_length_m, 0.20, 1e-12);
  EXPECT_NEAR(arm.fore_length_m, 0.20, 1e-12);
  const std::string body = "model: " + model +
                           "\nmotion: {kind: keyframes, keyframes: [{joints_deg: {elbow_flexion: "
                           "0}}, {joints_deg: {elbow_flexion: -90}, move_s: 1}]}\n";
  const RunResult run = RunScenario(LoadScenario(Write("c.yaml", body)));
  EXPECT_NEAR(run.truth.back().flexion_rad, -kPi / 2, 1e-9);  // bent the other way
  EXPECT_NEAR(run.truth.back().wrist_m.norm(), std::sqrt(0.2 * 0.2 * 2), 1e-9);
  // the same motion on the human arm is refused: its elbow does not bend backwards
  const std::string arm_body =
      "model: " + testing::SourcePath("models/arm.xml") + body.substr(body.find("\nmotion"));
  EXPECT_THROW(RunScenario(LoadScenario(Write("a.yaml", arm_body))), ScenarioError);
  try {
    RunScenario(LoadScenario(Write("p.yaml", body + "imu: {fore: {position_m: 0.25}}\n")));
    ADD_FAILURE() << "an IMU 0.25 m along a 0.20 m link was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "imu.fore.position_m: 0.25 m is beyond the segment (0.2 m in this model)"),
              std::string::npos)
        << e.what();
  }
}

TEST(RunScenario, PaperHeadingIsMeasurablyWorse) {
  // eq. (9) without tilt compensation on a pitched arm: a finding, reported in docs/results.md
  const Scenario sc =
      LoadScenario(testing::SourcePath("scenarios/paper_square.yaml"), {"tracker.variant=paper"});
  const RunResult run = RunScenario(sc);
  EXPECT_GT(run.metrics["orientation"]["fore"]["heading_rmse_deg"].get<double>(), 10.0);
  EXPECT_FALSE(run.failures.empty());
}

TEST(RunScenario, DeterministicApartFromTiming) {
  const Scenario sc = LoadScenario(testing::SourcePath("scenarios/paper_elbow_flexion.yaml"));
  const Json a = WithoutTiming(RunScenario(sc).metrics);
  const Json b = WithoutTiming(RunScenario(sc).metrics);
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_EQ(RunScenario(sc, 99).metrics["seed"].get<std::uint64_t>(), 99u);
}

TEST(RunScenario, UnreachablePathPointsAtTheMotion) {
  const Scenario sc = LoadScenario(testing::SourcePath("scenarios/paper_square.yaml"),
                                   {"motion.center_m=[0.7, 0, -0.25]"});
  try {
    RunScenario(sc);
    FAIL();
  } catch (const ScenarioError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("paper_square.yaml:11:3: motion: wrist_path unreachable"), std::string::npos)
        << msg;
    EXPECT_NE(msg.find("out of reach"), std::string::npos) << msg;
  }
}

TEST(CheckExpectations, ReportsValueAndBound) {
  const Json m = {{"position", {{"wrist", {{"rmse_3d_cm", 0.5}}}}}};
  const auto f = CheckExpectations({{"position.wrist.rmse_3d_cm", std::nullopt, 0.3, "x.yaml:3:5"},
                                    {"position.wrist.rmse_3d_cm", 0.1, std::nullopt, "x.yaml:4:5"}},
                                   m);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0], "position.wrist.rmse_3d_cm = 0.5 > max 0.3 (x.yaml:3:5)");
}

}  // namespace
}  // namespace armsim::sim
