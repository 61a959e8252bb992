#!/usr/bin/env bash
# A 1-hour scenario stays within its memory (docs/performance.md): the paper square with every
# error of paper_square_full.yaml (the paper's parts, bench calibration, soft tissue, laxity, twelve
# compared trackers) at 100 Hz, run for 360 laps (3614 s simulated, the 11 s of calibration
# posture included), must peak at ≤ 200 MB
# resident (GNU time's %M, as /usr/bin/time -v reports it) and write a complete results folder.
# The run streams: samples, truth and estimates are written and scored as they come.
# Usage: long_run_test.sh ARMSIM SOURCE_DIR [SANITIZE]; exit 77 (skip) under sanitizers, whose
# shadow memory makes the figure meaningless, or without GNU time.
set -uo pipefail
armsim=$1
src=$2
sanitize=${3:-}
limit_kb=204800
if [ -n "$sanitize" ]; then
  echo "long_run_test: skipped: built with -fsanitize=$sanitize (resident memory is not comparable)"
  exit 77
fi
if [ ! -x /usr/bin/time ]; then
  echo "long_run_test: skipped: /usr/bin/time (Debian package 'time') is not installed"
  exit 77
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
/usr/bin/time -o "$dir/time" -f '%M %e' "$armsim" run "$src/scenarios/paper_square_full_100hz.yaml" \
  --set motion.laps=360 -o "$dir/out" -q >"$dir/stdout" 2>"$dir/stderr"
rc=$?
read -r peak_kb wall_s <"$dir/time"
echo "long_run_test: 3614 s simulated, peak RSS $peak_kb KB, $wall_s s wall, exit $rc"
fails=0
if [ $rc -ne 0 ]; then
  echo "FAIL: armsim run exited $rc:" >&2
  cat "$dir/stderr" "$dir/stdout" >&2
  fails=$((fails + 1))
fi
if [ "$peak_kb" -gt $limit_kb ]; then
  echo "FAIL: peak RSS $peak_kb KB > $limit_kb KB (200 MB)" >&2
  fails=$((fails + 1))
fi
# the whole hour is in the outputs: 3614 s at 100 Hz is 361401 rows after the header
rows=$(($(wc -l <"$dir/out/timeseries.csv") - 1))
[ "$rows" = 361401 ] || { echo "FAIL: timeseries.csv has $rows rows, expected 361401" >&2; fails=$((fails + 1)); }
[ -s "$dir/out/metrics.json" ] || { echo "FAIL: no metrics.json" >&2; fails=$((fails + 1)); }
[ $fails -eq 0 ]
