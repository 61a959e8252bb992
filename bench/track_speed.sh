#!/usr/bin/env bash
# End-to-end speed of `armsim track` on one core (docs/performance.md): a large recording made by
# concatenating the six BROAD trials COPIES times with their times shifted to run on, tracked with
# `taskset -c CORE`, timed with /usr/bin/time; the best of RUNS runs (wall and user + sys) is
# reported in samples per second, beside nproc.
# Usage: bench/track_speed.sh ARMSIM [BROAD_DIR (../shared/data/broad)] [COPIES (7)] [RUNS (5)]
#        [TRACK_ARGS (none: armsim track's defaults; a filter name alone means --filter NAME)]
# Environment: TRACK_SPEED_DIR (default /tmp/armsim_track_speed) holds the big file; CORE (1).
set -euo pipefail
armsim=$1
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
data=${2:-$src/../shared/data/broad}
copies=${3:-7}
runs=${4:-5}
filter=()
if [ -n "${5:-}" ]; then
  if [ "${5#-}" = "$5" ]; then filter=(--filter "$5"); else read -r -a filter <<<"$5"; fi
fi
dir=${TRACK_SPEED_DIR:-/tmp/armsim_track_speed}
core=${CORE:-1}
mkdir -p "$dir"
big=$dir/broad_x${copies}_imu.csv
if [ ! -s "$big" ]; then
  files=()
  for ((c = 0; c < copies; c++)); do files+=("$data"/*_imu.csv); done
  # times run on: each file starts one step (1/285.714 s) after the last
  awk -F, -v OFS=, 'BEGIN { off = 0; print "t,gx,gy,gz,ax,ay,az,mx,my,mz" }
    FNR == 1 { if (NR > 1) off = last + 0.0035; next }
    { t = $1 + off; last = t; $1 = sprintf("%.4f", t); print }' "${files[@]}" >"$big"
fi
rows=$(($(wc -l <"$big") - 1))
echo "input: $big, $rows rows, $(du -m "$big" | cut -f1) MB; nproc $(nproc); core $core"
best_wall=1e9
best_cpu=1e9
for ((r = 0; r < runs; r++)); do
  /usr/bin/time -o "$dir/time.txt" -f "%e %U %S" taskset -c "$core" \
    "$armsim" track --imu "$big" -o "$dir/out.csv" -q "${filter[@]}" >/dev/null
  read -r wall user sys <"$dir/time.txt"
  cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { print u + s }')
  echo "run $((r + 1)): wall $wall s, user $user s + sys $sys s"
  best_wall=$(awk -v a="$wall" -v b="$best_wall" 'BEGIN { print (a < b) ? a : b }')
  best_cpu=$(awk -v a="$cpu" -v b="$best_cpu" 'BEGIN { print (a < b) ? a : b }')
done
awk -v n="$rows" -v w="$best_wall" -v c="$best_cpu" 'BEGIN {
  printf "best wall %.2f s: %.2f M samples/s; best user+sys %.2f s: %.2f M samples/s\n", w, n / w / 1e6, c, n / c / 1e6 }'
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
