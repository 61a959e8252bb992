#!/usr/bin/env bash
# Command-line behaviour of `armsim`: --help everywhere, exit status 0/1/2, one-line errors that
# name file:line:column and key, byte-identical metrics for the same seed, regress + JUnit.
# Usage: cli_test.sh ARMSIM SOURCE_DIR
set -uo pipefail
armsim=$1
src=$(cd "$2" && pwd)
source "$(dirname "${BASH_SOURCE[0]}")/../cli_lib.sh"

# --help on every command
for sub in "" run validate regress; do
  run "$armsim" $sub --help
  check "help $sub exits 0" test "$rc" -eq 0
  check "help $sub prints usage" grep -q -i "usage" "$tmp/out"
done

# bad options: exit 2, one line on stderr
run "$armsim" run
check "missing scenario exits 2" test "$rc" -eq 2
check "missing scenario: one line" test "$(wc -l <"$tmp/err")" -eq 1
run "$armsim" frobnicate
check "unknown command exits 2" test "$rc" -eq 2
run "$armsim" run "$src/scenarios/paper_elbow_flexion.yaml" --seed notanumber
check "bad --seed exits 2" test "$rc" -eq 2

# bad scenario: exit 2, file:line:col: key
printf 'name: bad\nmotion:\n  kind: elbow_cycles\n  cuont: 3\n' >"$tmp/bad.yaml"
run "$armsim" run "$tmp/bad.yaml" -o "$tmp/badrun"
check "bad scenario exits 2" test "$rc" -eq 2
check "bad scenario names file:line:col and key" grep -q "bad.yaml:4:3: motion.cuont: unknown key" "$tmp/err"
check "bad scenario: one line" test "$(wc -l <"$tmp/err")" -eq 1
check "bad scenario writes nothing" test ! -e "$tmp/badrun"
run "$armsim" validate "$tmp/bad.yaml"
check "validate bad exits 2" test "$rc" -eq 2
run "$armsim" validate "$src/scenarios/paper_square.yaml" --set motion.center_m='[0.7,0,-0.25]'
check "validate finds an unreachable path" test "$rc" -eq 2
check "unreachable path message" grep -q "out of reach" "$tmp/err"
run "$armsim" validate "$src/scenarios/paper_square.yaml" --set motion.carrying_deg=15 --set arm.laxity_rms_deg=3
check "laxity beyond the carrying range exits 2" test "$rc" -eq 2
check "laxity message names the key" grep -q "arm.laxity_rms_deg: the carrying hinge reaches" "$tmp/err"
run "$armsim" validate "$src"/scenarios/*.yaml
check "validate shipped scenarios exits 0" test "$rc" -eq 0

# a missed expectation: exit 1, with value and bound, and the outputs still written
run "$armsim" run "$src/scenarios/paper_elbow_flexion.yaml" -o "$tmp/miss" -q \
  --set 'expect=[{metric: position.wrist.rmse_3d_cm, max: 0.000001}]'
check "missed expectation exits 1" test "$rc" -eq 1
check "missed expectation printed" grep -q "expectation missed: position.wrist.rmse_3d_cm = .* > max 1e-06" "$tmp/out"
check "metrics.json says failed" grep -q '"passed": false' "$tmp/miss/metrics.json"

# a run: the four files, the IMU header, determinism apart from timing
run "$armsim" run "$src/scenarios/paper_elbow_flexion.yaml" -o "$tmp/a" -q --seed 5
check "run exits 0" test "$rc" -eq 0
for f in metrics.json timeseries.csv imu_upper.csv imu_fore.csv; do
  check "run wrote $f" test -s "$tmp/a/$f"
done
check "IMU CSV header" test "$(head -n1 "$tmp/a/imu_fore.csv")" = \
  "t_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2,mag_x_uT,mag_y_uT,mag_z_uT"
check "no temporary files left" test -z "$(ls "$tmp/a" | grep tmp)"
"$armsim" run "$src/scenarios/paper_elbow_flexion.yaml" -o "$tmp/b" -q --seed 5 >/dev/null 2>&1
# apart from the timings and the command line (its -o differs)
strip() {
  awk '/"command_line": \[/ { skip = 1 } skip { if ($0 ~ /\]/) skip = 0; next } { print }' "$1" |
    grep -v -E '"(wall_s|realtime_factor)"'
}
check "metrics byte-identical apart from timing" cmp -s <(strip "$tmp/a/metrics.json") <(strip "$tmp/b/metrics.json")
check "timeseries byte-identical" cmp -s "$tmp/a/timeseries.csv" "$tmp/b/timeseries.csv"
check "seed recorded" grep -q '"seed": 5' "$tmp/a/metrics.json"

# output folder that cannot be written: exit 3, clear message
touch "$tmp/file"
run "$armsim" run "$src/scenarios/paper_elbow_flexion.yaml" -o "$tmp/file/sub" -q
check "unwritable output exits 3" test "$rc" -eq 3
check "unwritable output message names the folder" grep -q "$tmp/file/sub" "$tmp/err"

# regress: table, JUnit, exit 1 when one scenario misses
mkdir -p "$tmp/suite"
cp "$src/scenarios/paper_elbow_flexion.yaml" "$tmp/suite/ok.yaml"
sed -i "s|model: ../models/arm.xml|model: $src/models/arm.xml|" "$tmp/suite/ok.yaml"
run "$armsim" regress "$tmp/suite" -j 2 --junit "$tmp/report.xml"
check "regress all pass exits 0" test "$rc" -eq 0
check "regress table lists the scenario" grep -q "paper_elbow_flexion .*pass" "$tmp/out"
check "JUnit written" grep -q '<testcase classname="armsim.scenarios" name="paper_elbow_flexion"' "$tmp/report.xml"
sed -e 's/max: 0.3}/max: 0.00001}/' -e 's/^name: .*/name: tight/' "$tmp/suite/ok.yaml" >"$tmp/suite/tight.yaml"
run "$armsim" regress "$tmp/suite" -j 2 --junit "$tmp/report.xml"
check "regress with a miss exits 1" test "$rc" -eq 1
check "JUnit has the failure" grep -q '<failure message="position.wrist.rmse_3d_cm' "$tmp/report.xml"
check "JUnit counts" grep -q 'tests="2" failures="1" errors="0"' "$tmp/report.xml"
cp "$tmp/bad.yaml" "$tmp/suite/zbad.yaml"
run "$armsim" regress "$tmp/suite"
check "regress with bad input exits 2" test "$rc" -eq 2

# times in milliseconds: refused with the unit it looks like, read with --time-unit ms
awk -F, 'BEGIN { OFS = ","; CONVFMT = "%.17g" } NR > 1 { $1 = $1 * 1000 } { print }' \
  "$tmp/a/imu_upper.csv" >"$tmp/ms.csv"
for cmd in "track --imu $tmp/ms.csv -o $tmp/ms_q.csv" "allan $tmp/ms.csv -o $tmp/ms_allan" \
  "calibrate $tmp/ms.csv -o $tmp/ms_cal.json" "track --upper $tmp/ms.csv --fore $tmp/ms.csv -o $tmp/ms_arm"; do
  run "$armsim" $cmd
  check "${cmd%% *} on times in ms exits 2" test "$rc" -eq 2
  check "... naming the unit" grep -q "median time step is 40 s (0.025 Hz): no IMU records that slowly, so the times are not in seconds; if they are milliseconds, give --time-unit ms" "$tmp/err"
done
check "... and writes nothing" test ! -e "$tmp/ms_q.csv" -a ! -e "$tmp/ms_allan" -a ! -e "$tmp/ms_cal.json"
run "$armsim" track --imu "$tmp/ms.csv" -o "$tmp/ms_q.csv" --time-unit ms -q
check "track --time-unit ms reads them" test "$rc" -eq 0
check "... as seconds" grep -q "25.0 Hz" "$tmp/out"
run "$armsim" track --imu "$tmp/ms.csv" -o "$tmp/ms_q.csv" --time-unit hours -q
check "--time-unit hours exits 2" test "$rc" -eq 2

# a header of the file's own names, mapped with --columns: the same tracking
{
  echo "Time,GyroX,GyroY,GyroZ,AccX,AccY,AccZ,MagX,MagY,MagZ"
  tail -n +2 "$tmp/a/imu_upper.csv"
} >"$tmp/foreign.csv"
run "$armsim" track --imu "$tmp/foreign.csv" -o "$tmp/foreign_q.csv" -q
check "a foreign header exits 2" test "$rc" -eq 2
check "... pointing at --columns" grep -q "map them with --columns COLUMN=NAME" "$tmp/err"
map=t_s=Time,gx=GyroX,gy=GyroY,gz=GyroZ,ax=AccX,ay=AccY,az=AccZ,mx=MagX,my=MagY,mz=MagZ
run "$armsim" track --imu "$tmp/foreign.csv" -o "$tmp/foreign_q.csv" -q --columns "$map"
check "track --columns reads it" test "$rc" -eq 0
"$armsim" track --imu "$tmp/a/imu_upper.csv" -o "$tmp/own_q.csv" -q >/dev/null 2>&1
check "... and tracks it as armsim's own header" cmp -s "$tmp/foreign_q.csv" "$tmp/own_q.csv"
run "$armsim" allan "$tmp/foreign.csv" -o "$tmp/foreign_allan" -q --columns "$map"
check "allan --columns reads it" test "$rc" -eq 0
run "$armsim" track --imu "$tmp/foreign.csv" -o "$tmp/foreign_q.csv" --columns gyro_x=GyroX
check "--columns with an unknown column exits 2" test "$rc" -eq 2
check "... listing the known ones" grep -q "'gyro_x' is not one of armsim's columns (t_s, gyr_x_radps" "$tmp/err"
run "$armsim" track --imu "$tmp/foreign.csv" -o "$tmp/foreign_q.csv" --columns t_s=Zeit
check "--columns naming an absent column says so" grep -q "column 'Zeit': missing from the header (--columns t_s=Zeit)" "$tmp/err"

# an option error points at the help of the command it was for
run "$armsim" track --imu "$src/tests/data/broad/01_undisturbed_slow_rotation_A_30-46s_imu.csv"
check "track without -o exits 2" test "$rc" -eq 2
check "... pointing at armsim track --help" grep -q "(see armsim track --help)" "$tmp/err"

finish
