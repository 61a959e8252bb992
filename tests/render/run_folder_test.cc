#include "render/run_folder.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "sim/io/json.h"
#include "sim/model/arm_model.h"
#include "test_util.h"

namespace armsim::render {
namespace {

using testing::ScratchDir;
namespace fs = std::filesystem;

/// The message of the RunFolderError that `f` throws ("" when it does not throw).
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const RunFolderError& e) {
    return e.what();
  }
  return "";
}

/// A copy of the 2 s run folder in which `edit` has rewritten timeseries.csv.
std::string BrokenCopy(const std::string& name,
                       const std::function<std::string(std::string)>& edit) {
  const fs::path src = testing::TwoSecondRun(), dst = ScratchDir() / name;
  fs::create_directories(dst);
  fs::copy_file(src / "metrics.json", dst / "metrics.json", fs::copy_options::overwrite_existing);
  std::ifstream in(src / "timeseries.csv");
  std::stringstream buf;
  buf << in.rdbuf();
  std::ofstream(dst / "timeseries.csv") << edit(buf.str());
  return dst.string();
}

TEST(RunFolderTest, ReadsWhatTheHarnessWrites) {
  const RunData run = ReadRunFolder(testing::TwoSecondRun());
  EXPECT_EQ(run.scenario_name, "render_2s");
  ASSERT_EQ(run.size(), 51u);  // 2 s at 25 Hz, both ends
  EXPECT_DOUBLE_EQ(run.t_s.front(), 0.0);
  EXPECT_NEAR(run.duration_s(), 2.0, 1e-9);
  ASSERT_EQ(run.estimates.size(), 1u);
  EXPECT_EQ(run.estimates[0].label, "tilt_compensated");
  EXPECT_EQ(run.estimates[0].state.size(), run.size());
  EXPECT_EQ(run.truth.size(), run.size());
  // every model joint, in the model's order
  ASSERT_EQ(run.joint_names.size(), static_cast<std::size_t>(sim::kArmDof));
  for (int j = 0; j < sim::kArmDof; ++j) EXPECT_EQ(run.joint_names[j], sim::kArmJointNames[j]);
  EXPECT_EQ(run.joints_rad.size(), run.size() * sim::kArmDof);
  // the upper arm is 40° forward throughout (the scenario's posture)
  EXPECT_NEAR(run.joints_rad[0], 40.0 * 3.14159265358979 / 180.0, 1e-9);
  EXPECT_NEAR(run.truth[0].elbow_m.norm(), 0.30, 1e-9);  // L1
  EXPECT_EQ(run.err_wrist_cm.size(), run.size());
}

TEST(RunFolderTest, LocateAndInterpolate) {
  const std::vector<double> t{0.0, 0.1, 0.2};
  EXPECT_EQ(LocateTime(t, -1.0).index, 0u);
  EXPECT_DOUBLE_EQ(LocateTime(t, -1.0).weight, 0.0);
  SamplePoint p = LocateTime(t, 0.15);
  EXPECT_EQ(p.index, 1u);
  EXPECT_NEAR(p.weight, 0.5, 1e-12);
  p = LocateTime(t, 5.0);
  EXPECT_EQ(p.index, 1u);
  EXPECT_DOUBLE_EQ(p.weight, 1.0);

  ArmState a, b;
  b.q_world_fore = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()));
  b.wrist_m = Eigen::Vector3d(0.2, 0, 0);
  const ArmState m = Interpolate(a, b, 0.5);
  EXPECT_NEAR(m.wrist_m.x(), 0.1, 1e-12);
  EXPECT_NEAR(m.q_world_fore.angularDistance(a.q_world_fore), 0.5, 1e-12);  // slerp halfway
}

TEST(RunFolderTest, MissingFolderAndFiles) {
  const std::string nowhere = (ScratchDir() / "no_such_run").string();
  std::string e = ErrorOf([&] { ReadRunFolder(nowhere); });
  EXPECT_NE(e.find(nowhere), std::string::npos) << e;
  EXPECT_NE(e.find("no such run folder"), std::string::npos) << e;

  const fs::path empty = ScratchDir() / "empty_run";
  fs::create_directories(empty);
  e = ErrorOf([&] { ReadRunFolder(empty.string()); });
  EXPECT_NE(e.find("metrics.json"), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;

  std::ofstream(empty / "metrics.json") << "{ not json";
  e = ErrorOf([&] { ReadRunFolder(empty.string()); });
  EXPECT_NE(e.find("metrics.json: not valid JSON"), std::string::npos) << e;

  std::ofstream(empty / "metrics.json") << "{\"scenario\": \"x\"}";
  e = ErrorOf([&] { ReadRunFolder(empty.string()); });
  EXPECT_NE(e.find("timeseries.csv: missing"), std::string::npos) << e;
}

TEST(RunFolderTest, MalformedTimeseriesNamesFileLineAndColumn) {
  // a column renamed away
  std::string dir = BrokenCopy("no_column", [](std::string s) {
    s.replace(s.find("est_wrist_x_m"), 13, "est_wrist_q_m");
    return s;
  });
  std::string e = ErrorOf([&] { ReadRunFolder(dir); });
  EXPECT_NE(e.find("timeseries.csv: missing column 'est_wrist_x_m'"), std::string::npos) << e;

  // a value that is not a number, on line 3 (header is line 1)
  dir = BrokenCopy("bad_number", [](std::string s) {
    const std::size_t line3 = s.find('\n', s.find('\n') + 1) + 1;
    s.replace(line3, s.find(',', line3) - line3, "zero");
    return s;
  });
  e = ErrorOf([&] { ReadRunFolder(dir); });
  EXPECT_NE(e.find("timeseries.csv:3: column 't_s': not a number: 'zero'"), std::string::npos) << e;

  // a truncated last row
  dir = BrokenCopy("short_row", [](std::string s) {
    s.resize(s.size() - 40);
    return s + "\n";
  });
  e = ErrorOf([&] { ReadRunFolder(dir); });
  EXPECT_NE(e.find("fields, the header has"), std::string::npos) << e;

  // no joint angle columns: written by an older armsim
  dir = BrokenCopy("no_joints", [](std::string s) {
    for (std::size_t p; (p = s.find("true_shoulder")) != std::string::npos;) s[p] = 'T';
    for (std::size_t p; (p = s.find("true_elbow_flexion_deg")) != std::string::npos;) s[p] = 'T';
    for (std::size_t p; (p = s.find("true_elbow_carrying_deg")) != std::string::npos;) s[p] = 'T';
    for (std::size_t p; (p = s.find("true_forearm")) != std::string::npos;) s[p] = 'T';
    return s;
  });
  e = ErrorOf([&] { ReadRunFolder(dir); });
  EXPECT_NE(e.find("true_<joint>_deg"), std::string::npos) << e;
}

TEST(RunFolderTest, ComparisonAddsAGhostAndChecksTheTimes) {
  RunData run = ReadRunFolder(testing::TwoSecondRun());
  AddComparison(run, testing::TwoSecondRun());
  ASSERT_EQ(run.estimates.size(), 2u);
  EXPECT_NE(run.estimates[1].label.find("run_2s"), std::string::npos) << run.estimates[1].label;

  // a run of another length (its metrics.json agrees with its timeseries.csv)
  const std::string shorter = BrokenCopy("shorter", [](std::string s) {
    s.resize(s.rfind('\n', s.size() - 2) + 1);  // drop the last row
    return s;
  });
  {
    std::ifstream in(fs::path(shorter) / "metrics.json");
    std::stringstream buf;
    buf << in.rdbuf();
    sim::Json m = sim::Json::parse(buf.str());
    m["samples"]["total"] = m["samples"]["total"].get<std::size_t>() - 1;
    std::ofstream(fs::path(shorter) / "metrics.json") << m.dump(2);
  }
  const std::string e = ErrorOf([&] { AddComparison(run, shorter); });
  EXPECT_NE(e.find("50 samples"), std::string::npos) << e;
}

TEST(RunFolderTest, ATimeseriesCutAtALineBoundaryIsRefused) {
  const std::string cut = BrokenCopy("cut", [](std::string s) {
    s.resize(s.rfind('\n', s.size() - 2) + 1);  // a whole row short: every line still parses
    return s;
  });
  const std::string e = ErrorOf([&] { ReadRunFolder(cut); });
  EXPECT_NE(e.find("timeseries.csv: 50 rows, but"), std::string::npos) << e;
  EXPECT_NE(e.find("says the run has 51 (samples.total)"), std::string::npos) << e;
}

}  // namespace
}  // namespace armsim::render
