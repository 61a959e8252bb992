#!/usr/bin/env bash
# Byte-identity check of the harness's outputs across a code change (a refactor must not move a
# single number). Runs every scenario in scenarios/*.yaml, with `--compare`, and the smoke sweep,
# then either records the outputs as the reference or compares them with it:
#
#   tools/check-identical.sh record  REF_DIR [ARMSIM]   # before the change
#   tools/check-identical.sh compare REF_DIR [ARMSIM]   # after it: exit 1 on any difference
#
# Compared: every file a run writes (metrics.json, timeseries.csv, imu_*.csv, comparison.md, …)
# and the sweep's results.csv, byte for byte, except the JSON outputs' wall-clock
# fields (timing.wall_s, timing.realtime_factor and every "time_s" of a solver), which are removed
# from both sides before the comparison. Also `armsim track` (one IMU with each filter, the arm
# with each variant), `armsim calibrate` and `armsim allan` on the runs' own streams. ARMSIM defaults to build/bin/armsim. Needs python3.
set -euo pipefail

mode=${1:?usage: check-identical.sh record|compare REF_DIR [ARMSIM]}
ref=${2:?usage: check-identical.sh record|compare REF_DIR [ARMSIM]}
armsim=$(realpath "${3:-build/bin/armsim}")
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
case "$mode" in record | compare) ;; *) echo "check-identical: mode must be record or compare" >&2; exit 2 ;; esac

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$root"

produce() {  # produce DIR: every output into DIR
  local dir=$1 f name
  mkdir -p "$dir"
  for f in scenarios/*.yaml; do
    name=$(basename "$f" .yaml)
    "$armsim" run "$f" --compare -o "$dir/$name" >/dev/null 2>"$dir/$name.stderr" || true
    rm -f "$dir/$name.stderr"
  done
  "$armsim" sweep scenarios/sweeps/smoke.yaml -o "$dir/sweep_smoke" --jobs 1 >/dev/null 2>&1 || true
  # armsim track on recordings: one IMU scored against its reference, every filter, both frames,
  # and the two-IMU arm on a run's own streams; armsim calibrate and allan on a run's stream
  local broad=tests/data/broad/01_undisturbed_slow_rotation_A_30-46s filter
  mkdir -p "$dir/track" "$dir/calibrate"
  for filter in quat euler euler_paper; do
    "$armsim" track --imu "${broad}_imu.csv" --reference "${broad}_ref.csv" --filter "$filter" \
      -o "$dir/track/$filter.csv" -q >/dev/null 2>&1 || true
  done
  "$armsim" track --imu "${broad}_imu.csv" --frame ned -o "$dir/track/ned.csv" -q >/dev/null 2>&1 || true
  for v in armsim paper tilt_compensated; do
    "$armsim" track --upper "$dir/paper_square/imu_upper.csv" --fore "$dir/paper_square/imu_fore.csv" \
      --variant "$v" -o "$dir/track/arm_$v" -q >/dev/null 2>&1 || true
  done
  # relative paths: the inputs' names are part of these outputs
  (cd "$dir" && "$armsim" calibrate paper_calibration/imu_upper.csv -o calibrate/cal.json) >/dev/null 2>&1 || true
  (cd "$dir" && "$armsim" allan paper_calibration/imu_upper.csv -o allan) >/dev/null 2>&1 || true
  find "$dir/allan" -name '*.png' -delete 2>/dev/null || true
  # wall-clock fields out of every JSON output
  python3 - "$dir" <<'EOF'
import json, pathlib, sys
TIMING = {"wall_s", "realtime_factor", "time_s"}
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k not in TIMING}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x
for p in pathlib.Path(sys.argv[1]).rglob("*.json"):
    p.write_text(json.dumps(strip(json.loads(p.read_text())), indent=1, sort_keys=True))
EOF
  # sweep outputs that carry timings or absolute paths
  find "$dir/sweep_smoke" -type f ! -name 'results.csv' ! -name 'summary.csv' -delete 2>/dev/null || true
}

if [[ $mode == record ]]; then
  rm -rf "$ref"
  produce "$ref"
  echo "check-identical: recorded $(find "$ref" -type f | wc -l) files into $ref"
  exit 0
fi
produce "$work/now"
if diff -r "$ref" "$work/now" >"$work/diff.txt"; then
  echo "check-identical: $(find "$ref" -type f | wc -l) files byte-identical to $ref"
else
  head -n 40 "$work/diff.txt"
  echo "check-identical: outputs differ from $ref" >&2
  exit 1
fi
