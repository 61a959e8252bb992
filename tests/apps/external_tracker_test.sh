#!/usr/bin/env bash
# The external-tracker protocol's faults (docs/external-trackers.md, "When the tracker
# misbehaves"): a tracker that exits early, writes garbage or a bad header, answers too few rows
# or at the wrong times, never reads its input, sleeps past its timeout, or floods stderr. Each
# must end with exit 2 and one clear error line (or, for the flood, succeed with the stderr cut),
# within a few seconds, leaving no process of the tracker's group behind and the results
# folder's earlier run whole.
# Usage: external_tracker_test.sh ARMSIM SOURCE_DIR
set -uo pipefail
armsim=$1
src=$2
fakes=$src/tests/apps/external
dir=$(mktemp -d)
trap 'pkill -f "sleep 987[12]" 2>/dev/null; rm -rf "$dir"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

scenario=$src/scenarios/paper_square.yaml
tracker() {  # --set value of tracker: for misbehave.sh MODE with timeout_s T
  echo "tracker={external: {command: [$fakes/misbehave.sh, $1], timeout_s: $2, name: fake-$1}}"
}

# a good run in the folder first: the failing runs must leave it whole
out=$dir/run
"$armsim" run "$scenario" -o "$out" -q \
  --set "tracker={external: {command: [$fakes/echo_identity.sh], name: echo}}" >/dev/null
[ $? -eq 1 ] || fail "echo tracker: expected exit 1 (it tracks nothing: the bounds are missed)"
[ -f "$out/metrics.json" ] || fail "echo tracker: no metrics.json"
before=$(cat "$out"/*.csv "$out/metrics.json" | cksum)

# expect_clean WHAT: no process of the tracker's group left, the folder's earlier run whole
expect_clean() {
  sleep 0.2
  if pgrep -f "sleep 987[12]" >/dev/null; then
    fail "$1: the tracker's process group was left running"
    pkill -f "sleep 987[12]"
  fi
  [ "$(cat "$out"/*.csv "$out/metrics.json" | cksum)" = "$before" ] ||
    fail "$1: the folder's earlier run was changed"
  ls -a "$out" | grep -q '\.tmp' && fail "$1: temporaries left in the folder"
}

# expect2 MODE TIMEOUT_S PATTERN: exit 2, an error line matching PATTERN, quickly, nothing left
expect2() {
  local mode=$1 timeout=$2 pattern=$3 start end st
  start=$(date +%s.%N)
  timeout 60 "$armsim" run "$scenario" -o "$out" -q --set "$(tracker "$mode" "$timeout")" \
    >"$dir/stdout" 2>"$dir/stderr"
  st=$?
  end=$(date +%s.%N)
  local took
  took=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')
  [ $st -eq 2 ] || fail "$mode: exit $st, expected 2 ($(tail -n1 "$dir/stderr"))"
  local err
  err=$(grep -v '^\[fake-' "$dir/stderr")
  [ "$(printf '%s\n' "$err" | grep -c .)" = 1 ] || fail "$mode: expected one error line, got: $err"
  printf '%s\n' "$err" | grep -q -- "$pattern" || fail "$mode: message lacks '$pattern': $err"
  awk -v t="$took" -v lim="$timeout" 'BEGIN { exit !(t < lim + 10) }' ||
    fail "$mode: took $took s (timeout_s $timeout)"
  expect_clean "$mode"
  echo "$mode ($took s): $err"
}

expect2 exit-early 60 "exited with status 1 before its input ended; its last stderr line: 'cannot open the model"
expect2 garbage 60 "stdout line 2: t_s: expected a number, got 'hello'"
expect2 bad-header 60 "stdout line 1: expected the header t_s,q_world_upper_w"
expect2 too-few 60 "wrote 10 estimate rows for 576 upper-arm samples"
expect2 wrong-time 60 "stdout line 2: t_s = 0.5, but the next upper-arm sample to answer is at 0 s"
expect2 not-unit 60 "q_world_upper has norm 2"
expect2 no-read 2 "took no input and wrote no estimate for 2 s.*killed"
expect2 sleep-after 2 "wrote no estimate after its input ended for 2 s.*killed"
expect2 exit-late 60 "exited with status 3; its last stderr line: 'segfault in the smoother"

# armsim interrupted (SIGINT, SIGTERM) while its tracker stalls: the tracker's whole group goes
# with it, and the folder keeps its earlier run
for sig in INT TERM; do
  "$armsim" run "$scenario" -o "$out" -q --set "$(tracker no-read 60)" >/dev/null 2>&1 &
  pid=$!
  sleep 1
  kill -s $sig $pid
  wait $pid 2>/dev/null
  expect_clean "SIG$sig"
done

# a program that is not there
"$armsim" run "$scenario" -o "$out" -q \
  --set "tracker={external: {command: [no-such-tracker-program]}}" >/dev/null 2>"$dir/stderr"
st=$?
[ $st -eq 2 ] || fail "missing program: exit $st"
grep -q "external tracker 'no-such-tracker-program': cannot run 'no-such-tracker-program': not found on PATH" \
  "$dir/stderr" || fail "missing program: $(cat "$dir/stderr")"

# tracker.calibrate beside external: the program runs after the playback, on the samples the
# run's own fit corrected
"$armsim" run "$src/scenarios/paper_calibration.yaml" -o "$dir/cal" -q \
  --set "tracker={external: {command: [$fakes/echo_identity.sh], name: echo}, calibrate: true}" \
  >/dev/null 2>"$dir/stderr"
st=$?
[ $st -eq 0 ] || fail "calibrate: exit $st (its bounds are on the fit only): $(cat "$dir/stderr")"
grep -q '"applied": true' "$dir/cal/metrics.json" || fail "calibrate: the fit was not applied"

# validate finds the program without starting it
"$armsim" validate "$scenario" --set "tracker={external: {command: [no-such-tracker-program]}}" \
  >/dev/null 2>"$dir/stderr"
st=$?
[ $st -eq 2 ] || fail "validate, missing program: exit $st"
grep -q "tracker.external.command\[0\]: cannot run 'no-such-tracker-program': not found on PATH" \
  "$dir/stderr" || fail "validate, missing program: $(cat "$dir/stderr")"
"$armsim" validate "$scenario" --set "tracker={external: {command: [$fakes/echo_identity.sh]}}" \
  >/dev/null 2>&1 || fail "validate of a good external tracker"

# a flood of stderr: passed on with the tracker's name, cut after 200 lines, and the run succeeds
"$armsim" run "$scenario" -o "$dir/flood" -q --set "$(tracker flood 60)" >/dev/null 2>"$dir/stderr"
st=$?
[ $st -eq 1 ] || fail "flood: exit $st, expected 1 (a run whose bounds the identity misses)"
shown=$(grep -c '^\[fake-flood\] debug line' "$dir/stderr")
[ "$shown" = 200 ] || fail "flood: $shown stderr lines passed on, expected 200"
grep -q '^\[fake-flood\] … 99800 more stderr lines not shown' "$dir/stderr" ||
  fail "flood: no count of the lines not shown"
[ -f "$dir/flood/metrics.json" ] || fail "flood: no run folder"
pgrep -f "sleep 987[12]" >/dev/null && fail "flood: the marker process was left running"

# a scenario file that asks for a tracker wrongly: the key is named
"$armsim" validate "$scenario" --set 'tracker={external: {command: []}}' >/dev/null 2>"$dir/stderr"
grep -q "tracker.external.command: expected a non-empty list" "$dir/stderr" ||
  fail "empty command: $(cat "$dir/stderr")"
"$armsim" validate "$scenario" --set 'tracker={variant: paper, external: {command: [x]}}' \
  >/dev/null 2>"$dir/stderr"
grep -q "tracker.variant: not with external" "$dir/stderr" || fail "variant + external: $(cat "$dir/stderr")"
"$armsim" validate "$scenario" --set 'tracker={external: {command: [x], timeout_s: 0}}' \
  >/dev/null 2>"$dir/stderr"
grep -q "tracker.external.timeout_s: must be in (0, 86400] s" "$dir/stderr" ||
  fail "timeout 0: $(cat "$dir/stderr")"
"$armsim" validate "$scenario" --set 'tracker={external: {command: [x]}, filter: quat}' \
  >/dev/null 2>"$dir/stderr"
grep -q "tracker.filter: unknown key" "$dir/stderr" || fail "filter beside external: $(cat "$dir/stderr")"

if [ $fails -ne 0 ]; then
  echo "$fails check(s) failed"
  exit 1
fi
echo "external tracker faults: all checks passed"
