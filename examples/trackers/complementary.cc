// Example armsim external tracker: one complementary filter per IMU (C++17 and Eigen), the same
// program as complementary.py (README.md): both IMUs' samples as CSV on stdin, one row of
// sensor -> NED quaternions per upper-arm sample on stdout.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <string>

namespace {
using Eigen::Quaterniond, Eigen::Vector3d;
constexpr double kTauS = 1.0;  // the correction's time constant, s
const char* const kIn =
    "imu,t_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2,mag_x_uT,"
    "mag_y_uT,mag_z_uT";

// sensor -> NED from acc (specific force: up) and mag (north, down); false where undefined
bool Triad(const Vector3d& acc, const Vector3d& mag, Quaterniond& q) {
  if (!(acc.norm() > 0 && acc.allFinite() && mag.norm() > 0 && mag.allFinite())) return false;
  const Vector3d down = -acc.normalized(), east = down.cross(mag.normalized());
  if (!(east.squaredNorm() > 1e-12)) return false;
  Eigen::Matrix3d r;  // rows: north, east, down in sensor coordinates
  r << east.normalized().cross(down).transpose(), east.normalized().transpose(), down.transpose();
  q = Quaterniond(r).normalized();  // r is R_world_sensor
  return true;
}

struct Filter {
  Quaterniond q = Quaterniond::Identity();
  double t = 0;
  bool started = false, aligned = false;
  void Update(double t_s, const Vector3d& gyr, const Vector3d& acc, const Vector3d& mag, double g) {
    const double dt = started ? t_s - t : 0;
    t = started ? std::max(t, t_s) : t_s, started = true;
    if (dt > 0 && gyr.allFinite() && gyr.norm() > 0)  // q ⊗ exp(ω dt / 2)
      q = q * Quaterniond(Eigen::AngleAxisd(gyr.norm() * dt, gyr.normalized()));
    Quaterniond m;
    if (!Triad(acc, mag, m)) return;
    if (!aligned) {  // start from the first TRIAD orientation
      q = m, aligned = true;
    } else if (dt > 0 && std::abs(acc.norm() - g) <= 0.2 * g) {  // not while moving
      q = q.slerp(dt / (kTauS + dt), m);                         // toward m by dt / (τ + dt)
    }
    q.normalize();
  }
};
struct Pending {  // an upper row waiting for the forearm's estimate at its time
  double t;
  std::string text;
  Quaterniond q;
};
void Print(const Quaterniond& q) {  // ",w,x,y,z" with w ≥ 0
  const double s = q.w() < 0 ? -1 : 1;
  std::printf(",%.17g,%.17g,%.17g,%.17g", s * q.w(), s * q.x(), s * q.y(), s * q.z());
}
}  // namespace

int main() {
  std::ios::sync_with_stdio(false);
  std::string line;
  double g = 9.80665, v[10];
  while (std::getline(std::cin, line) && line.rfind('#', 0) == 0)  // '# key: value' lines
    if (line.rfind("# gravity_mps2:", 0) == 0) g = std::strtod(line.c_str() + 15, nullptr);
  if (line.erase(line.find_last_not_of('\r') + 1) != kIn) {
    std::fprintf(stderr, "armsim-example-complementary: expected the header %s\n", kIn);
    return 1;
  }
  std::printf(
      "t_s,q_world_upper_w,q_world_upper_x,q_world_upper_y,q_world_upper_z,"
      "q_world_fore_w,q_world_fore_x,q_world_fore_y,q_world_fore_z\n");
  Filter upper, fore;
  std::deque<Pending> pending;
  long rows = 0;
  auto emit = [&](double before) {  // the rows up to `before`, with the forearm's newest estimate
    for (; !pending.empty() && fore.started && pending.front().t <= before; pending.pop_front()) {
      std::printf("%s", pending.front().text.c_str());
      Print(pending.front().q), Print(fore.q), std::printf("\n");
      if (++rows % 256 == 0) std::fflush(stdout);
    }
  };
  while (std::getline(std::cin, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t comma = line.find(',');
    const std::string imu = line.substr(0, comma);
    bool ok = comma != std::string::npos && (imu == "upper" || imu == "fore");
    const char *s = ok ? line.c_str() + comma + 1 : nullptr, *t_end = s;
    for (int i = 0; ok && i < 10; ++i) {  // t_s and 9 numbers
      char* e;
      v[i] = std::strtod(s, &e);
      ok = e != s && *e == (i < 9 ? ',' : '\0');
      t_end = i == 0 ? e : t_end, s = e + 1;
    }
    if (!ok) {
      std::fprintf(stderr, "armsim-example-complementary: bad row '%.200s'\n", line.c_str());
      return 1;
    }
    emit(std::nextafter(v[0], -HUGE_VAL));  // rows before t: the forearm's estimate is its newest
    (imu == "upper" ? upper : fore)
        .Update(v[0], {v[1], v[2], v[3]}, {v[4], v[5], v[6]}, {v[7], v[8], v[9]}, g);
    if (imu == "upper")
      pending.push_back({v[0], std::string(line.c_str() + comma + 1, t_end), upper.q});
    else
      emit(v[0]);
  }
  fore.started = true;  // at the end: the forearm's latest (identity if it sent none)
  emit(HUGE_VAL);
  std::fflush(stdout);
  return 0;
}
