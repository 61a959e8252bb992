// The run tables' columns as numbers (sim/run/run_columns.h): names that are imu_*.csv's and
// timeseries.csv's headers, and one value per name in that order, in the names' units.
#include "sim/run/run_columns.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim/model/arm_model.h"
#include "sim/run/run.h"

namespace armsim::sim {
namespace {

std::string Joined(const std::vector<std::string>& columns) {
  std::string s;
  for (const std::string& c : columns) s += (s.empty() ? "" : ","), s += c;
  return s;
}

std::size_t Index(const std::vector<std::string>& columns, const std::string& name) {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(RunColumns, ImuColumnsAreTheCsvHeaderAndValuesFollowThem) {
  EXPECT_EQ(Joined(ImuColumns()), kImuCsvHeader);
  tracker::ImuSample s;
  s.t_s = 2.0, s.gyr_radps = {1, 2, 3}, s.acc_mps2 = {4, 5, 6}, s.mag_uT = {7, 8, 9};
  std::vector<double> v = {-1.0};  // appended, not replaced
  AppendImuValues(s, v);
  EXPECT_EQ(v, (std::vector<double>{-1, 2, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
}

TEST(RunColumns, TimeseriesValuesOnePerColumnInTheirUnits) {
  const std::vector<std::string>& c = TimeseriesColumns();
  EXPECT_EQ(c.front(), "t_s");
  EXPECT_EQ(c.back(), std::string("true_") + kArmJointNames.back() + "_deg");
  TruthSample t;
  t.t_s = 3.0;
  t.q_world_upper = t.q_world_fore = Eigen::Quaterniond::Identity();
  t.q_world_imu_upper = t.q_world_imu_fore = Eigen::Quaterniond::Identity();
  t.elbow_m = {0.3, 0, 0}, t.wrist_m = {0.6, 0, 0};
  t.flexion_rad = M_PI / 4;
  t.q_rad.fill(M_PI / 180);
  tracker::ArmEstimate e;
  e.t_s = 3.0;
  e.q_world_upper = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 18, Eigen::Vector3d::UnitZ()));
  e.q_world_fore = Eigen::Quaterniond::Identity();
  e.pose.elbow_m = {0.3, 0.01, 0}, e.pose.wrist_m = {0.6, 0, 0.02};
  std::vector<double> v;
  AppendTimeseriesValues(t, e, v);
  ASSERT_EQ(v.size(), c.size());
  EXPECT_EQ(v[Index(c, "t_s")], 3.0);
  EXPECT_NEAR(v[Index(c, "true_flexion_deg")], 45.0, 1e-12);
  EXPECT_EQ(v[Index(c, "true_wrist_x_m")], 0.6);
  EXPECT_EQ(v[Index(c, "est_elbow_y_m")], 0.01);
  EXPECT_NEAR(v[Index(c, "err_upper_deg")], 10.0, 1e-9);
  EXPECT_NEAR(v[Index(c, "err_fore_deg")], 0.0, 1e-12);
  EXPECT_NEAR(v[Index(c, "err_elbow_cm")], 1.0, 1e-12);
  EXPECT_NEAR(v[Index(c, "err_wrist_cm")], 2.0, 1e-12);
  EXPECT_NEAR(v[Index(c, std::string("true_") + kArmJointNames[0] + "_deg")], 1.0, 1e-12);
  EXPECT_NEAR(v[Index(c, "est_q_world_upper_z")], std::sin(M_PI / 36), 1e-15);
}

}  // namespace
}  // namespace armsim::sim
