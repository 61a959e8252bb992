"""Leave-one-trial-out selection among filter configurations on BROAD (docs/accuracy.md).

For each trial, the configuration with the lowest mean total RMSE over the other trials is
chosen and scored on the held-out trial; the mean of those scores is the cross-validated figure,
beside each configuration's in-sample mean. A choice that only one trial favours shows up as a
cross-validated figure worse than the in-sample best.

    python3 tools/broad_loo.py ARMSIM DATA_DIR LABEL=TRACK_ARGS [LABEL=TRACK_ARGS ...]
"""

import glob
import json
import os
import subprocess
import sys
import tempfile


def score(armsim, imu, ref, args, tmp):
    out = os.path.join(tmp, "q.csv")
    subprocess.run([armsim, "track", "--imu", imu, "--reference", ref, "-o", out, "-q", *args],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(tmp, "q.score.json")) as f:
        return json.load(f)["rmse_deg"]["total"]


def main():
    if len(sys.argv) < 4:
        print(__doc__.strip().splitlines()[-1].strip(), file=sys.stderr)
        return 2
    armsim, data = sys.argv[1], sys.argv[2]
    configs = [c.split("=", 1) for c in sys.argv[3:]]
    trials = sorted(os.path.basename(p)[:-8] for p in glob.glob(os.path.join(data, "*_imu.csv")))
    table = {}
    with tempfile.TemporaryDirectory() as tmp:
        for label, args in configs:
            for t in trials:
                table[label, t] = score(armsim, os.path.join(data, t + "_imu.csv"),
                                        os.path.join(data, t + "_ref.csv"), args.split(), tmp)
    n = len(trials)
    print("| configuration | in-sample mean |")
    print("|---|---:|")
    for label, _ in configs:
        print(f"| {label} | {sum(table[label, t] for t in trials) / n:.3f} |")
    print()
    print("| held-out trial | chosen on the others | its total |")
    print("|---|---|---:|")
    cv = 0.0
    for t in trials:
        others = [u for u in trials if u != t]
        best = min(configs, key=lambda c: sum(table[c[0], u] for u in others))[0]
        cv += table[best, t]
        print(f"| {t.replace('_', ' ')} | {best} | {table[best, t]:.2f} |")
    print(f"| **cross-validated mean** | | **{cv / n:.3f}** |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
