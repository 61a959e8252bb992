#include "sim/sensors/magnetic_field.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace armsim::sim {
namespace {

// a dipole's field in closed form: on its axis 2·0.1·m/r³ along m, on its equator −0.1·m/r³
// (µT, m in A·m², r in m); gradients add G·p; nothing at all when off
TEST(FieldSources, DipoleAxisAndEquatorInClosedForm) {
  FieldSources f;
  EXPECT_TRUE(f.IsOff());
  f.dipoles.push_back({Eigen::Vector3d(0.1, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0, 2.0)});
  EXPECT_FALSE(f.IsOff());
  const double r = 0.25;
  EXPECT_LT(
      (f.At(Eigen::Vector3d(0.1, 0.0, r)) - Eigen::Vector3d(0, 0, 0.2 * 2.0 / (r * r * r))).norm(),
      1e-12);
  EXPECT_LT(
      (f.At(Eigen::Vector3d(0.1 + r, 0.0, 0.0)) - Eigen::Vector3d(0, 0, -0.1 * 2.0 / (r * r * r)))
          .norm(),
      1e-12);
  // inside the 1 cm floor the field stays finite
  EXPECT_TRUE(f.At(Eigen::Vector3d(0.1, 0.0, 0.0)).allFinite());
  FieldSources g;
  g.gradient_uT_per_m << 1, 2, 0, 2, -3, 0, 0, 0, 2;
  EXPECT_LT((g.At(Eigen::Vector3d(1, 1, 1)) - Eigen::Vector3d(3, -1, 2)).norm(), 1e-12);
}

// outside its source a dipole's field is divergence- and curl-free (Maxwell): central differences
TEST(FieldSources, DipoleFieldIsDivergenceAndCurlFree) {
  FieldSources f;
  f.dipoles.push_back({Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.3, -1.0, 2.0)});
  const double h = 1e-5;
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.2, 0.1, -0.3), Eigen::Vector3d(-0.15, 0.25, 0.05)}) {
    Eigen::Matrix3d J;  // J(i, j) = ∂B_i/∂p_j
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[j] = h;
      J.col(j) = (f.At(p + e) - f.At(p - e)) / (2 * h);
    }
    const double scale = J.cwiseAbs().maxCoeff();
    EXPECT_LT(std::abs(J.trace()) / scale, 1e-6);
    EXPECT_LT((J - J.transpose()).cwiseAbs().maxCoeff() / scale, 1e-6);
  }
}

}  // namespace
}  // namespace armsim::sim
