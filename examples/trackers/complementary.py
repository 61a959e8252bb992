#!/usr/bin/env python3
"""Example armsim external tracker: one complementary filter per IMU (Python 3, numpy only).

stdin: '# key: value' lines, the CSV header IN_HEADER, then both IMUs' samples ('upper', 'fore') in
time order. stdout: OUT_HEADER, then one row per upper-arm sample: both sensors' sensor -> NED
quaternions (scalar first, w >= 0), the forearm's at its newest sample at or before that time.
Each filter integrates the gyro and pulls toward the accelerometer + magnetometer (TRIAD)
orientation with a time constant of TAU_S. complementary.cc is the same program in C++.
"""
import collections
import sys
import numpy as np

IN_HEADER = ("imu,t_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2,"
             "mag_x_uT,mag_y_uT,mag_z_uT")
OUT_HEADER = ("t_s,q_world_upper_w,q_world_upper_x,q_world_upper_y,q_world_upper_z,"
              "q_world_fore_w,q_world_fore_x,q_world_fore_y,q_world_fore_z")
TAU_S = 1.0  # the correction's time constant, s

def cross(a, b):  # np.cross is ten times slower on 3-vectors
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])

def mul(a, b):  # quaternion product a ⊗ b
    return np.array([a[0] * b[0] - a[1:] @ b[1:], *(a[0] * b[1:] + b[0] * a[1:] + cross(a[1:], b[1:]))])

def exp_q(r):  # rotation vector (rad) -> unit quaternion
    a = np.sqrt(r @ r)
    return np.array([np.cos(a / 2), *(r * (np.sin(a / 2) / a if a > 1e-12 else 0.5))])

def triad(acc, mag):  # sensor -> NED from acc (specific force: up), mag (north, down); None: undefined
    na, nm = np.sqrt(acc @ acc), np.sqrt(mag @ mag)
    if not (0 < na < np.inf and 0 < nm < np.inf):
        return None
    down = -acc / na
    east = cross(down, mag / nm)
    if not east @ east > 1e-12:
        return None
    east = east / np.sqrt(east @ east)
    R = np.array([cross(east, down), east, down])  # rows: north, east, down in sensor coordinates
    tr, a = np.trace(R), int(np.argmax(np.diag(R)))  # Shepperd: from the largest component
    b, c, q = (a + 1) % 3, (a + 2) % 3, np.array([1 + tr, R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if tr <= R[a, a]:
        q[[0, a + 1, b + 1, c + 1]] = R[c, b] - R[b, c], 1 + 2 * R[a, a] - tr, R[a, b] + R[b, a], R[a, c] + R[c, a]
    return q / np.sqrt(q @ q)

class Filter:
    def __init__(self):
        self.q, self.t, self.aligned = np.array([1.0, 0, 0, 0]), None, False

    def update(self, t, gyr, acc, mag, g):
        dt, self.t = (0.0, t) if self.t is None else (t - self.t, max(self.t, t))
        if dt > 0 and np.isfinite(gyr @ gyr):
            self.q = mul(self.q, exp_q(gyr * dt))  # q ⊗ exp(ω dt / 2)
        m = triad(acc, mag)
        if m is not None and not self.aligned:  # start from the first TRIAD orientation
            self.q, self.aligned = m, True
        elif m is not None and dt > 0 and abs(np.sqrt(acc @ acc) - g) <= 0.2 * g:  # not while moving
            d = mul(self.q * [1, -1, -1, -1], m)  # q⁻¹ ⊗ m: slerp toward m by dt / (τ + dt)
            d, s = d * (-1 if d[0] < 0 else 1), np.sqrt(d[1:] @ d[1:])
            k = dt / (TAU_S + dt) * (2 * np.arctan2(s, d[0]) / s if s > 1e-12 else 2)
            self.q = mul(self.q, exp_q(k * d[1:]))
        self.q = self.q / np.sqrt(self.q @ self.q)

def main():
    g, lines = 9.80665, iter(sys.stdin)
    for line in lines:  # '# key: value' lines (only gravity_mps2 is used), then the header
        if line.startswith("#"):
            key, _, value = line[1:].partition(":")
            g = float(value) if key.strip() == "gravity_mps2" else g
        elif line.rstrip("\r\n") == IN_HEADER:
            break
        else:
            sys.exit(f"complementary.py: expected the header {IN_HEADER}, got {line.strip()[:200]!r}")
    f = {"upper": Filter(), "fore": Filter()}
    pending, fore_seen, rows = collections.deque(), False, 0  # upper rows (t, t text, q) waiting
    print(OUT_HEADER, flush=True)

    def emit(before):  # the rows up to `before`, with the forearm's newest estimate
        nonlocal rows
        while pending and fore_seen and pending[0][0] <= before:
            _, text, q = pending.popleft()
            qs = (*(q if q[0] >= 0 else -q), *(f["fore"].q if f["fore"].q[0] >= 0 else -f["fore"].q))
            sys.stdout.write(text + "".join(",%.17g" % v for v in qs) + "\n")
            rows += 1
            if rows % 256 == 0:
                sys.stdout.flush()

    for line in lines:
        c = line.rstrip("\r\n").split(",")
        if len(c) != 11 or c[0] not in f:
            sys.exit(f"complementary.py: bad row {line.strip()[:200]!r}")
        t, v = float(c[1]), np.array(c[2:], dtype=float).reshape(3, 3)
        emit(np.nextafter(t, -np.inf))  # rows before t: the forearm's estimate is its newest
        f[c[0]].update(t, *v, g)
        if c[0] == "upper":
            pending.append((t, c[1], f["upper"].q))
        else:
            fore_seen = True
            emit(t)
    fore_seen = True  # at the end: the forearm's latest (identity if it sent nothing)
    emit(np.inf)
    sys.stdout.flush()

if __name__ == "__main__":
    main()
