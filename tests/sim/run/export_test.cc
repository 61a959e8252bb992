#include "sim/run/export.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "sim/io/errors.h"
#include "sim/io/json.h"
#include "sim/run/run.h"
#include "test_util.h"

namespace armsim::sim {
namespace {
namespace fs = std::filesystem;

// a fresh folder per test (parallel CTest runs each test in a process of its own)
class ExportTest : public testing::ScratchTest {
 protected:
  std::string RunFolder() {
    const std::string d = (dir_ / "run").string();
    if (!fs::exists(d))
      WriteRunOutputs(RunScenario(LoadScenario(testing::SourcePath("scenarios/paper_square.yaml"),
                                               {"motion.laps=1", "tracker.variant=paper"})),
                      d);
    return d;
  }
};

TEST_F(ExportTest, OpenSimGroundIsForwardUpRight) {
  // the person faces south (NED −x), up is −z, the person's right is west (−y)
  const Eigen::Quaterniond g = OpenSimGroundFromNed();
  EXPECT_TRUE((g * Eigen::Vector3d(-1, 0, 0)).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE((g * Eigen::Vector3d(0, 0, -1)).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE((g * Eigen::Vector3d(0, -1, 0)).isApprox(Eigen::Vector3d::UnitZ()));
}

TEST_F(ExportTest, OpenSimFilesHaveOpenSensesLayout) {
  const std::string out = RunFolder() + "/opensim";
  const ExportResult r = ExportRun(RunFolder(), ExportFormat::kOpenSim, out);
  const std::vector<std::string> ts = testing::ReadLines(RunFolder() + "/timeseries.csv");
  EXPECT_EQ(r.rows, ts.size() - 1);
  const std::vector<std::string> sto = testing::ReadLines(out + "/orientations_true.sto");
  ASSERT_GE(sto.size(), 7u);
  EXPECT_EQ(sto[0], "DataRate=25.000000");
  EXPECT_EQ(sto[1], "DataType=Quaternion");
  EXPECT_EQ(sto[4], "endheader");
  EXPECT_EQ(sto[5], "time\thumerus_r_imu\tradius_r_imu");
  EXPECT_EQ(sto.size(), 6 + r.rows);
  // the first row: the truth's upper-arm quaternion turned into the ground frame, "w,x,y,z"
  const std::vector<std::string> header = testing::Split(ts[0]), row = testing::Split(ts[1]);
  auto col = [&](const std::string& name) {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return std::stod(row[k]);
    ADD_FAILURE() << name;
    return 0.0;
  };
  Eigen::Quaterniond q = OpenSimGroundFromNed() * Eigen::Quaterniond(col("true_q_world_upper_w"),
                                                                     col("true_q_world_upper_x"),
                                                                     col("true_q_world_upper_y"),
                                                                     col("true_q_world_upper_z"));
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const std::string cells = sto[6].substr(sto[6].find('\t') + 1);
  double w, x, y, z;
  ASSERT_EQ(std::sscanf(cells.c_str(), "%lf,%lf,%lf,%lf", &w, &x, &y, &z), 4);
  EXPECT_NEAR(w, q.w(), 1e-15);
  EXPECT_NEAR(z, q.z(), 1e-15);
  const std::vector<std::string> mot = testing::ReadLines(out + "/joint_angles.mot");
  EXPECT_EQ(mot[1], "version=1");
  EXPECT_EQ(mot[2], "nRows=" + std::to_string(r.rows));
  EXPECT_EQ(mot[4], "inDegrees=yes");
  EXPECT_EQ(mot[6].substr(0, 22), "time\tshoulder_flexion\t");
  EXPECT_EQ(mot.size(), 7 + r.rows);
}

TEST_F(ExportTest, JsonLinesHoldTheCsvsRows) {
  const std::string out = RunFolder() + "/jsonl";
  ExportRun(RunFolder(), ExportFormat::kJsonLines, out);
  const std::vector<std::string> csv = testing::ReadLines(RunFolder() + "/imu_fore.csv");
  const std::vector<std::string> jl = testing::ReadLines(out + "/imu_fore.jsonl");
  ASSERT_EQ(jl.size(), csv.size() - 1);
  const std::vector<std::string> header = testing::Split(csv[0]), row = testing::Split(csv[5]);
  const Json j = Json::parse(jl[4]);
  ASSERT_EQ(j.size(), header.size());
  for (std::size_t k = 0; k < header.size(); ++k)
    EXPECT_EQ(j[header[k]].get<double>(), std::stod(row[k])) << header[k];
}

TEST_F(ExportTest, NotARunFolderIsNamed) {
  const std::string empty = (dir_ / "empty").string();
  fs::create_directories(empty);
  EXPECT_THROW(ExportRun(empty, ExportFormat::kCsv, empty + "/out"), InputError);
  EXPECT_EQ(ParseExportFormat("hdf5"), std::nullopt);
}

}  // namespace
}  // namespace armsim::sim
