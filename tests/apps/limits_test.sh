#!/usr/bin/env bash
# Bounded work on any input (docs/errors.md, "Limits"): what a run needs is computed and checked
# before anything is built; streamed inputs are read in bounded chunks with a line limit; a
# file where a file is meant is never a FIFO or a device; messages quote little of the input and
# name the option the user wrote. Each case checks the exit status, the message and, outside
# sanitizer builds, the peak resident memory (GNU time's %M) against kMaxRssKb.
# Usage: limits_test.sh ARMSIM SOURCE_DIR [SANITIZE]
set -uo pipefail
armsim=$1
src=$(cd "$2" && pwd)
sanitize=${3:-}
source "$(dirname "${BASH_SOURCE[0]}")/../cli_lib.sh"
kMaxRssKb=204800  # 200 MB

# measured CMD...: run it under GNU time; $rc, $out, $err as run; $rss_kb its peak RSS
measured() {
  /usr/bin/time -f "%M" -o "$tmp/rss" "$@" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  out=$(cat "$tmp/out")
  err=$(cat "$tmp/err")
  rss_kb=$(tail -1 "$tmp/rss")
}
small() {  # NAME: peak RSS within the bound (not judged under sanitizers)
  [ -n "$sanitize" ] && return 0
  [ "$rss_kb" -le "$kMaxRssKb" ] || { echo "  $1: peak RSS $rss_kb kB"; return 1; }
}
refused() {  # NAME PATTERN: exit 2, one stderr line matching PATTERN, small
  check "$1 exits 2" test "$rc" -eq 2
  check "$1 says: $2" grep -q -- "$2" "$tmp/err"
  check "$1 prints one line" test "$(wc -l <"$tmp/err")" -le 1
  check "$1 stays small" small "$1"
}

sq=$src/scenarios/paper_square.yaml
cat >"$tmp/cycles.yaml" <<YAML
name: cycles
model: $src/models/arm.xml
motion: {kind: elbow_cycles, count: 1, period_s: 1.0}
YAML

# 10, 11: sizes inside the documented ranges that a run could not hold
measured "$armsim" validate "$sq" --set motion.hold_start_s=3e6
refused "hold_start_s 3e6" "paper_square.yaml:[0-9]*:[0-9]*: motion: the run would simulate 3e+06 s"
measured "$armsim" run "$sq" --set motion.laps=1000000000 -o "$tmp/o" -q
refused "run laps 1e9" "motion: the run would simulate .*--max-duration"
check "... before writing anything" test ! -e "$tmp/o"
measured "$armsim" validate "$sq" --set motion.lap_time_s=1e9
refused "lap_time_s 1e9" "motion: the run would simulate"
measured "$armsim" validate "$tmp/cycles.yaml" --set motion.count=100000 --set motion.period_s=3600
refused "elbow_cycles 100000 x 3600 s" "motion: the run would simulate 3.6e+08 s"
measured "$armsim" validate "$sq" --set motion.ik_rate_hz=10000 --set motion.laps=1400
refused "IK knots" "motion: the run would need about .* of memory.*--max-memory"
for r in 1e-300 1e-5; do
  measured "$armsim" validate "$sq" --set imu.upper.rate_hz=$r
  refused "rate_hz $r" "imu.upper.rate_hz: must be in \[1, 1000\] Hz"
done
measured "$armsim" validate "$sq" --set motion.laps=1000 --max-duration 100000
check "--max-duration raises the limit" test "$rc" -eq 0
check "validate says what the run will take" grep -q "10003 s simulated, about .* to write" "$tmp/out"
run "$armsim" run "$sq" -o "$tmp/sq"
check "run says what it will write before it starts" \
  grep -q "running paper_square (.*): 23 s simulated, about .* to write" "$tmp/err"

# 12: streams are read in bounded chunks; the header first; a line has a limit
measured "$armsim" track --imu /dev/zero -o "$tmp/q.csv" -q
refused "track /dev/zero" "/dev/zero:1: line longer than 65536 bytes"
yes 'not,an,imu,header' | measured "$armsim" track --imu /dev/stdin -o "$tmp/q.csv" -q
refused "yes | track" "/dev/stdin:1: column 't_s': missing from the header"
measured "$armsim" validate /dev/zero
refused "validate /dev/zero" "/dev/zero: is a device, not a file"
# allan streams a long recording: 4 M rows (the whole record held would be ~600 MB)
awk 'BEGIN { print "t_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2";
             srand(1); for (i = 0; i < 4000000; i++)
               printf "%.2f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f\n", i / 100, rand() - 0.5, rand() - 0.5,
                      rand() - 0.5, rand() - 0.5, rand() - 0.5, 9.81 + rand() - 0.5 }' \
  >"$tmp/long.csv"
measured "$armsim" allan "$tmp/long.csv" -o "$tmp/allan"
check "allan on 4 M rows exits 0" test "$rc" -eq 0
check "... with progress" grep -q "armsim allan: 2.1 M rows read" "$tmp/err"
check "... reads every row" grep -q "4000000 samples at 100 Hz" "$tmp/out"
check "... and stays small" small "allan 4 M rows"
rm -f "$tmp/long.csv"

# 13: a huge field is quoted in part
{
  echo "t_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2,mag_x_uT,mag_y_uT,mag_z_uT"
  printf '0,%s,0,0,0,0,9.8,20,0,40\n' "$(head -c 60000 /dev/zero | tr '\0' x)"
} >"$tmp/wide.csv"
measured "$armsim" track --imu "$tmp/wide.csv" -o "$tmp/q.csv" -q
refused "a 60 kB cell" "'x\{80\}… (60000 bytes in all)' is not a number"
check "... in a short line" test "$(wc -c <"$tmp/err")" -lt 400
{
  echo "t_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2,mag_x_uT,mag_y_uT,mag_z_uT"
  head -c 5000000 /dev/zero | tr '\0' x
  echo
} >"$tmp/huge.csv"
measured "$armsim" track --imu "$tmp/huge.csv" -o "$tmp/q.csv" -q
refused "a 5 MB line" "huge.csv:2: line longer than 65536 bytes"
printf 'name: x\nmodel: %s/models/arm.xml\nmotion: {kind: elbow_cycles, count: %s}\n' "$src" \
  "$(head -c 100000 /dev/zero | tr '\0' 7)" >"$tmp/bignum.yaml"
measured "$armsim" validate "$tmp/bignum.yaml"
check "a 100 kB scalar exits 2" test "$rc" -eq 2
check "... in a short line" test "$(wc -c <"$tmp/err")" -lt 400

# 14: keyframes are bounded (and load in time linear in their number)
{
  printf 'name: many\nmodel: %s/models/arm.xml\nmotion:\n  kind: keyframes\n  keyframes:\n' "$src"
  awk 'BEGIN { for (i = 0; i < 20001; i++) printf "    - {joints_deg: {elbow_flexion: %d}, move_s: 0.1}\n", i % 90 }'
} >"$tmp/many.yaml"
measured "$armsim" validate "$tmp/many.yaml"
refused "20001 keyframes" "motion.keyframes: 20001 keyframes: at most 20000"
head -c 3000000 /dev/zero | tr '\0' '#' >"$tmp/big.yaml"
measured "$armsim" validate "$tmp/big.yaml"
refused "a 3 MB scenario" "big.yaml: 3000000 bytes: a scenario file is at most 2097152 bytes"

# 15: a FIFO, a folder or a device where a file is meant
mkfifo "$tmp/fifo.yaml"
measured timeout 10 "$armsim" validate "$tmp/fifo.yaml"
refused "a FIFO scenario" "fifo.yaml: is a FIFO (a named pipe), not a file"
printf 'name: m\nmotion: {kind: elbow_cycles, count: 1}\nmodel: %s\n' "$tmp" >"$tmp/dir_model.yaml"
measured "$armsim" validate "$tmp/dir_model.yaml"
refused "a folder as the model" "model: model file $tmp is a folder, not a file"
printf 'name: m\nmotion: {kind: elbow_cycles, count: 1}\nmodel: /dev/null\n' >"$tmp/dev_model.yaml"
measured "$armsim" validate "$tmp/dev_model.yaml"
refused "a device as the model" "model file /dev/null is a device, not a file"
measured timeout 10 "$armsim" track --imu "$tmp/sq/imu_upper.csv" --calibration "$tmp/fifo.yaml" \
  -o "$tmp/q.csv" -q
refused "a FIFO as --calibration" "is a FIFO (a named pipe), not a file"

# 16: messages
printf 'name: a\xffb\ndescription: c\xfed\nmodel: %s/models/arm.xml\nmotion: {kind: elbow_cycles, count: 1}\n' \
  "$src" >"$tmp/bytes.yaml"
run "$armsim" run "$tmp/bytes.yaml" -o "$tmp/bytes" -q
check "a name of non-UTF-8 bytes runs" test "$rc" -eq 0
check "... and its metrics.json is UTF-8" iconv -f UTF-8 -t UTF-8 -o /dev/null "$tmp/bytes/metrics.json"
check "... with U+FFFD for the bytes" grep -q "\"scenario\": \"a$(printf '\xef\xbf\xbd')b\"" \
  "$tmp/bytes/metrics.json"
{
  printf 'name: deep\nmotion: '
  head -c 10000 /dev/zero | tr '\0' '['
  head -c 10000 /dev/zero | tr '\0' ']'
  echo
} >"$tmp/deep.yaml"
measured "$armsim" validate "$tmp/deep.yaml"
refused "10000-deep YAML" "YAML nested more than 499 levels deep"
printf '<mujoco><worldbody></worldbody></mujocoX>' >"$tmp/bad.xml"
printf 'name: m\nmotion: {kind: elbow_cycles, count: 1}\nmodel: %s\n' "$tmp/bad.xml" >"$tmp/badxml.yaml"
measured "$armsim" validate "$tmp/badxml.yaml"
refused "a broken MJCF" "XML parse error"
check "... without a literal \\n" bash -c "! grep -qF '\\n' '$tmp/err'"
run "$armsim" calibrate "$tmp/sq/imu_upper.csv" -o "$tmp/cal.json" --window-s -1
check "calibrate --window-s -1 exits 2" test "$rc" -eq 2
check "... naming the option" grep -q "error: --window-s must be > 0" "$tmp/err"
tr ',' ';' <"$tmp/sq/imu_upper.csv" >"$tmp/semi.csv"
run "$armsim" track --imu "$tmp/semi.csv" -o "$tmp/q.csv" -q
check "a ;-separated CSV exits 2" test "$rc" -eq 2
check "... with a hint" grep -q "the header has no ',' but has ';': the columns must be separated by commas" "$tmp/err"
{
  echo "t_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2,mag_x_uT,mag_y_uT,mag_z_uT"
  for i in $(seq 1 30); do echo "${i}e306,0,0,0,0,0,9.8,20,0,40"; done
} >"$tmp/far.csv"
run "$armsim" track --imu "$tmp/far.csv" -o "$tmp/q.csv"
check "times near 1e308 print short" bash -c "[ \$(wc -L <'$tmp/out') -lt 300 ]"
for s in -1 18446744073709551616 1e23 2.5; do
  run "$armsim" run "$sq" --seed "$s" -o "$tmp/seed" -q
  check "--seed $s exits 2" test "$rc" -eq 2
  check "... saying what a seed is" grep -q "a seed is" "$tmp/err"
done
run "$armsim" run "$sq" --seed 18446744073709551615 -o "$tmp/seed" -q
check "--seed 2^64-1 runs" test "$rc" -eq 0
run "$armsim" run "$sq" --set seed=9007199254740993 -o "$tmp/seed" -q
check "--set seed=2^53+1 is that seed, not rounded" grep -q '"seed": 9007199254740993,' "$tmp/seed/metrics.json"
run "$armsim" validate "$sq" --set seed=18446744073709551616
check "--set seed=2^64 exits 2" test "$rc" -eq 2
run "$armsim" render "$tmp/sq" --fps 1e-9 -o "$tmp/v.mp4"
check "--fps 1e-9 exits 2" test "$rc" -eq 2
check "... naming the range" grep -q "fps must be within \[1, 240\], not 1e-09" "$tmp/err"
awk -F, 'BEGIN { OFS = ","; CONVFMT = "%.17g" } NR >= 100 { $1 = $1 + 1e6 } { print }' \
  "$tmp/sq/imu_upper.csv" >"$tmp/gap.csv"
run "$armsim" allan "$tmp/gap.csv" -o "$tmp/gap_allan"
check "allan with a 1e6 s gap warns" grep -q "warning: .*gap.csv:100: 1 gap in time" "$tmp/err"
run "$armsim" calibrate "$tmp/gap.csv" -o "$tmp/gap_cal.json"
check "calibrate with a 1e6 s gap warns" grep -q "warning: .*gap.csv:100: 1 gap in time" "$tmp/err"
"$armsim" sweep "$src/scenarios/sweeps/smoke.yaml" -o "$tmp/sweep" -q >/dev/null 2>&1
echo '{"run": 0, "variants": []}' >>"$tmp/sweep/journal.jsonl"
run "$armsim" sweep "$src/scenarios/sweeps/smoke.yaml" -o "$tmp/sweep" --resume -q
check "a journal line without its status exits 2" test "$rc" -eq 2
check "... as a corrupt journal" grep -q "corrupt journal line at byte .* (no status ok or failed)" "$tmp/err"

finish
