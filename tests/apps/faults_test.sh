#!/usr/bin/env bash
# Faults (docs/errors.md, "Faults"): a full disk, an encoder that dies mid-video and a run killed
# half-way. Each command
# must exit 3 with one line naming the file it could not write, and leave nothing that looks
# complete: a run folder whose new files did not all fit keeps its earlier run (or none), no
# video.mp4 at the output path, no summary.csv of a sweep whose tables did not fit.
# The full-disk cases need a small tmpfs (root and permission to mount); where mounting is not
# allowed they are skipped with a message, and the ffmpeg case still runs.
# Usage: faults_test.sh ARMSIM SOURCE_DIR
set -uo pipefail
armsim=$1
src=$2
dir=$(mktemp -d)
tiny=$dir/tiny
cleanup() {
  mountpoint -q "$tiny" 2>/dev/null && umount "$tiny"
  rm -rf "$dir"
}
trap cleanup EXIT
fails=0 checks=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

# expect3 NAME FILE_IN_MESSAGE -- COMMAND...: exit 3, one stderr line naming the file
expect3() {
  local name=$1 names=$2
  shift 3
  checks=$((checks + 1))
  "$@" >/dev/null 2>"$dir/stderr" </dev/null
  local st=$? lines
  lines=$(grep -vc '^$' "$dir/stderr")
  [ $st -eq 3 ] || fail "$name: exit $st, expected 3"
  [ "$lines" = 1 ] || fail "$name: stderr has $lines lines"
  grep -q -- "$names" "$dir/stderr" || fail "$name: message does not name $names"
  echo "$name: $(cat "$dir/stderr")"
}

# ---- an encoder that dies after taking a few frames
mkdir -p "$dir/bin"
cat >"$dir/bin/ffmpeg" <<'EOF'
#!/bin/sh
# reads some of the frames it is sent, then dies like a crashed encoder
head -c 1000000 >/dev/null
kill -9 $$
EOF
chmod +x "$dir/bin/ffmpeg"
"$armsim" run "$src/scenarios/paper_elbow_flexion.yaml" -o "$dir/run" -q >/dev/null 2>&1 ||
  fail "could not make a run folder"
ARMSIM_FFMPEG=$dir/bin/ffmpeg expect3 "render, ffmpeg killed" video.mp4 -- \
  "$armsim" render "$dir/run" -o "$dir/run/video.mp4"
[ ! -e "$dir/run/video.mp4" ] || fail "render, ffmpeg killed: video.mp4 exists"
ls "$dir/run" | grep -q 'video.mp4' && fail "render, ffmpeg killed: a partial video.mp4* is left"

# ---- a run killed half-way (SIGKILL: nothing can clean up), over a folder that held a complete
# run: the new run's CSVs are still temporaries, the earlier run is whole and renders; the next
# run into the folder removes the dead run's temporaries
checks=$((checks + 1))
cp -r "$dir/run" "$dir/killed"
"$armsim" run "$src/scenarios/paper_square_full.yaml" --set motion.laps=80 -o "$dir/killed" -q \
  >/dev/null 2>&1 &
pid=$!
# kill it once it is writing (its timeseries.csv temporary has rows), not while it solves the IK
for _ in $(seq 1 300); do
  tmp=$(ls "$dir/killed"/timeseries.csv.tmp.* 2>/dev/null | head -1)
  [ -n "$tmp" ] && [ "$(stat -c %s "$tmp")" -gt 0 ] && break
  sleep 0.1
done
kill -9 $pid 2>/dev/null || fail "run, killed: it ended before it was killed (make it longer)"
wait $pid 2>/dev/null
diff -r -x '*.tmp.*' "$dir/run" "$dir/killed" >/dev/null ||
  fail "run, killed: the earlier run in the folder was changed"
"$armsim" render "$dir/killed" -o "$dir/killed.mp4" >/dev/null 2>"$dir/stderr" ||
  fail "run, killed: the earlier run no longer renders: $(head -1 "$dir/stderr")"
"$armsim" run "$src/scenarios/paper_elbow_flexion.yaml" -o "$dir/killed" -q >/dev/null 2>&1 ||
  fail "run, killed: a new run into the folder failed"
! ls "$dir/killed"/*.tmp.* >/dev/null 2>&1 ||
  fail "run, killed: the next run left the dead run's temporaries"
echo "run, killed while writing: the earlier run is whole and renders; the next run cleans up"

# ---- a full disk
mkdir -p "$tiny"
if ! mount -t tmpfs -o size=200k tmpfs "$tiny" 2>/dev/null; then
  echo "faults_test: SKIPPED the full-disk cases: cannot mount a tmpfs here (needs root and" \
    "CAP_SYS_ADMIN); the ffmpeg case ran"
else
  expect3 "run, disk full" "No space left" -- \
    "$armsim" run "$src/scenarios/paper_square.yaml" -o "$tiny/run" -q
  [ ! -e "$tiny/run/metrics.json" ] || fail "run, disk full: metrics.json written"
  ls "$tiny/run" | grep -q '\.tmp' && fail "run, disk full: temporary files left"
  rm -rf "${tiny:?}"/*
  # the tables fit, the plots do not: the tables are whole, the plots are not there
  expect3 "sweep plots, disk full" "No space left" -- \
    "$armsim" sweep "$src/scenarios/sweeps/smoke.yaml" -o "$tiny/sweep" -q
  ls "$tiny/sweep/plots" 2>/dev/null | grep -q '\.tmp\|partial' && fail "sweep: partial plots left"
  rm -rf "${tiny:?}"/*
  # the journal does not fit: no tables at all
  dd if=/dev/zero of="$tiny/filler" bs=1k count=170 status=none 2>/dev/null
  expect3 "sweep journal, disk full" "No space left" -- \
    "$armsim" sweep "$src/scenarios/sweeps/smoke.yaml" -o "$tiny/sweep" -q
  [ ! -e "$tiny/sweep/results.csv" ] || fail "sweep journal, disk full: results.csv written"
  [ ! -e "$tiny/sweep/summary.csv" ] || fail "sweep journal, disk full: summary.csv written"
  rm -rf "${tiny:?}"/*
  expect3 "track, disk full" "No space left" -- "$armsim" track \
    --imu "$src/tests/data/broad/01_undisturbed_slow_rotation_A_30-46s_imu.csv" -o "$tiny/q.csv" -q
  [ ! -e "$tiny/q.csv" ] || fail "track, disk full: q.csv written"
fi
echo "faults_test: $checks cases, $fails failed"
[ $fails -eq 0 ]
