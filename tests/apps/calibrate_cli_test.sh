#!/usr/bin/env bash
# `armsim calibrate` as a user meets it: a recording of scenarios/paper_calibration.yaml is fitted
# (exit 0, status and Table 1 figures in the JSON), a recording whose poses the detector cannot
# find says so (exit 2, nothing written), a diverged solver exits 1 (nothing written), bad input
# exits 2 with one line, an unwritable output exits 3.
# Usage: calibrate_cli_test.sh ARMSIM SOURCE_DIR
set -uo pipefail
armsim=$1
src=$(cd "$2" && pwd)
source "$(dirname "${BASH_SOURCE[0]}")/../cli_lib.sh"
det=(--window-s 0.4 --acc-noise 0.02 --min-interval-s 0.6)

run "$armsim" calibrate --help
check "help exits 0" test "$rc" -eq 0
run "$armsim" run "$src/scenarios/paper_calibration.yaml" -o "$tmp/rec" -q
check "recording made" test -s "$tmp/rec/imu_fore.csv"

run "$armsim" calibrate "$tmp/rec/imu_fore.csv" -o "$tmp/cal.json" "${det[@]}"
check "lm fit exits 0" test "$rc" -eq 0
check "status converged" grep -q '"status": "converged"' "$tmp/cal.json"
check "26 poses found" grep -q '"poses": 26' "$tmp/cal.json"
check "summary printed" grep -q "raw mean 1.05.* g -> corrected mean 1.00" "$tmp/out"
check "no truth in a user's calibration" test -z "$(grep -E '"(floor_g|true|parameter_error)"' "$tmp/cal.json")"
check "the poses are listed" test "$(grep -c '"acc_mean_g"' "$tmp/cal.json")" -eq 26
check "bootstrap uncertainty by default (200 resamples)" grep -q '"resamples": 200' "$tmp/cal.json"
check "bootstrap: σ of the correction" grep -q '"C_upper_sd"' "$tmp/cal.json"
run "$armsim" calibrate "$tmp/rec/imu_fore.csv" -o "$tmp/nob.json" --bootstrap 0 "${det[@]}"
check "--bootstrap 0 exits 0" test "$rc" -eq 0
check "--bootstrap 0: no uncertainty block" test -z "$(grep '"uncertainty"' "$tmp/nob.json")"
run "$armsim" calibrate "$tmp/rec/imu_fore.csv" -o "$tmp/nob.json" --bootstrap -3 "${det[@]}"
check "--bootstrap -3 refused, exit 2 (got $rc)" test "$rc" -eq 2
# the defaults: the noise measured on the first second (at rest), a window and shortest pose for
# 2 s holds
run "$armsim" calibrate "$tmp/rec/imu_fore.csv" -o "$tmp/defaults.json"
check "defaults: exit 0 (got $rc: $err)" test "$rc" -eq 0
check "defaults: all 26 poses" grep -q '"poses": 26' "$tmp/defaults.json"
check "defaults: noise from the initial rest" grep -q '"acc_noise_from": "initial rest"' "$tmp/defaults.json"
check "defaults: a converged fit says converged" grep -q "solver lm: converged" "$tmp/out"
check "defaults: nothing reads like a failure" test -z "$(grep -i -E "fail|no descent|error" "$tmp/out")"
check "defaults: the gyro fitted" grep -q "gyro: offset from the rest at 0.0-.* s; T from 25 moves (offset during each: adjacent_holds)" "$tmp/out"
check "defaults: the magnetometer aligned" grep -q "mag: |m|/52 .*into the accelerometer's frame 5.5[0-9]*° (dip 58.00°, 26 poses)" "$tmp/out"
check "defaults: a versioned file" grep -q '"format": "armsim-calibration"' "$tmp/defaults.json"
awk -F, 'NR == 1 || $1 >= 3.2' "$tmp/rec/imu_fore.csv" >"$tmp/moving_start.csv"
run "$armsim" calibrate "$tmp/moving_start.csv" -o "$tmp/ms.json"
check "no initial rest: exit 2 (got $rc)" test "$rc" -eq 2
check "no initial rest: one line" test "$(wc -l <"$tmp/err")" -eq 1
check "no initial rest: says so (got: $(cat "$tmp/err"))" grep -q "does not start at rest: .*give --acc-noise" "$tmp/err"
check "no initial rest: nothing written" test ! -e "$tmp/ms.json"
run "$armsim" calibrate "$tmp/moving_start.csv" -o "$tmp/ms.json" --acc-noise 0.025
check "no initial rest but --acc-noise given: exit 0 (got $rc: $err)" test "$rc" -eq 0
awk -F, 'NR == 1 || $1 < 2.9' "$tmp/rec/imu_fore.csv" >"$tmp/one_pose.csv"
run "$armsim" calibrate "$tmp/one_pose.csv" -o "$tmp/one.json"
check "one pose: exit 2 (got $rc)" test "$rc" -eq 2
check "one pose: says how many it needs (got: $(cat "$tmp/err"))" grep -q "1 static poses: .*at least 9 are needed" "$tmp/err"
check "one pose: nothing written" test ! -e "$tmp/one.json"
run "$armsim" calibrate "$tmp/rec/imu_fore.csv" -o "$tmp/nogyro.json" --sensor accel
check "--sensor accel: exit 0 (got $rc)" test "$rc" -eq 0
check "--sensor accel: no gyro block" test -z "$(grep '"gyro"' "$tmp/nogyro.json")"
check "--sensor accel: no mag block" test -z "$(grep '"mag"' "$tmp/nogyro.json")"
cut -d, -f1-7 "$tmp/rec/imu_fore.csv" >"$tmp/nomag.csv"
run "$armsim" calibrate "$tmp/nomag.csv" -o "$tmp/nomag.json" --sensor accel,mag
check "--sensor mag without a magnetometer: exit 2 (got $rc)" test "$rc" -eq 2
check "--sensor mag without a magnetometer: says so" grep -q "no magnetometer samples" "$tmp/err"
check "--sensor mag without a magnetometer: nothing written" test ! -e "$tmp/nomag.json"
run "$armsim" calibrate "$tmp/nomag.csv" -o "$tmp/nomag.json"
check "no magnetometer, default sensors: exit 0 (got $rc)" test "$rc" -eq 0
check "no magnetometer, default sensors: no mag block" test -z "$(grep '"mag"' "$tmp/nomag.json")"
run "$armsim" calibrate "$tmp/rec/imu_fore.csv" -o "$tmp/x.json" --sensor baro
check "--sensor baro refused, exit 2 (got $rc)" test "$rc" -eq 2
# the file drives track: all three corrections applied (the filter runs on the corrected samples)
run "$armsim" track --imu "$tmp/rec/imu_fore.csv" -o "$tmp/track.csv" --calibration "$tmp/defaults.json"
check "track --calibration with a three-sensor file: exit 0 (got $rc: $err)" test "$rc" -eq 0
run "$armsim" calibrate "$tmp/rec/imu_fore.csv" -o "$tmp/x.json" --gyro-bias sometimes
check "--gyro-bias sometimes refused, exit 2 (got $rc)" test "$rc" -eq 2
# a part clipped at ±9.5 m/s²: the poses with an axis near g hold its full scale
awk -F, 'BEGIN { OFS = "," } NR == 1 { print; next } { for (i = 5; i <= 7; i++) { if ($i > 9.5) $i = 9.5; if ($i < -9.5) $i = -9.5 } print }' \
  "$tmp/rec/imu_fore.csv" >"$tmp/clipped.csv"
run "$armsim" calibrate "$tmp/clipped.csv" -o "$tmp/clipped.json"
check "saturated pose: exit 2 (got $rc)" test "$rc" -eq 2
check "saturated pose: one line" test "$(wc -l <"$tmp/err")" -eq 1
check "saturated pose: says so (got: $(cat "$tmp/err"))" grep -q "static pose [0-9]* (t .* s): acc_[xyz] holds the recording's extreme .* the part is saturated there" "$tmp/err"
check "saturated pose: nothing written" test ! -e "$tmp/clipped.json"
run "$armsim" calibrate "$tmp/rec/imu_fore.csv" -o "$tmp/x.json" --acc-noise loud
check "--acc-noise loud refused, exit 2 (got $rc)" test "$rc" -eq 2
run "$armsim" calibrate --help
for d in "--window-s FLOAT=0.5" "--min-interval-s FLOAT=0.5" "--acc-noise TEXT=rest" \
  "--init-s FLOAT:FLOAT in [0.1 - 60]=1" "--solver TEXT:{lm,acor,aco_paper}=lm" \
  "--bootstrap INT:INT in [0 - 10000]=200" "--threshold-factor FLOAT=2" "--folds INT:INT in [2 - 50]=5" \
  "--gyro-bias TEXT:{adjacent_holds,initial_rest}=adjacent_holds"; do
  check "help prints the default: $d" grep -q -F -e "$d" "$tmp/out"
done
run "$armsim" calibrate "$tmp/rec/imu_fore.csv" -o "$tmp/acor.json" --solver acor "${det[@]}"
check "acor fit exits 0" test "$rc" -eq 0

run "$armsim" calibrate "$tmp/rec/imu_fore.csv" -o "$tmp/none.json" --window-s 1 --min-interval-s 2.5
check "a detector too slow for 2 s holds: exit 2 (got $rc)" test "$rc" -eq 2
check "no poses: one line on stderr" test "$(wc -l <"$tmp/err")" -eq 1
check "no poses: says how many it needs and what to change (got: $(cat "$tmp/err"))" \
  grep -q "0 static poses: .*at least 9 are needed.*give --window-s, --min-interval-s, --acc-noise); no calibration written" "$tmp/err"
check "no poses: no calibration file" test ! -e "$tmp/none.json"
echo keep >"$tmp/kept.json"
run "$armsim" calibrate "$tmp/rec/imu_fore.csv" -o "$tmp/kept.json" --window-s 1 --min-interval-s 2.5
check "no poses: an existing file is left as it was" test "$(cat "$tmp/kept.json")" = keep
run "$armsim" calibrate "$tmp/rec/imu_fore.csv" -o "$tmp/s.json" --solver aco_paper --objective signed "${det[@]}"
check "the printed signed objective diverges: exit 1" test "$rc" -eq 1
check "says diverged" grep -q "solver aco_paper: diverged" "$tmp/out"
check "diverged: says nothing was written" grep -q "no calibration written" "$tmp/out"
check "diverged: no calibration file" test ! -e "$tmp/s.json"

run "$armsim" calibrate "$tmp/missing.csv"
check "missing file exits 2" test "$rc" -eq 2
check "missing file: one line" test "$(wc -l <"$tmp/err")" -eq 1
run "$armsim" calibrate "$tmp/rec/imu_fore.csv" --solver magic
check "unknown solver exits 2" test "$rc" -eq 2
run "$armsim" calibrate "$tmp/rec/imu_fore.csv" --objective abs
check "lm with abs exits 2" test "$rc" -eq 2
# a scenario takes the calibration file: the paper's square with the paper's raw accelerometer
raw=(--set imu.upper.accel=paper_raw_accel --set imu.fore.accel=paper_raw_accel)
wrist() { grep -A20 '"wrist": {' "$1/metrics.json" | grep '"rmse_3d_cm"' | head -n1 | tr -dc '0-9.'; }
run "$armsim" run "$src/scenarios/paper_square.yaml" -o "$tmp/sq_raw" -q "${raw[@]}"
run "$armsim" run "$src/scenarios/paper_square.yaml" -o "$tmp/sq_cal" -q "${raw[@]}" \
  --set imu.upper.calibration_file="$tmp/cal.json" --set imu.fore.calibration_file="$tmp/cal.json"
check "calibration file recorded in metrics" grep -q '"calibration_file"' "$tmp/sq_cal/metrics.json"
check "calibrated wrist error below uncalibrated" awk -v a="$(wrist "$tmp/sq_cal")" -v b="$(wrist "$tmp/sq_raw")" 'BEGIN { exit !(a < b) }'
echo '{"K": [[1, 0], [0, 1]]}' >"$tmp/bad_cal.json"
run "$armsim" validate "$src/scenarios/paper_square.yaml" --set imu.fore.calibration_file="$tmp/bad_cal.json"
check "a bad calibration file exits 2" test "$rc" -eq 2
check "and names the key" grep -q "imu.fore.calibration_file" "$tmp/err"
touch "$tmp/file"
run "$armsim" calibrate "$tmp/rec/imu_fore.csv" -o "$tmp/file/cal.json" "${det[@]}"
check "unwritable output exits 3" test "$rc" -eq 3
finish
