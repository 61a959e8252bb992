#include "sim/soft_tissue.h"

#include <gtest/gtest.h>

#include <cmath>

namespace armsim::sim {
namespace {

constexpr double kDt = 1e-3;  // the internal rate

// the rigid-body transfer against finite differences of an analytic motion: a site spinning at Ω
// about z at the origin, the sensor moving on it along r(t)
TEST(SoftTissue, TransferMatchesFiniteDifferences) {
  const double W = 1.3, a = 0.01, c = 7.0;
  auto r = [&](double t) {
    return Eigen::Vector3d(a * std::sin(c * t), 0.5 * a * std::cos(c * t), 0.2 * a * t);
  };
  auto x = [&](double t) {
    return Eigen::Vector3d(Eigen::AngleAxisd(W * t, Eigen::Vector3d::UnitZ()) * r(t));
  };
  const Eigen::Vector3d g(0, 0, -9.81);
  for (double t : {0.3, 1.1, 2.7}) {
    const double h = 1e-4;
    const Eigen::Vector3d acc_world = (x(t + h) - 2 * x(t) + x(t - h)) / (h * h);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(W * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    TissueOffset off;
    off.p = r(t);
    off.pd = (r(t + h) - r(t - h)) / (2 * h);
    off.pdd = (r(t + h) - 2 * r(t) + r(t - h)) / (h * h);
    const Eigen::Vector3d w(0, 0, W), f_site = -R.transpose() * g;  // origin at rest: f = −g
    Eigen::Vector3d gyr, acc, mag;
    SensorSignalsWithOffset(off, w, Eigen::Vector3d::Zero(), f_site, Eigen::Vector3d(20, 0, 40),
                            gyr, acc, mag);
    EXPECT_TRUE(acc.isApprox(R.transpose() * (acc_world - g), 1e-5)) << acc.transpose();
    EXPECT_TRUE(gyr.isApprox(w, 1e-12));
    EXPECT_TRUE(mag.isApprox(Eigen::Vector3d(20, 0, 40), 1e-12));
  }
}

TEST(SoftTissue, OffsetDerivativesAreConsistent) {
  SoftTissueParams p;
  p.frequency_hz = 10.0;
  p.rocking_rad_per_m = 8.7;
  p.slide_m_per_rad = 0.005;
  p.twist_rad_per_rad = 0.05;
  SoftTissue st(p);
  std::vector<TissueOffset> offs;
  for (int i = 0; i < 3000; ++i) {
    const double t = i * kDt;
    const Eigen::Vector3d a(0.0, 3.0 * std::sin(4.0 * t), 2.0 * std::cos(3.0 * t));
    offs.push_back(st.Step(i == 0 ? 0.0 : kDt, a, 0.5 + 0.4 * std::sin(t), 0.4 * std::cos(t),
                           -0.4 * std::sin(t)));
  }
  double worst_v = 0, worst_w = 0, scale_v = 0;
  for (int i = 1000; i < 2999; ++i) {
    const Eigen::Vector3d v_fd = (offs[i + 1].p - offs[i - 1].p) / (2 * kDt);
    worst_v = std::max(worst_v, (v_fd - offs[i].pd).norm());
    scale_v = std::max(scale_v, offs[i].pd.norm());
    // body rate from the quaternion's finite difference: q̇ = ½ q ⊗ (0, ω)
    const Eigen::Quaterniond dq = offs[i - 1].q_site_sensor.conjugate() * offs[i + 1].q_site_sensor;
    const Eigen::AngleAxisd aa(dq);
    const Eigen::Vector3d w_fd = aa.axis() * aa.angle() / (2 * kDt);
    worst_w = std::max(worst_w, (w_fd - offs[i].w_rel_sensor).norm());
  }
  // semi-implicit Euler: derivatives consistent to O(dt) of the signal
  EXPECT_LT(worst_v, 0.02 * scale_v + 1e-6);
  EXPECT_LT(worst_w, 2e-3);
  // the wobble is of the order a/ω₀² (3 m/s² at 10 Hz: ~0.8 mm), plus the slide
  EXPECT_LT(offs.back().p.tail<2>().norm(), 3.0 / std::pow(2 * 3.14159 * 10.0, 2) * 3.0);
  EXPECT_GT(offs.back().p.tail<2>().norm(), 1e-5);
}

TEST(SoftTissue, ValidateNamesTheKey) {
  SoftTissueParams p;
  p.frequency_hz = 0.5;
  try {
    p.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("frequency_hz", 0), 0u);
  }
}

}  // namespace
}  // namespace armsim::sim
