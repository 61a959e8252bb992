#!/usr/bin/env bash
# The example external trackers (examples/trackers/, docs/external-trackers.md) through the
# places a tracker appears: `armsim run`, `--compare` (comparison.md), `armsim rerun`, a sweep
# variant, `armsim score` (which must give a run's own estimate the run's own figures) and
# `armsim render --compare`. MODE cpp: the C++ example only; MODE python: the Python example with
# the C++ one beside it (skipped, exit 77, where no python3 with numpy is found).
# Usage: example_trackers_test.sh ARMSIM SOURCE_DIR BIN_DIR MODE
set -uo pipefail
armsim=$1
src=$2
bin=$3
mode=$4
ex=$src/examples/trackers
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
export PATH=$bin:$PATH
[ -x "$bin/armsim-example-complementary" ] || { echo "no $bin/armsim-example-complementary"; exit 1; }

if [ "$mode" = python ]; then
  py=
  for p in python3 /usr/bin/python3; do
    if command -v "$p" >/dev/null && "$p" -c 'import numpy' 2>/dev/null; then py=$(command -v "$p"); break; fi
  done
  if [ -z "$py" ]; then
    echo "skipped: no python3 with numpy (Debian: apt-get install python3-numpy)"
    exit 77
  fi
  mkdir -p "$dir/py" && ln -s "$py" "$dir/py/python3"  # the scenario's `python3`
  export PATH=$dir/py:$PATH
  scenario=$ex/paper_square_python.yaml
  name="complementary (python)"
  sweep=$ex/sweeps/noise.yaml
  variants=3
else
  scenario=$ex/paper_square_cpp.yaml
  name="complementary (C++)"
  # the sweep without its Python variant
  grep -v 'complementary.py' "$ex/sweeps/noise.yaml" |
    sed "s|^base: .*|base: $ex/paper_square_cpp.yaml|" >"$dir/sweep.yaml"
  sweep=$dir/sweep.yaml
  variants=2
fi

# run, with the scenario's compare: list
"$armsim" run "$scenario" --compare -o "$dir/run" -q >"$dir/out" 2>"$dir/err"
st=$?
[ $st -eq 0 ] || fail "run: exit $st: $(cat "$dir/err")"
grep -q "\"name\": \"$name\"" "$dir/run/metrics.json" || fail "run: metrics.json does not name $name"
for row in tilt_compensated armsim; do
  grep -q "^| $row |" "$dir/run/comparison.md" || fail "comparison.md has no $row row"
done
[ "$mode" = python ] && { grep -q '^| complementary (C++) |' "$dir/run/comparison.md" ||
  fail "comparison.md has no complementary (C++) row"; }
cat "$dir/out"

# render and plot need only the run folder, from any working directory: a run made with a
# relative scenario path, plotted from elsewhere, still finds its scenario (no note)
(cd "$src" && "$armsim" run "examples/trackers/$(basename "$scenario")" -o "$dir/rel" -q >/dev/null 2>&1)
(cd / && "$armsim" plot "$dir/rel" -o "$dir/rel_plots" >/dev/null 2>"$dir/err") || fail "plot from /"
grep -q "note:" "$dir/err" && fail "plot from /: $(cat "$dir/err")"

# regress: the example scenarios' expectations met (the folder in python mode: both scenarios)
if [ "$mode" = python ]; then targets=("$ex"); else targets=("$scenario"); fi
"$armsim" regress "${targets[@]}" -j 2 >"$dir/out" 2>&1 || fail "regress: $(cat "$dir/out")"
grep -q "passed, 0 failed, 0 errors" "$dir/out" || fail "regress: $(tail -n1 "$dir/out")"

# rerun: the example trackers are deterministic, so the folder is reproduced byte for byte
(cd / && "$armsim" rerun "$dir/run" -q) >"$dir/out" 2>&1 || fail "rerun: $(cat "$dir/out")"
grep -q "^reproduced" "$dir/out" || fail "rerun: $(cat "$dir/out")"

# score: the run's own estimate, scored again from its columns, gives the run's figures
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i
                   print "t_s,q_world_upper_w,q_world_upper_x,q_world_upper_y,q_world_upper_z,q_world_fore_w,q_world_fore_x,q_world_fore_y,q_world_fore_z"; next }
  { printf "%s", $c["t_s"]
    split("upper_w upper_x upper_y upper_z fore_w fore_x fore_y fore_z", k, " ")
    for (i = 1; i <= 8; ++i) printf ",%s", $c["est_q_world_" k[i]]
    print "" }' "$dir/run/timeseries.csv" >"$dir/est.csv"
"$armsim" score "$dir/run" "$dir/est.csv" -o "$dir/score" >"$dir/out" 2>&1 || fail "score: $(cat "$dir/out")"
metric() { grep -A200 "\"$2\": {" "$1" | grep -m1 "\"$3\"" | tr -dc '0-9.e-'; }
for k in "wrist rmse_3d_cm" "elbow rmse_3d_cm" "upper rmse_deg" "fore rmse_deg"; do
  set -- $k
  a=$(metric "$dir/run/metrics.json" "$1" "$2")
  b=$(metric "$dir/score/score.json" "$1" "$2")
  awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; exit !(d < 1e-12 && d > -1e-12) }' ||
    fail "score: $1 $2 = $b, the run's $a"
done
"$armsim" plot "$dir/score" -o "$dir/plots" >/dev/null 2>&1 || fail "plot of the score folder"
[ -s "$dir/plots/position_error.png" ] || fail "plot: no position_error.png"

# export: the external tracker's run for OpenSim and as JSON Lines
"$armsim" export "$dir/run" --format opensim -o "$dir/osim" >/dev/null 2>&1 || fail "export opensim"
grep -q "^time	humerus_r_imu	radius_r_imu$" "$dir/osim/orientations_est.sto" || fail "export: .sto header"
"$armsim" export "$dir/run" --format json-lines -o "$dir/jl" >/dev/null 2>&1 || fail "export json-lines"
[ "$(grep -c . "$dir/jl/timeseries.jsonl")" = "$(($(grep -c . "$dir/run/timeseries.csv") - 1))" ] ||
  fail "export: timeseries.jsonl rows"

# render: the external tracker's estimate as a further ghost beside a built-in run's
"$armsim" run "$scenario" -o "$dir/builtin" -q --set 'tracker={variant: tilt_compensated}' \
  --set 'compare=[{name: x, tracker: {variant: paper}}]' >/dev/null 2>&1
"$armsim" render "$dir/builtin" --compare "$dir/run" --still 12 -o "$dir/ghost.png" \
  --width 320 --height 240 -q >/dev/null 2>"$dir/err" || fail "render --compare: $(cat "$dir/err")"
[ -s "$dir/ghost.png" ] || fail "render --compare: no PNG"

# a sweep with the example as a variant
"$armsim" sweep "$sweep" -o "$dir/sweep" -q -j 2 >"$dir/out" 2>&1 || fail "sweep: $(tail -n3 "$dir/out")"
for v in "$name" tilt_compensated; do
  grep -q "$v" "$dir/sweep/summary.csv" || fail "sweep: no $v in summary.csv"
done
runs=$(grep -c . "$dir/sweep/journal.jsonl" 2>/dev/null)
[ "$runs" = $((3 * 2)) ] || fail "sweep: $runs runs recorded, expected 6 (3 levels × 2 repeats)"

if [ $fails -ne 0 ]; then
  echo "$fails check(s) failed"
  exit 1
fi
echo "example trackers ($mode): all checks passed"
