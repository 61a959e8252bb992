#include "tracker/orientation_smoother.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "tracker/rotation.h"

namespace armsim::tracker {
namespace {

constexpr double kExactTol_rad = 1e-12;  // a fit that should reproduce its input: rounding only

const Eigen::Quaterniond kQ0 = QuatFromEuler({0.4, -0.2, 1.3});
const Eigen::Vector3d kAxis = Eigen::Vector3d(0.2, 0.9, -0.4).normalized();

// the orientation after turning by angle_rad about kAxis from kQ0.
Eigen::Quaterniond About(double angle_rad) {
  return kQ0 * QuatFromRotationVector(kAxis * angle_rad);
}

// the smoother at sample `c` of a uniformly sampled angle sequence.
Eigen::Quaterniond SmoothAt(OrientationSmoother& s, const std::vector<double>& angle_rad,
                            double dt_s, std::size_t c) {
  s.Begin(c * dt_s, About(angle_rad[c]));
  for (std::size_t j = 0; j < angle_rad.size(); ++j) s.Add(j * dt_s, About(angle_rad[j]));
  return s.Result();
}

TEST(OrientationSmootherTest, KeepsAQuadraticTurnExactly) {
  // a turn about a fixed axis whose angle is quadratic in time (an arm that accelerates): the
  // fit reproduces it at every centre, ends included, whatever σ.
  constexpr double kDt_s = 0.01;
  std::vector<double> angle;
  for (int k = 0; k < 200; ++k) {
    const double t = k * kDt_s;
    angle.push_back(0.3 + 0.8 * t - 0.5 * t * t);  // within a window: far below π
  }
  for (double sigma : {0.05, 0.15, 0.4}) {
    OrientationSmoother s(sigma);
    for (std::size_t c : {0u, 7u, 100u, 199u}) {
      EXPECT_LE(SmoothAt(s, angle, kDt_s, c).angularDistance(About(angle[c])), kExactTol_rad)
          << "sigma " << sigma << ", sample " << c;
    }
  }
}

// the smoother's response to a sinusoid of f_hz, from its equivalent kernel: the weights ℓ_j with
// value = Σ ℓ_j·v_j, ℓ_j = w_j·e₀ᵀ·S⁻¹·φ_j over the uniform grid within 3σ. Untruncated, it is
// (1 + (ωσ)²/2)·exp(−(ωσ)²/2); the cut at 3σ lifts it by up to 0.05 near 2 Hz (σ = 0.15 s).
double KernelResponse(double f_hz, double sigma_s, double dt_s) {
  const int reach = static_cast<int>(std::floor(3.0 * sigma_s / dt_s + 1e-9));
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (int j = -reach; j <= reach; ++j) {
    const double x = j * dt_s / sigma_s;
    const Eigen::Vector3d phi(1.0, x, x * x);
    S += std::exp(-0.5 * x * x) * phi * phi.transpose();
  }
  const Eigen::Vector3d row = S.inverse().row(0).transpose();
  double h = 0.0;
  for (int j = -reach; j <= reach; ++j) {
    const double x = j * dt_s / sigma_s;
    h += std::exp(-0.5 * x * x) * row.dot(Eigen::Vector3d(1.0, x, x * x)) *
         std::cos(2.0 * kPi * f_hz * j * dt_s);
  }
  return h;
}

TEST(OrientationSmootherTest, PassesSlowMotionAndTakesOutFastWobble) {
  constexpr double kDt_s = 0.01, kSigma_s = 0.15, kAmp_rad = 0.05, kTol = 0.005;
  OrientationSmoother s(kSigma_s);
  for (double f_hz : {0.3, 1.0, 2.0, 3.0, 5.0}) {
    const double omega = 2.0 * kPi * f_hz;
    std::vector<double> angle;
    for (int k = 0; k < 600; ++k) angle.push_back(kAmp_rad * std::sin(omega * k * kDt_s));
    // out / in over the interior, by least squares on the input's shape
    double num = 0.0, den = 0.0;
    for (std::size_t c = 100; c < 500; ++c) {
      const Eigen::Quaterniond out = SmoothAt(s, angle, kDt_s, c);
      const Eigen::AngleAxisd turned(kQ0.conjugate() * out);
      const double out_rad = turned.angle() * turned.axis().dot(kAxis);
      num += out_rad * angle[c], den += angle[c] * angle[c];
    }
    EXPECT_NEAR(num / den, KernelResponse(f_hz, kSigma_s, kDt_s), kTol) << f_hz << " Hz";
    // what the choice of σ = 0.15 s is for: an arm's motion passes, a skin wobble does not
    if (f_hz <= 0.3) {
      EXPECT_GE(num / den, 0.99);
    }
    if (f_hz >= 3.0) {
      EXPECT_LE(std::abs(num / den), 0.1);
    }
  }
}

TEST(OrientationSmootherTest, FewSamplesFallBackToTheMeanOrTheCentre) {
  OrientationSmoother s(0.1);
  s.Begin(1.0, About(0.2));
  EXPECT_LE(s.Result().angularDistance(About(0.2)), kExactTol_rad);  // nothing added
  s.Add(1.0, About(0.2));
  s.Add(1.05, About(0.4));  // two times: no quadratic, the weighted mean
  const double w = std::exp(-0.5 * 0.25);
  const double mean_rad = 0.2 + (w * 0.2) / (1.0 + w);
  EXPECT_LE(s.Result().angularDistance(About(mean_rad)), 1e-9);
  s.Add(5.0, About(3.0));  // out of reach (3σ): ignored
  EXPECT_LE(s.Result().angularDistance(About(mean_rad)), 1e-9);
}

TEST(OrientationSmootherTest, HandlesTheQuaternionSignAndRejectsABadSigma) {
  OrientationSmoother s(0.1);
  s.Begin(0.0, About(0.1));
  for (int k = -5; k <= 5; ++k) {
    Eigen::Quaterniond q = About(0.1);
    if (k % 2 != 0) q.coeffs() = -q.coeffs();  // the same rotation
    s.Add(0.02 * k, q);
  }
  EXPECT_LE(s.Result().angularDistance(About(0.1)), kExactTol_rad);
  EXPECT_THROW(OrientationSmoother(0.0), std::invalid_argument);
  EXPECT_THROW(OrientationSmoother(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace armsim::tracker
