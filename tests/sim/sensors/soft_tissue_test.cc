#include "sim/sensors/soft_tissue.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>
#include <string>
#include <vector>

#include "sim/run/run.h"
#include "sim/scenario/scenario.h"
#include "tracker/param_error.h"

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
  } catch (const tracker::ParamError& e) {
    EXPECT_EQ(e.field(), "frequency_hz");
  }
}

// ---- the band-limited random component (SoftTissueParams::random_*) ----

constexpr double kDeg = 3.14159265358979323846 / 180.0;

SoftTissueParams RandomParams(std::uint64_t seed) {
  SoftTissueParams p;
  p.random_rot_rms_rad = Eigen::Vector3d(4.0, 1.0, 1.0) * kDeg;
  p.random_disp_rms_m = Eigen::Vector3d(3e-3, 2e-3, 1e-3);
  p.random_band_hz = {0.5, 5.0};
  p.random_components = 16;
  p.random_seed = seed;
  return p;
}

// the rotation vector of q (|angle| < π)
Eigen::Vector3d LogQ(const Eigen::Quaterniond& q) {
  const Eigen::AngleAxisd aa(q);
  return aa.axis() * aa.angle();
}

// only the random component is on: its rotation is exp(φ), its displacement d
TEST(SoftTissueRandom, RealisedRmsMatchesTheRequest) {
  const SoftTissueParams p = RandomParams(7);
  ASSERT_FALSE(p.IsOff());
  ASSERT_NO_THROW(p.Validate());
  SoftTissue st(p);
  const double dt = 5e-3;  // the random motion is analytic: any step
  const int n = 120000;    // 600 s
  Eigen::Array3d sum_phi = Eigen::Array3d::Zero(), sum_phi2 = Eigen::Array3d::Zero(),
                 sum_d2 = Eigen::Array3d::Zero(), sum_d = Eigen::Array3d::Zero();
  for (int i = 0; i < n; ++i) {
    const TissueOffset off = st.Step(i == 0 ? 0.0 : dt, Eigen::Vector3d::Zero(), 0.0, 0.0, 0.0);
    const Eigen::Array3d phi = LogQ(off.q_site_sensor).array(), d = off.p.array();
    sum_phi += phi, sum_phi2 += phi * phi, sum_d += d, sum_d2 += d * d;
  }
  const Eigen::Array3d rms_phi = (sum_phi2 / n).sqrt(), rms_d = (sum_d2 / n).sqrt();
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(rms_phi[k] / p.random_rot_rms_rad[k], 1.0, 0.02) << "rotation axis " << k;
    EXPECT_NEAR(rms_d[k] / p.random_disp_rms_m[k], 1.0, 0.02) << "displacement axis " << k;
    EXPECT_LT(std::abs(sum_phi[k] / n), 0.02 * p.random_rot_rms_rad[k]);  // zero mean
    EXPECT_LT(std::abs(sum_d[k] / n), 0.02 * p.random_disp_rms_m[k]);
  }
  // the acceptance figures' 3-D displacement: the norm of the per-axis RMS
  EXPECT_NEAR(std::sqrt((sum_d2 / n).sum()), p.random_disp_rms_m.norm(), 0.02 * 3.74e-3);
}

TEST(SoftTissueRandom, SpectrumLiesInTheBand) {
  // by construction: N frequencies, one in the middle half of each sub-band, equal amplitudes
  std::mt19937_64 rng(3);
  const BandLimitedSignal s(2.0, 0.5, 5.0, 16, rng);
  const std::vector<double> f = s.frequencies_hz();
  ASSERT_EQ(f.size(), 16u);
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_GE(f[i], 0.5 + 4.5 * (i + 0.25) / 16 - 1e-12);
    EXPECT_LE(f[i], 0.5 + 4.5 * (i + 0.75) / 16 + 1e-12);
  }
  EXPECT_DOUBLE_EQ(s.amplitude(), 2.0 * std::sqrt(2.0 / 16));
  // and measured: a Hann-windowed DFT of the realised displacement and rotation, 100 s at 25 Hz
  SoftTissueParams p = RandomParams(11);
  p.random_band_hz = {1.0, 3.0};
  SoftTissue st(p);
  const double rate = 25.0, T = 100.0, pi = 3.14159265358979323846;
  const int m = static_cast<int>(rate * T);
  std::vector<double> x, y;
  for (int i = 0; i < m; ++i) {
    const TissueOffset off = st.Step(i == 0 ? 0.0 : 1.0 / rate, Eigen::Vector3d::Zero(), 0, 0, 0);
    const double w = 0.5 - 0.5 * std::cos(2.0 * pi * i / (m - 1));
    x.push_back(w * off.p.y());
    y.push_back(w * LogQ(off.q_site_sensor).x());
  }
  for (const std::vector<double>* sig : {&x, &y}) {
    double in_band = 0.0, out_band = 0.0;
    for (int k = 1; k < m / 2; ++k) {
      const double fk = k / T;
      std::complex<double> acc = 0.0;
      for (int i = 0; i < m; ++i) acc += (*sig)[i] * std::polar(1.0, -2.0 * pi * k * i / m);
      // the Hann window's main lobe is ±2 bins (0.02 Hz) wide
      ((fk >= 1.0 - 0.03 && fk <= 3.0 + 0.03) ? in_band : out_band) += std::norm(acc);
    }
    EXPECT_GT(in_band, 0.0);
    EXPECT_LT(out_band / in_band, 1e-4) << out_band / in_band;
  }
}

TEST(SoftTissueRandom, RotationVectorRateIsExact) {
  // a large, fast rotation vector: φ̇ itself would be wrong by ~½ φ×φ̇
  auto phi = [](double t) {
    return Eigen::Vector3d(1.1 * std::sin(2.0 * t), 0.7 * std::cos(3.0 * t), 0.4 + 0.5 * t);
  };
  auto dphi = [](double t) {
    return Eigen::Vector3d(2.2 * std::cos(2.0 * t), -2.1 * std::sin(3.0 * t), 0.5);
  };
  auto q = [&](double t) {
    const Eigen::Vector3d v = phi(t);
    return Eigen::Quaterniond(Eigen::AngleAxisd(v.norm(), v.normalized()));
  };
  for (double t : {0.1, 0.9, 1.7, 2.4}) {
    const double h = 1e-5;
    const Eigen::Vector3d w_fd = LogQ(q(t - h).conjugate() * q(t + h)) / (2 * h);
    const Eigen::Vector3d w = RotationVectorBodyRate(phi(t), dphi(t));
    EXPECT_LT((w - w_fd).norm(), 1e-6 * w.norm()) << w.transpose() << " vs " << w_fd.transpose();
    EXPECT_GT((w - dphi(t)).norm(), 0.1);
  }
  // and near zero (the series branch)
  const Eigen::Vector3d small(2e-5, -1e-5, 3e-5), ds(0.3, 0.2, -0.1);
  const Eigen::Vector3d w = RotationVectorBodyRate(small, ds);
  const Eigen::Vector3d series = ds - 0.5 * small.cross(ds) + small.cross(small.cross(ds)) / 6.0;
  EXPECT_LT((w - series).norm(), 1e-14);
}

// p, ṗ, p̈ and ω_rel against finite differences, the random motion composed with the twist
// (both exact, so the differences are O(h²))
TEST(SoftTissueRandom, DerivativesMatchFiniteDifferences) {
  SoftTissueParams p = RandomParams(5);
  p.random_rot_rms_rad *= 3.0;  // 12°: the composition's rate matters
  p.twist_rad_per_rad = 0.3;
  p.slide_m_per_rad = 0.01;
  SoftTissue st(p);
  std::vector<TissueOffset> offs;
  for (int i = 0; i < 6000; ++i) {
    const double t = i * kDt;
    offs.push_back(st.Step(i == 0 ? 0.0 : kDt, Eigen::Vector3d::Zero(), 0.8 + 0.6 * std::sin(2 * t),
                           1.2 * std::cos(2 * t), -2.4 * std::sin(2 * t)));
  }
  double worst_v = 0, worst_a = 0, worst_w = 0, scale_v = 0, scale_a = 0, scale_w = 0;
  for (int i = 1; i + 1 < static_cast<int>(offs.size()); ++i) {
    const Eigen::Vector3d v_fd = (offs[i + 1].p - offs[i - 1].p) / (2 * kDt);
    const Eigen::Vector3d a_fd = (offs[i + 1].pd - offs[i - 1].pd) / (2 * kDt);
    const Eigen::Vector3d w_fd =
        LogQ(offs[i - 1].q_site_sensor.conjugate() * offs[i + 1].q_site_sensor) / (2 * kDt);
    worst_v = std::max(worst_v, (v_fd - offs[i].pd).norm());
    worst_a = std::max(worst_a, (a_fd - offs[i].pdd).norm());
    worst_w = std::max(worst_w, (w_fd - offs[i].w_rel_sensor).norm());
    scale_v = std::max(scale_v, offs[i].pd.norm());
    scale_a = std::max(scale_a, offs[i].pdd.norm());
    scale_w = std::max(scale_w, offs[i].w_rel_sensor.norm());
  }
  // (ω·h)²/6 at 5 Hz and h = 1 ms: 1.6e-4
  EXPECT_LT(worst_v, 5e-4 * scale_v) << worst_v << " / " << scale_v;
  EXPECT_LT(worst_a, 5e-4 * scale_a) << worst_a << " / " << scale_a;
  EXPECT_LT(worst_w, 5e-4 * scale_w) << worst_w << " / " << scale_w;
  EXPECT_GT(scale_w, 0.5);
  // the signals of the moving sensor on a resting, gravity-free site are its own kinematics
  Eigen::Vector3d gyr, acc, mag;
  SensorSignalsWithOffset(offs[100], Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                          Eigen::Vector3d::Zero(), Eigen::Vector3d(20, 0, 40), gyr, acc, mag);
  EXPECT_TRUE(gyr.isApprox(offs[100].w_rel_sensor, 1e-12));
  EXPECT_TRUE(acc.isApprox(offs[100].q_site_sensor.conjugate() * offs[100].pdd, 1e-12));
}

// with the wobble and its rocking too: ω_rel as consistent as the wobble's own (the first test)
TEST(SoftTissueRandom, ComposesWithTheWobble) {
  SoftTissueParams p = RandomParams(9);
  p.frequency_hz = 10.0;
  p.rocking_rad_per_m = 8.7;
  p.twist_rad_per_rad = 0.05;
  SoftTissue st(p);
  std::vector<TissueOffset> offs;
  for (int i = 0; i < 3000; ++i) {
    const double t = i * kDt;
    const Eigen::Vector3d a(0.0, 3.0 * std::sin(4.0 * t), 2.0 * std::cos(3.0 * t));
    offs.push_back(st.Step(i == 0 ? 0.0 : kDt, a, 0.5 + 0.4 * std::sin(t), 0.4 * std::cos(t),
                           -0.4 * std::sin(t)));
  }
  double worst_w = 0;
  for (int i = 1000; i < 2999; ++i) {
    const Eigen::Vector3d w_fd =
        LogQ(offs[i - 1].q_site_sensor.conjugate() * offs[i + 1].q_site_sensor) / (2 * kDt);
    worst_w = std::max(worst_w, (w_fd - offs[i].w_rel_sensor).norm());
  }
  EXPECT_LT(worst_w, 2e-3);
}

TEST(SoftTissueRandom, DeterministicPerSeedAndAxesIndependent) {
  auto run = [](const SoftTissueParams& p) {
    SoftTissue st(p);
    std::vector<TissueOffset> v;
    for (int i = 0; i < 2000; ++i)
      v.push_back(st.Step(i == 0 ? 0.0 : kDt, Eigen::Vector3d::Zero(), 0, 0, 0));
    return v;
  };
  const auto a = run(RandomParams(1)), b = run(RandomParams(1)), c = run(RandomParams(2));
  double diff_ab = 0, diff_ac = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    diff_ab += (a[i].p - b[i].p).norm() +
               (a[i].q_site_sensor.coeffs() - b[i].q_site_sensor.coeffs()).norm();
    diff_ac += (a[i].p - c[i].p).norm() +
               (a[i].q_site_sensor.coeffs() - c[i].q_site_sensor.coeffs()).norm();
  }
  EXPECT_EQ(diff_ab, 0.0);
  EXPECT_GT(diff_ac, 1.0);
  // switching the displacement off leaves the rotation's realisation as it was, and vice versa
  SoftTissueParams rot_only = RandomParams(1), disp_only = RandomParams(1);
  rot_only.random_disp_rms_m.setZero();
  disp_only.random_rot_rms_rad.setZero();
  const auto r = run(rot_only), d = run(disp_only);
  for (std::size_t i = 0; i < a.size(); i += 97) {
    EXPECT_EQ(r[i].q_site_sensor.coeffs(), a[i].q_site_sensor.coeffs());
    EXPECT_EQ(r[i].p, Eigen::Vector3d::Zero());
    EXPECT_EQ(d[i].p, a[i].p);
    EXPECT_EQ(d[i].q_site_sensor.coeffs(), Eigen::Quaterniond::Identity().coeffs());
  }
}

// the model as it was before the random component, verbatim: with the new fields zero the new
// one must give bit-identical offsets, whatever the seed, band and component count
TissueOffset ReferenceStep(const SoftTissueParams& params, Eigen::Vector3d& p_, Eigen::Vector3d& v_,
                           double dt_s, const Eigen::Vector3d& a_site, double flex, double dflex,
                           double ddflex) {
  TissueOffset off;
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  if (params.frequency_hz > 0.0) {
    const double w0 = 6.283185307179586 * params.frequency_hz, z = params.damping_ratio;
    acc = -params.gain * a_site - 2.0 * z * w0 * v_ - w0 * w0 * p_;
    v_ += dt_s * acc;
    p_ += dt_s * v_;
    acc = -params.gain * a_site - 2.0 * z * w0 * v_ - w0 * w0 * p_;
  }
  off.p = p_;
  off.pd = v_;
  off.pdd = acc;
  off.p.x() += params.slide_m_per_rad * flex;
  off.pd.x() += params.slide_m_per_rad * dflex;
  off.pdd.x() += params.slide_m_per_rad * ddflex;
  const double k = params.rocking_rad_per_m;
  const double ax = params.twist_rad_per_rad * flex, dax = params.twist_rad_per_rad * dflex;
  const double ay = -k * p_.z(), day = -k * v_.z();
  const double az = k * p_.y(), daz = k * v_.y();
  const Eigen::AngleAxisd rx(ax, Eigen::Vector3d::UnitX()), ry(ay, Eigen::Vector3d::UnitY()),
      rz(az, Eigen::Vector3d::UnitZ());
  off.q_site_sensor = Eigen::Quaterniond(rx * ry * rz);
  const Eigen::Matrix3d Ry = ry.toRotationMatrix(), Rz = rz.toRotationMatrix();
  off.w_rel_sensor =
      Rz.transpose() * (Ry.transpose() * Eigen::Vector3d(dax, 0, 0) + Eigen::Vector3d(0, day, 0)) +
      Eigen::Vector3d(0, 0, daz);
  return off;
}

TEST(SoftTissueRandom, ZeroRandomLeavesTheOldModelUnchanged) {
  SoftTissueParams p;
  ASSERT_TRUE(p.IsOff());
  ASSERT_TRUE(SoftTissuePreset("upper_arm", p));
  p.random_seed = 12345;
  p.random_band_hz = {1.0, 2.0};
  p.random_components = 3;
  SoftTissue st(p);
  Eigen::Vector3d rp = Eigen::Vector3d::Zero(), rv = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3000; ++i) {
    const double t = i * kDt, dt = i == 0 ? 0.0 : kDt;
    const Eigen::Vector3d a(1.0 * std::sin(5 * t), 3.0 * std::sin(4.0 * t),
                            2.0 * std::cos(3.0 * t));
    const TissueOffset n =
        st.Step(dt, a, 0.5 + 0.4 * std::sin(t), 0.4 * std::cos(t), -0.4 * std::sin(t));
    const TissueOffset o = ReferenceStep(p, rp, rv, dt, a, 0.5 + 0.4 * std::sin(t),
                                         0.4 * std::cos(t), -0.4 * std::sin(t));
    ASSERT_EQ(n.p, o.p);
    ASSERT_EQ(n.pd, o.pd);
    ASSERT_EQ(n.pdd, o.pdd);
    ASSERT_EQ(n.q_site_sensor.coeffs(), o.q_site_sensor.coeffs());
    ASSERT_EQ(n.w_rel_sensor, o.w_rel_sensor);
  }
  // only the random component on: not off
  SoftTissueParams r;
  r.random_disp_rms_m.z() = 1e-3;
  EXPECT_FALSE(r.IsOff());
}

TEST(SoftTissueRandom, ValidateNamesTheFileKeys) {
  auto field = [](const SoftTissueParams& p) -> std::string {
    try {
      p.Validate();
    } catch (const tracker::ParamError& e) {
      return e.field();
    }
    return "";
  };
  SoftTissueParams p = RandomParams(1);
  EXPECT_EQ(field(p), "");
  p.random_rot_rms_rad.y() = -0.01;
  EXPECT_EQ(field(p), "random_rot_rms_deg");
  p = RandomParams(1);
  p.random_disp_rms_m.x() = std::nan("");
  EXPECT_EQ(field(p), "random_disp_rms_mm");
  p = RandomParams(1);
  p.random_band_hz = {5.0, 5.0};
  EXPECT_EQ(field(p), "random_band_hz");
  p.random_band_hz = {0.0, 5.0};
  EXPECT_EQ(field(p), "random_band_hz");
  p.random_band_hz = {1.0, 60.0};
  EXPECT_EQ(field(p), "random_band_hz");
  p = RandomParams(1);
  p.random_components = 0;
  EXPECT_EQ(field(p), "random_components");
  p.random_components = 201;
  EXPECT_EQ(field(p), "random_components");
}

// ---- the scenario keys and the run ----

const std::string kSquare = std::string(ARMSIM_SOURCE_DIR) + "/scenarios/paper_square.yaml";

TEST(SoftTissueRandom, ScenarioKeysInFileUnits) {
  const Scenario sc = LoadScenario(
      kSquare, {"imu.upper.soft_tissue.random_rot_rms_deg=[4, 1, 1]",
                "imu.upper.soft_tissue.random_disp_rms_mm=[3, 2, 1]",
                "imu.upper.soft_tissue.random_band_hz=[0.5, 5]",
                "imu.upper.soft_tissue.random_components=20", "imu.fore.soft_tissue.preset=forearm",
                "imu.fore.soft_tissue.random_disp_rms_3d_mm=3"});
  const SoftTissueParams& u = sc.upper.soft_tissue;
  EXPECT_TRUE(u.random_rot_rms_rad.isApprox(Eigen::Vector3d(4, 1, 1) * kDeg, 1e-15));
  EXPECT_TRUE(u.random_disp_rms_m.isApprox(Eigen::Vector3d(3e-3, 2e-3, 1e-3), 1e-15));
  EXPECT_EQ(u.random_band_hz[0], 0.5);
  EXPECT_EQ(u.random_band_hz[1], 5.0);
  EXPECT_EQ(u.random_components, 20);
  EXPECT_EQ(u.frequency_hz, 0.0);  // no preset: no wobble
  const SoftTissueParams& f = sc.fore.soft_tissue;
  EXPECT_EQ(f.frequency_hz, 14.0);                       // the preset stays
  EXPECT_NEAR(f.random_disp_rms_m.norm(), 3e-3, 1e-15);  // a total 3-D RMS, isotropic
  EXPECT_NEAR(f.random_disp_rms_m.x(), 3e-3 / std::sqrt(3.0), 1e-15);
  EXPECT_EQ(f.random_rot_rms_rad, Eigen::Vector3d::Zero());
  EXPECT_EQ(sc.fore.Description().find("+tissue:forearm*") != std::string::npos, true);
}

TEST(SoftTissueRandom, ScenarioKeysAreValidated) {
  auto error = [](const std::string& set) -> std::string {
    try {
      LoadScenario(kSquare, {set});
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  };
  const std::pair<const char*, const char*> cases[] = {
      {"imu.upper.soft_tissue.random_rot_rms_deg=[4, -1, 1]", "random_rot_rms_deg: must be"},
      {"imu.upper.soft_tissue.random_rot_rms_deg=[4, 1]",
       "random_rot_rms_deg: expected a list of 3"},
      {"imu.upper.soft_tissue.random_rot_rms_deg=[4, .nan, 1]", "must be finite"},
      {"imu.upper.soft_tissue.random_disp_rms_mm=[3, 3, 300]", "random_disp_rms_mm: must be"},
      {"imu.upper.soft_tissue.random_disp_rms_3d_mm=-1", "random_disp_rms_3d_mm: must be"},
      {"imu.upper.soft_tissue.random_band_hz=[5, 0.5]", "random_band_hz: must be"},
      {"imu.upper.soft_tissue.random_band_hz=[0, 5]", "random_band_hz: must be"},
      {"imu.upper.soft_tissue.random_band_hz=[1, 51]", "random_band_hz: must be"},
      {"imu.upper.soft_tissue.random_band_hz=[1]", "random_band_hz: expected [low, high]"},
      {"imu.upper.soft_tissue.random_components=0", "random_components: must be in [1, 200]"},
      {"imu.upper.soft_tissue.random_components=2.5", "random_components: expected an integer"},
      {"imu.upper.soft_tissue.random_seed=3", "random_seed: unknown key"},
  };
  for (const auto& [set, want] : cases) {
    const std::string e = error(set);
    EXPECT_NE(e.find(want), std::string::npos) << set << " → " << e;
    EXPECT_NE(e.find("imu.upper.soft_tissue."), std::string::npos) << e;
  }
  // per axis and total together: ambiguous
  try {
    LoadScenario(kSquare, {"imu.upper.soft_tissue.random_disp_rms_mm=[1, 1, 1]",
                           "imu.upper.soft_tissue.random_disp_rms_3d_mm=3"});
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("not both"), std::string::npos) << e.what();
  }
}

// the run: its seed picks the realisation (stream seed_stream::kSoftTissue + unit), and the IMU's
// true orientation moves on its segment by the requested RMS
TEST(SoftTissueRandom, RunSeedGivesTheRealisation) {
  const std::vector<std::string> set = {"imu.upper.soft_tissue.random_rot_rms_deg=[4, 1, 1]",
                                        "imu.fore.soft_tissue.random_rot_rms_deg=[2, 0.5, 0.5]"};
  const Scenario sc = LoadScenario(kSquare, set), plain = LoadScenario(kSquare);
  const RunResult r0 = RunScenario(plain), r1 = RunScenario(sc, 1), r1b = RunScenario(sc, 1),
                  r2 = RunScenario(sc, 2);
  ASSERT_EQ(r0.truth.size(), r1.truth.size());
  ASSERT_EQ(r1.truth.size(), r2.truth.size());
  Eigen::Array3d ss_u = Eigen::Array3d::Zero(), ss_f = Eigen::Array3d::Zero();
  double diff12 = 0.0;
  for (std::size_t i = 0; i < r1.truth.size(); ++i) {
    const TruthSample &a = r0.truth[i], &b = r1.truth[i];
    // the segments move as without the artefact; the sensors move on them
    EXPECT_TRUE(a.q_world_upper.isApprox(b.q_world_upper, 1e-12));
    EXPECT_EQ(b.q_world_imu_upper.coeffs(), r1b.truth[i].q_world_imu_upper.coeffs());
    // site ← sensor: (world ← site)⁻¹ · (world ← sensor)
    ss_u += LogQ(a.q_world_imu_upper.conjugate() * b.q_world_imu_upper).array().square();
    ss_f += LogQ(a.q_world_imu_fore.conjugate() * b.q_world_imu_fore).array().square();
    diff12 += b.q_world_imu_upper.angularDistance(r2.truth[i].q_world_imu_upper);
  }
  const double n = static_cast<double>(r1.truth.size());
  const Eigen::Array3d rms_u = (ss_u / n).sqrt() / kDeg, rms_f = (ss_f / n).sqrt() / kDeg;
  // a ~24 s run: the realised RMS is that of a finite window (±15 %)
  EXPECT_NEAR(rms_u[0], 4.0, 0.6) << rms_u.transpose();
  EXPECT_NEAR(rms_u[1], 1.0, 0.15) << rms_u.transpose();
  EXPECT_NEAR(rms_u[2], 1.0, 0.15) << rms_u.transpose();
  EXPECT_NEAR(rms_f[0], 2.0, 0.3) << rms_f.transpose();
  EXPECT_NEAR(rms_f[1], 0.5, 0.075) << rms_f.transpose();
  EXPECT_GT(diff12 / n, 0.5 * kDeg);  // another seed, another realisation
}

// an existing scenario with the old presets: the run is as before, whatever the seed (the seed
// only draws the random component, which is off)
TEST(SoftTissueRandom, PresetsAloneIgnoreTheTissueSeed) {
  const Scenario sc =
      LoadScenario(kSquare, {"imu.upper.soft_tissue=upper_arm", "imu.fore.soft_tissue=forearm"});
  const RunResult a = RunScenario(sc, 1), b = RunScenario(sc, 2);
  ASSERT_EQ(a.upper.size(), b.upper.size());
  for (std::size_t i = 0; i < a.upper.size(); ++i) {
    ASSERT_EQ(a.upper[i].gyr_radps, b.upper[i].gyr_radps);
    ASSERT_EQ(a.fore[i].acc_mps2, b.fore[i].acc_mps2);
  }
  EXPECT_EQ(a.metrics["orientation"].dump(), b.metrics["orientation"].dump());
}

}  // namespace
}  // namespace armsim::sim

namespace armsim::sim {
namespace {

// the foam mount: a slower, weaker-damped, more rocking spring than either skin preset, and a
// random rocking of its own; an unknown name is not a preset
TEST(SoftTissuePresets, FoamIsSofterAndSlowerThanSkin) {
  SoftTissueParams foam, skin;
  ASSERT_TRUE(SoftTissuePreset("foam", foam));
  for (const char* name : {"upper_arm", "forearm"}) {
    ASSERT_TRUE(SoftTissuePreset(name, skin));
    EXPECT_LT(foam.frequency_hz, skin.frequency_hz) << name;
    EXPECT_LT(foam.damping_ratio, skin.damping_ratio) << name;
    EXPECT_GT(foam.rocking_rad_per_m, skin.rocking_rad_per_m) << name;
  }
  EXPECT_TRUE(foam.HasRandom());
  EXPECT_FALSE(foam.IsOff());
  EXPECT_FALSE(SoftTissuePreset("velcro", skin));
}

}  // namespace
}  // namespace armsim::sim
