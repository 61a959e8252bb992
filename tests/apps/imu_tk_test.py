"""`armsim calibrate` on IMU-TK's real Xsens recording against IMU-TK's own calibration of it.

IMU-TK (Tedaldi, Pretto & Menegatti, ICRA 2014) fits a = T·K·(raw − b): T upper-triangular with
a unit diagonal, K diagonal (m/s² per count), b in counts, |a| = 9.81 m/s². armsim fits, in g on
the nominally converted samples (tools/imu_tk_to_csv.sh: a_nom = (raw − 32768)/414 m/s²),
a/g = C·(a_nom/g − b_g) with C upper-triangular (upper9), g = 9.80665. The two are the same model:
    T·K = s·C,  s = (g_IMU-TK/9.80665)/414,    b = 32768 + 414·9.80665·b_g,
so K_i = s·C_ii, T_ij = C_ij/C_jj. Each of IMU-TK's nine parameters must lie within
TOLERANCE_SIGMA bootstrap σ (armsim calibrate --bootstrap, poses resampled) of armsim's; both
fits' residuals are computed the same way, on armsim's pose averages: the RMS of |a| − 9.81
(mg) and of IMU-TK's own cost term g² − |a|² (m²/s⁴), g = G_IMU_TK. Prints the table of
docs/calibration.md.

    imu_tk_test.py ARMSIM SOURCE_DIR DATA_DIR [--step N]   (the two .mat files, converted)
    imu_tk_test.py ARMSIM SOURCE_DIR --csv FILE            (already converted: the excerpt)
Exits 77 (CTest's skip) when DATA_DIR (xsens_acc.mat, xsens_gyro.mat) does not exist.
"""

import json
import math
import os
import subprocess
import sys
import tempfile

TOLERANCE_SIGMA = 3.0
# the gravity IMU-TK's reference result was computed with: its test program for this file sets
# the gravity magnitude to 9.81744 m/s² (a local value; IMU-TK's library default is 9.81). With
# 9.81 the three scales come out 0.076 % apart, the ratio of the two.
G_IMU_TK = 9.81744
G_ARMSIM = 9.80665  # the g of armsim's fits
NOMINAL_COUNTS_PER_MPS2 = 414.0
ZERO_COUNTS = 32768.0
EXPECTED_POSES = 38  # IMU-TK's static intervals on this file

# IMU-TK's calibration of this file (threshold multiplier 6, 38 intervals)
IMU_TK = {
    "T": [[1.0, -0.0033593, -0.0089064], [0.0, 1.0, -0.0213341], [0.0, 0.0, 1.0]],
    "K": [0.00241278, 0.00242712, 0.00241168],
    "b": [33124.2, 33275.2, 32364.4],
}


def matvec(m, v):
    return [sum(m[i][k] * v[k] for k in range(3)) for i in range(3)]


def residuals(m, b, poses_counts):
    """RMS of |a| − g (mg) and of g² − |a|² (m²/s⁴), a = M·(raw − b)."""
    d_norm, d_sq = [], []
    for r in poses_counts:
        a = matvec(m, [r[i] - b[i] for i in range(3)])
        n = math.sqrt(sum(x * x for x in a))
        d_norm.append((n - G_IMU_TK) / G_IMU_TK * 1000.0)
        d_sq.append(G_IMU_TK**2 - n * n)
    rms = lambda v: math.sqrt(sum(x * x for x in v) / len(v))  # noqa: E731
    return rms(d_norm), rms(d_sq)


def main():
    args = sys.argv[1:]
    step, csv_given = 1, None
    if "--step" in args:
        i = args.index("--step")
        step = int(args[i + 1])
        del args[i : i + 2]
    if "--csv" in args:
        i = args.index("--csv")
        csv_given = args[i + 1]
        del args[i : i + 2]
    if len(args) != (2 if csv_given else 3):
        print("usage: " + " | ".join(l.strip() for l in __doc__.splitlines() if "imu_tk_test.py" in l),
              file=sys.stderr)
        return 2
    armsim, src = args[0], args[1]
    with tempfile.TemporaryDirectory() as tmp:
        csv_path = csv_given
        if csv_path is None:
            data = args[2]
            acc = os.path.join(data, "xsens_acc.mat")
            gyro = os.path.join(data, "xsens_gyro.mat")
            if not (os.path.isfile(acc) and os.path.isfile(gyro)):
                print(f"SKIP: IMU-TK's recording not found in {data} (xsens_acc.mat, "
                      "xsens_gyro.mat)")
                return 77
            csv_path = os.path.join(tmp, "xsens.csv")
            with open(csv_path, "w") as out:
                subprocess.run([os.path.join(src, "tools", "imu_tk_to_csv.sh"), acc, gyro,
                                str(step)], check=True, stdout=out)
        cal_path = os.path.join(tmp, "cal.json")
        run = subprocess.run([armsim, "calibrate", csv_path, "-o", cal_path, "--bootstrap", "200"],
                             capture_output=True, text=True)
        print(run.stdout, end="")
        if run.returncode != 0:
            print(f"FAIL: armsim calibrate exited {run.returncode}: {run.stderr}")
            return 1
        with open(cal_path) as f:
            j = json.load(f)

    failures = []
    if j["poses"] != EXPECTED_POSES:
        failures.append(f"{j['poses']} static poses, IMU-TK finds {EXPECTED_POSES}")
    u = j["uncertainty"]
    c, c_sd = u["C_upper"], u["C_upper_sd"]
    b_g, b_sd = j["b_g"], u["b_g_sd"]
    s = (G_IMU_TK / G_ARMSIM) / NOMINAL_COUNTS_PER_MPS2
    counts_per_g = NOMINAL_COUNTS_PER_MPS2 * G_ARMSIM
    ours = {
        "K": [s * c[i][i] for i in range(3)],
        "K_sd": [s * c_sd[i][i] for i in range(3)],
        "b": [ZERO_COUNTS + counts_per_g * b_g[i] for i in range(3)],
        "b_sd": [counts_per_g * b_sd[i] for i in range(3)],
    }
    rows = []
    for i in range(3):
        rows.append((f"K{'xyz'[i]} (m/s² per count)", IMU_TK["K"][i], ours["K"][i], ours["K_sd"][i],
                     "{:.8f}"))
    for i, k in ((0, 1), (0, 2), (1, 2)):
        t = c[i][k] / c[k][k]
        t_sd = math.hypot(c_sd[i][k] / c[k][k], c[i][k] * c_sd[k][k] / c[k][k] ** 2)
        rows.append((f"T{'xyz'[i]}{'xyz'[k]}", IMU_TK["T"][i][k], t, t_sd, "{:.7f}"))
    for i in range(3):
        rows.append((f"b{'xyz'[i]} (counts)", IMU_TK["b"][i], ours["b"][i], ours["b_sd"][i],
                     "{:.1f}"))

    print(f"{j['poses']} static poses; bootstrap: {u['resamples']} resamples, {u['failed']} failed")
    print("| parameter | IMU-TK | armsim ± bootstrap σ | difference / σ |")
    print("|---|---:|---:|---:|")
    for name, ref, val, sd, fmt in rows:
        z = (val - ref) / sd if sd > 0 else float("inf")
        print(f"| {name} | {fmt.format(ref)} | {fmt.format(val)} ± {fmt.format(sd)} | {z:+.2f} |")
        if not abs(z) <= TOLERANCE_SIGMA:
            failures.append(f"{name}: IMU-TK {ref}, armsim {val} ± {sd} ({z:+.2f} σ)")

    # both fits' residuals on armsim's pose averages, in counts
    poses = [[ZERO_COUNTS + counts_per_g * x for x in iv["acc_mean_g"]] for iv in j["intervals"]]
    m_ours = [[s * c[i][k] for k in range(3)] for i in range(3)]
    tk = IMU_TK["T"]
    m_tk = [[tk[i][k] * IMU_TK["K"][k] for k in range(3)] for i in range(3)]
    print()
    print("| fit | RMS of \\|a\\| − g, mg | RMS of g² − \\|a\\|², m²/s⁴ |")
    print("|---|---:|---:|")
    for name, m, b in (("IMU-TK", m_tk, IMU_TK["b"]), ("armsim", m_ours, ours["b"])):
        r1, r2 = residuals(m, b, poses)
        print(f"| {name} | {r1:.4f} | {r2:.5f} |")

    # the gyro from the same recording: its fit and the held-out error of the gravity direction
    # after a move. At the recording's 100 Hz the fitted T must explain most of the raw error; a
    # decimated excerpt cannot integrate the moves (5 Hz misses most of a turn), so it is only
    # required to report the fit.
    g = j.get("gyro", {})
    if "T" not in g:
        failures.append(f"gyro not calibrated: {g.get('status')}: {g.get('message')}")
    else:
        raw, fit = g["angle_error_deg"]["raw"]["rms_deg"], g["angle_error_deg"]["fitted"]["rms_deg"]
        held = g["heldout"].get("rms_deg", float("nan"))
        print()
        print("| gyro (offset during each move: " + g["bias_during_moves"] + ") | value |")
        print("|---|---:|")
        print(f"| moves | {g['moves_used']} |")
        print(f"| gravity after a move, raw T = I, RMS ° | {raw:.3f} |")
        print(f"| fitted, RMS ° | {fit:.3f} |")
        print(f"| held-out ({g['heldout']['folds']} folds), RMS ° | {held:.3f} |")
        print("| scale (T's column norms) | " + ", ".join(f"{x:.5f}" for x in g["scale"]) + " |")
        print(f"| fit time, ms | {1e3 * g['time_s']:.1f} |")
        if step == 1 and not csv_given and not held < 0.25 * raw:
            failures.append(f"gyro: held-out {held:.3f}° not below a quarter of the raw {raw:.3f}°")
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
