#!/usr/bin/env bash
# Speed and memory of `armsim sweep` (docs/performance.md): the 100-run paper-square sweep
# (scenarios/sweeps/paper_square_100.yaml) with -j1 and -j2, wall time and peak memory from
# /usr/bin/time, the speed-up, and a check that both give identical rows — end to end (runs, tables
# and the 8 plots) and with --no-plots (the runs and tables: what -j parallelises); then the same
# sweep with 10× the repeats (1000 runs) to show that memory does not grow with the number of runs.
# Usage: bench/sweep_speed.sh ARMSIM [RUNS (3): best of]
set -euo pipefail
armsim=$1
runs=${2:-3}
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
sweep=$src/scenarios/sweeps/paper_square_100.yaml
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
echo "nproc $(nproc); $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
measure() {  # measure LABEL SWEEP JOBS [OPTION] → best wall s, its peak RSS MB
  local label=$1 file=$2 jobs=$3 best="" rss=""
  shift 3
  for ((r = 0; r < runs; r++)); do
    rm -rf "$dir/$label"
    /usr/bin/time -f '%e %M' -o "$dir/time" "$armsim" sweep "$file" -o "$dir/$label" -j "$jobs" -q "$@"
    read -r wall kb <"$dir/time"
    if [ -z "$best" ] || awk -v a="$wall" -v b="$best" 'BEGIN { exit !(a < b) }'; then
      best=$wall rss=$((kb / 1024))
    fi
  done
  printf '%-10s -j%s  wall %6.2f s  peak RSS %4d MB\n' "$label" "$jobs" "$best" "$rss"
  eval "${label}_wall=$best"
}
measure j1 "$sweep" 1
measure j2 "$sweep" 2
awk -v a="$j1_wall" -v b="$j2_wall" 'BEGIN { printf "speed-up -j2 / -j1, end to end: %.2f×\n", a / b }'
cmp "$dir/j1/results.csv" "$dir/j2/results.csv" && echo "-j1 and -j2 results.csv identical"
measure j1_np "$sweep" 1 --no-plots
measure j2_np "$sweep" 2 --no-plots
awk -v a="$j1_np_wall" -v b="$j2_np_wall" 'BEGIN { printf "speed-up -j2 / -j1, --no-plots: %.2f×\n", a / b }'
sed -e 's/^repeats: 4/repeats: 40/' -e "s|base: ../paper_square.yaml|base: $src/scenarios/paper_square.yaml|" \
  "$sweep" >"$dir/x1000.yaml"
runs=1 measure j2_1000 "$dir/x1000.yaml" 2
runs=1 measure j2_1000_np "$dir/x1000.yaml" 2 --no-plots
