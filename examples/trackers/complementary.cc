// Example armsim external tracker: one complementary filter per IMU (C++17, standard library
// only), the same program as complementary.py (see it and README.md): both IMUs' samples as CSV
// on stdin, one row of sensor -> NED quaternions per upper-arm sample on stdout.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <string>

namespace {
using V = std::array<double, 3>;
using Q = std::array<double, 4>;  // w, x, y, z
constexpr double kTauS = 1.0;     // the correction's time constant, s
const char* const kIn =
    "imu,t_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2,mag_x_uT,"
    "mag_y_uT,mag_z_uT";

double Dot(V a, V b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V Scale(V a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
V Cross(V a, V b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Q Mul(Q a, Q b) {  // a ⊗ b
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}
Q Unit(Q q, double sign = 1) {
  const double s = sign / std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  return {q[0] * s, q[1] * s, q[2] * s, q[3] * s};
}
Q Exp(V r) {  // rotation vector (rad) -> unit quaternion
  const double a = std::sqrt(Dot(r, r)), s = a > 1e-12 ? std::sin(a / 2) / a : 0.5;
  return {std::cos(a / 2), r[0] * s, r[1] * s, r[2] * s};
}
// sensor -> NED from acc (specific force: up) and mag (north, down); false where undefined
bool Triad(V acc, V mag, Q& q) {
  const double na = std::sqrt(Dot(acc, acc)), nm = std::sqrt(Dot(mag, mag));
  if (!(na > 0 && na < HUGE_VAL && nm > 0 && nm < HUGE_VAL)) return false;
  V down = Scale(acc, -1 / na), east = Cross(down, Scale(mag, 1 / nm));
  if (!(Dot(east, east) > 1e-12)) return false;
  east = Scale(east, 1 / std::sqrt(Dot(east, east)));
  const std::array<V, 3> R = {Cross(east, down), east, down};  // rows: north, east, down (sensor)
  const double tr = R[0][0] + R[1][1] + R[2][2];  // Shepperd: from the largest component
  const int a = R[2][2] > std::max(R[0][0], R[1][1]) ? 2 : R[1][1] > R[0][0], b = (a + 1) % 3,
            c = (a + 2) % 3;
  q = {1 + tr, R[2][1] - R[1][2], R[0][2] - R[2][0], R[1][0] - R[0][1]};
  if (tr <= R[a][a])
    q[0] = R[c][b] - R[b][c], q[a + 1] = 1 + 2 * R[a][a] - tr, q[b + 1] = R[a][b] + R[b][a],
    q[c + 1] = R[a][c] + R[c][a];
  q = Unit(q);
  return true;
}
struct Filter {
  Q q{1, 0, 0, 0};
  double t = 0;
  bool started = false, aligned = false;
  void Update(double t_s, V gyr, V acc, V mag, double g) {
    const double dt = started ? t_s - t : 0;
    t = started && t > t_s ? t : t_s, started = true;
    if (dt > 0 && std::isfinite(Dot(gyr, gyr)))
      q = Mul(q, Exp(Scale(gyr, dt)));  // q ⊗ exp(ω dt / 2)
    Q m;
    const bool measured = Triad(acc, mag, m);
    if (measured && !aligned) {  // start from the first TRIAD orientation
      q = m, aligned = true;
    } else if (measured && dt > 0 &&
               std::abs(std::sqrt(Dot(acc, acc)) - g) <= 0.2 * g) {  // not while moving
      const Q d = Mul({q[0], -q[1], -q[2], -q[3]}, m);  // q⁻¹ ⊗ m: slerp toward m by dt / (τ + dt)
      const double sg = d[0] < 0 ? -1 : 1, s = std::sqrt(d[1] * d[1] + d[2] * d[2] + d[3] * d[3]);
      const double k = dt / (kTauS + dt) * sg * (s > 1e-12 ? 2 * std::atan2(s, sg * d[0]) / s : 2);
      q = Mul(q, Exp({d[1] * k, d[2] * k, d[3] * k}));
    }
    q = Unit(q);
  }
};
struct Pending {
  double t;
  std::string text;
  Q q;
};  // an upper row waiting for the forearm
}  // namespace

int main() {
  std::ios::sync_with_stdio(false);
  std::string line;
  double g = 9.80665, v[10];
  while (std::getline(std::cin, line) && line.rfind('#', 0) == 0)  // '# key: value' lines
    if (line.rfind("# gravity_mps2:", 0) == 0) g = std::strtod(line.c_str() + 15, nullptr);
  if (line.erase(line.find_last_not_of('\r') + 1) != kIn) {
    std::fprintf(stderr, "armsim-example-complementary: expected the header %s, got '%.200s'\n",
                 kIn, line.c_str());
    return 1;
  }
  std::printf(
      "t_s,q_world_upper_w,q_world_upper_x,q_world_upper_y,q_world_upper_z,q_world_fore_w,"
      "q_world_fore_x,q_world_fore_y,q_world_fore_z\n");
  std::fflush(stdout);
  Filter upper, fore;
  std::deque<Pending> pending;
  long rows = 0;
  auto emit = [&](double before) {  // the rows up to `before`, with the forearm's newest estimate
    for (; !pending.empty() && fore.started && pending.front().t <= before; pending.pop_front()) {
      const Q u = Unit(pending.front().q, pending.front().q[0] < 0 ? -1 : 1),
              f = Unit(fore.q, fore.q[0] < 0 ? -1 : 1);
      std::printf("%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                  pending.front().text.c_str(), u[0], u[1], u[2], u[3], f[0], f[1], f[2], f[3]);
      if (++rows % 256 == 0) std::fflush(stdout);
    }
  };
  while (std::getline(std::cin, line)) {
    line.erase(line.find_last_not_of('\r') + 1);
    const std::size_t comma = line.find(',');
    const std::string imu = line.substr(0, comma);
    bool ok = comma != std::string::npos && (imu == "upper" || imu == "fore");
    const char* s = ok ? line.c_str() + comma + 1 : nullptr;
    const char* t_end = s;
    for (int i = 0; ok && i < 10; ++i) {  // t_s and 9 numbers
      char* e;
      v[i] = std::strtod(s, &e);
      ok = e != s && *e == (i < 9 ? ',' : '\0'), t_end = i == 0 ? e : t_end, s = e + 1;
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
  fore.started = true;  // at the end: the forearm's latest (identity if it sent nothing)
  emit(HUGE_VAL);
  std::fflush(stdout);
  return 0;
}
