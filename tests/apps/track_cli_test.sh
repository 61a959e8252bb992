#!/usr/bin/env bash
# `armsim track` as a user meets it (docs/track.md): --help; one IMU of a paper_square run tracked
# in ENU and NED (the outputs differ by q_enu_ned exactly, and NED matches the run's truth);
# the flags of a recording with a NaN row and a gap; every bad input exiting 2 with one line that
# names file:line and column and writing nothing; an unwritable output exiting 3; the arm mode
# against the run's truth; --calibration undoing a known accelerometer error; --reference scoring.
# Usage: track_cli_test.sh ARMSIM SOURCE_DIR
set -uo pipefail
armsim=$1
src=$(cd "$2" && pwd)
source "$(dirname "${BASH_SOURCE[0]}")/../cli_lib.sh"
one_line() { test "$(wc -l <"$tmp/err")" -eq 1; }
# awk_ok PROGRAM FILES...: awk exits 0 when the program says so (exit !ok in END)
awk_ok() { local prog=$1; shift; awk -F, "$prog" "$@"; }
excerpt_imu="$src/tests/data/broad/01_undisturbed_slow_rotation_A_30-46s_imu.csv"
excerpt_ref="$src/tests/data/broad/01_undisturbed_slow_rotation_A_30-46s_ref.csv"

# --help
run "$armsim" track --help
check "help exits 0" test "$rc" -eq 0
check "help prints usage" grep -q -i "usage" "$tmp/out"
for opt in --imu --frame --filter --calibration --reference --score-json --upper --fore \
  --upper-length --fore-length --calibration-upper --calibration-fore --variant --quiet \
  --gyro-samples --mag-delay --offline --offline-heading; do
  check "help names $opt" grep -q -- "$opt" "$tmp/out"
done
check "help documents the flag bits" grep -q "128 at rest" "$tmp/out"

# a recording: the paper's square, ideal sensors, 25 Hz
run "$armsim" run "$src/scenarios/paper_square.yaml" -o "$tmp/sq" -q
check "recording made" test -s "$tmp/sq/imu_fore.csv"
rows=$(($(wc -l <"$tmp/sq/imu_fore.csv") - 1))

# one IMU, ENU (default) and NED
run "$armsim" track --imu "$tmp/sq/imu_fore.csv" -o "$tmp/enu.csv"
check "track exits 0" test "$rc" -eq 0
check "track: nothing on stderr (got: $err)" test -z "$err"
check "summary names the output" grep -q "wrote $tmp/enu.csv (sensor -> ENU)" "$tmp/out"
check "header" test "$(head -n1 "$tmp/enu.csv")" = "t_s,qw,qx,qy,qz,flags"
check "one row per sample" test "$(($(wc -l <"$tmp/enu.csv") - 1))" -eq "$rows"
check "times copied" test "$(cut -d, -f1 "$tmp/enu.csv" | tail -n +2 | md5sum)" = \
  "$(cut -d, -f1 "$tmp/sq/imu_fore.csv" | tail -n +2 | md5sum)"
check "unit quaternions with w >= 0" awk_ok 'NR > 1 { n = $2*$2 + $3*$3 + $4*$4 + $5*$5;
  if (n < 0.999999 || n > 1.000001 || $2 < 0) bad++ } END { exit bad > 0 }' "$tmp/enu.csv"
check "first row initialises (flag 8)" test "$(awk -F, 'NR == 2 { print $6 }' "$tmp/enu.csv")" = 8
check "no temporary files left" test -z "$(ls "$tmp" | grep '\.tmp\.')"
run "$armsim" track --imu "$tmp/sq/imu_fore.csv" --frame ned -o "$tmp/ned.csv"
check "--frame ned exits 0" test "$rc" -eq 0
check "summary says NED" grep -q "(sensor -> NED)" "$tmp/out"
# q_enu = q_enu_ned ⊗ q_ned with q_enu_ned = (0, √½, √½, 0): equal up to sign (and the 1e-9
# rounding of the files), row by row
check "ENU = q_enu_ned * NED on every row" awk_ok 'NR == FNR { w[FNR] = $2; x[FNR] = $3; y[FNR] = $4; z[FNR] = $5; next }
  FNR > 1 { s = sqrt(0.5); ew = -s*(x[FNR] + y[FNR]); ex = s*(w[FNR] + z[FNR]); ey = s*(w[FNR] - z[FNR]); ez = s*(y[FNR] - x[FNR]);
    dm = ($2 - ew)^2 + ($3 - ex)^2 + ($4 - ey)^2 + ($5 - ez)^2; dp = ($2 + ew)^2 + ($3 + ex)^2 + ($4 + ey)^2 + ($5 + ez)^2;
    if (dp < dm) dm = dp; if (sqrt(dm) > 1e-8) bad++; n++ }
  END { exit !(n > 0 && bad == 0) }' "$tmp/ned.csv" "$tmp/enu.csv"
# NED against the run's truth (true_q_world_fore_*, sensor → NED): ideal sensors, within 1°
check "NED orientation within 1 degree of the truth" awk_ok 'NR == FNR { if (FNR == 1) { for (i = 1; i <= NF; i++) c[$i] = i; next }
    w[FNR] = $c["true_q_world_fore_w"]; x[FNR] = $c["true_q_world_fore_x"]; y[FNR] = $c["true_q_world_fore_y"]; z[FNR] = $c["true_q_world_fore_z"]; next }
  FNR > 1 { d = w[FNR]*$2 + x[FNR]*$3 + y[FNR]*$4 + z[FNR]*$5; if (d < 0) d = -d; if (d > 1) d = 1;
    a = 2 * atan2(sqrt(1 - d*d), d) * 57.29578; if (a > m) m = a }
  END { print "max error " m " deg" > "/dev/stderr"; exit !(m < 1.0) }' "$tmp/sq/timeseries.csv" "$tmp/ned.csv"
# --gyro-samples: the paper square's simulated samples are instantaneous rates; read as interval
# means they give another estimate (half a sample of lead), still within 1° here
run "$armsim" track --imu "$tmp/sq/imu_fore.csv" --gyro-samples instantaneous -o "$tmp/inst.csv"
check "--gyro-samples instantaneous exits 0" test "$rc" -eq 0
check "--gyro-samples changes the estimate" test "$(md5sum <"$tmp/inst.csv")" != "$(md5sum <"$tmp/enu.csv")"
run "$armsim" track --imu "$tmp/sq/imu_fore.csv" --gyro-samples trapezoidal -o "$tmp/bad.csv"
check "--gyro-samples trapezoidal refused with exit 2 (got $rc)" test "$rc" -eq 2
check "--gyro-samples error names the option (got: $err)" grep -q -- "--gyro-samples" "$tmp/err"
# --mag-delay: a fixed delay, or estimate; out of range refused
run "$armsim" track --imu "$tmp/sq/imu_fore.csv" --mag-delay 0.01 -o "$tmp/md.csv"
check "--mag-delay 0.01 exits 0" test "$rc" -eq 0
check "--mag-delay changes the estimate" test "$(md5sum <"$tmp/md.csv")" != "$(md5sum <"$tmp/enu.csv")"
for bad in 0.5 -0.2 abc; do
  run "$armsim" track --imu "$tmp/sq/imu_fore.csv" --mag-delay "$bad" -o "$tmp/bad.csv"
  check "--mag-delay $bad refused with exit 2 (got $rc)" test "$rc" -eq 2
done
check "--mag-delay error names the range (got: $err)" grep -q "0.1" "$tmp/err"
for f in euler euler_paper quat; do
  run "$armsim" track --imu "$tmp/sq/imu_fore.csv" --filter "$f" -o "$tmp/f_$f.csv"
  check "--filter $f exits 0" test "$rc" -eq 0
  check "--filter $f named in the summary" grep -q "filter $f:" "$tmp/out"
done
check "euler and euler_paper differ" test "$(md5sum <"$tmp/f_euler.csv")" != "$(md5sum <"$tmp/f_euler_paper.csv")"

# flags: a NaN on data line 10 (file line 11) and 10 samples missing after file line 50
awk -F, -v OFS=, 'NR == 11 { $2 = "nan" } !(NR > 50 && NR <= 60) { print }' "$tmp/sq/imu_fore.csv" >"$tmp/holes.csv"
run "$armsim" track --imu "$tmp/holes.csv" -o "$tmp/holes_out.csv"
check "holes exit 0" test "$rc" -eq 0
check "NaN warning names line, count and column (got: $err)" \
  grep -q "holes.csv:11: 1 row with NaN/Inf values (first here, column 'gyr_x_radps')" "$tmp/err"
check "gap warning names the line after the gap (got: $err)" grep -q "holes.csv:51: 1 gap in time" "$tmp/err"
check "two warning lines" test "$(grep -c warning "$tmp/err")" -eq 2
check "NaN row carries flag 1" test "$(awk -F, 'NR == 11 { print $6 % 2 }' "$tmp/holes_out.csv")" = 1
check "NaN row holds the previous estimate" test "$(awk -F, 'NR == 10 || NR == 11 { print $2 $3 $4 $5 }' "$tmp/holes_out.csv" | uniq | wc -l)" -eq 1
check "row after the gap carries flag 2" test "$(awk -F, 'NR == 51 { print int($6 / 2) % 2 }' "$tmp/holes_out.csv")" = 1
check "only those rows carry flags 1 and 2" test "$(awk -F, 'NR > 1 && $6 % 4 != 0' "$tmp/holes_out.csv" | wc -l)" -eq 2

# gaps are judged against the whole recording's median step, even when the first rows run at
# another rate: 5 000 rows at 100 Hz, then 20 000 at 1 kHz (median 1 ms: every 10 ms step is a gap)
awk 'BEGIN { print "t,gx,gy,gz,ax,ay,az,mx,my,mz"; t = 0
  for (i = 0; i < 25000; i++) { print t ",0.01,0,0,0,0,9.81,20,0,-40"; t += (i < 5000) ? 0.01 : 0.001 } }' >"$tmp/rates.csv"
run "$armsim" track --imu "$tmp/rates.csv" -o "$tmp/rates_out.csv"
check "two rates exit 0" test "$rc" -eq 0
check "two rates: 5000 rows flagged 2" test "$(awk -F, 'NR > 1 && int($6 / 2) % 2 == 1' "$tmp/rates_out.csv" | wc -l)" -eq 5000
check "two rates: one warning with the whole median (got: $err)" \
  test "$(grep -c "5000 gaps in time (step > 5 × the median 0.001 s" "$tmp/err")" -eq 1

# bad input: exit 2, one line naming file:line and column, no output written (and an existing
# output left as it was)
head -n 40 "$tmp/sq/imu_fore.csv" >"$tmp/good.csv"
bad() {  # bad NAME EXPECTED-MESSAGE-REGEX [EXTRA ARGS...]  (reads $tmp/NAME.csv)
  local name=$1 msg=$2
  shift 2
  run "$armsim" track --imu "$tmp/$name.csv" -o "$tmp/never_$name.csv" "$@"
  check "$name exits 2 (got $rc)" test "$rc" -eq 2
  check "$name: one line on stderr" one_line
  check "$name: message '$msg' (got: $err)" grep -q -E -e "$msg" "$tmp/err"
  check "$name writes nothing" test -z "$(ls "$tmp" | grep "never_$name")"
}
sed '1s/,gyr_y_radps,/,gyro_y,/' "$tmp/good.csv" >"$tmp/missing_col.csv"
bad missing_col "missing_col\.csv:1: column 'gyr_y_radps': missing from the header"
awk -F, -v OFS=, 'NR == 9 { $3 = "abc" } 1' "$tmp/good.csv" >"$tmp/text.csv"
bad text "text\.csv:9: column 'gyr_y_radps': 'abc' is not a number"
awk -F, -v OFS=, 'NR == 4 { NF = 9 } 1' "$tmp/good.csv" >"$tmp/columns.csv"
bad columns "columns\.csv:4: expected 10 columns as in the header, found 9"
: >"$tmp/empty.csv"
bad empty "empty\.csv:1: empty file"
head -n 1 "$tmp/good.csv" >"$tmp/header_only.csv"
bad header_only "header_only\.csv:2: no data rows"
awk -F, -v OFS=, 'NR == 6 { $1 = "0.01" } 1' "$tmp/good.csv" >"$tmp/time_back.csv"
bad time_back "time_back\.csv:6: column 't_s': time 0\.01 s does not increase \(line 5 has [0-9.]+ s\)"
awk -F, -v OFS=, 'NR == 7 { $1 = prev } { prev = $1 } 1' "$tmp/good.csv" >"$tmp/time_dup.csv"
bad time_dup "time_dup\.csv:7: column 't_s': time ([0-9.]+) s does not increase \(line 6 has \1 s\)"
awk -F, -v OFS=, 'NR == 8 { $1 = "nan" } 1' "$tmp/good.csv" >"$tmp/time_nan.csv"
bad time_nan "time_nan\.csv:8: column 't_s': 'nan' is not a finite number \(a time must be finite\)"
awk -F, -v OFS=, 'NR > 1 { $2 = "nan" } 1' "$tmp/good.csv" >"$tmp/all_nan.csv"
bad all_nan "all_nan\.csv: every row has a NaN/Inf value \(first at line 2\): nothing to track"
# units: the BROAD excerpt's gyro in deg/s, its accelerometer in g
awk -F, -v OFS=, 'NR > 1 { for (i = 2; i <= 4; i++) $i = $i * 57.29578 } 1' "$excerpt_imu" >"$tmp/degps.csv"
bad degps "degps\.csv:[0-9]+: columns gx,gy,gz: \|angular rate\| stays above 35 .*expected rad/s; these look like deg/s"
awk -F, -v OFS=, 'NR > 1 { for (i = 5; i <= 7; i++) $i = $i / 9.80665 } 1' "$excerpt_imu" >"$tmp/in_g.csv"
bad in_g "in_g\.csv: columns ax,ay,az: the median \|specific force\| is [0-9.]+, expected m/s² .*these look like g"
# the reference: row count, times, movement
bad good "imu_fore\.csv:1: column 'qw': missing from the header \(needs t_s,qw,qx,qy,qz,movement or t,qw,qx,qy,qz,movement\)" \
  --reference "$tmp/sq/imu_fore.csv"
# (the excerpt's first rows are at rest: their movement is set to 1 here, to be scored)
head -n 40 "$excerpt_imu" >"$tmp/ex40.csv"
head -n 40 "$excerpt_ref" | awk -F, -v OFS=, 'NR > 1 { $6 = 1 } 1' >"$tmp/moving_ref.csv"
head -n 30 "$tmp/moving_ref.csv" >"$tmp/short_ref.csv"
bad ex40 "short_ref\.csv: 29 rows, but .*ex40\.csv has 39: the reference needs one row per IMU row" --reference "$tmp/short_ref.csv"
awk -F, -v OFS=, 'NR == 12 { $1 = $1 + 0.001 } 1' "$tmp/moving_ref.csv" >"$tmp/shift_ref.csv"
bad ex40 "shift_ref\.csv:12: time [0-9.]+ s differs from .*ex40\.csv:12's [0-9.]+ s" --reference "$tmp/shift_ref.csv"
head -n 40 "$excerpt_ref" | awk -F, -v OFS=, 'NR == 13 { $6 = 2 } 1' >"$tmp/move_ref.csv"
bad ex40 "move_ref\.csv:13: column 'movement': '2' must be 0 or 1" --reference "$tmp/move_ref.csv"
head -n 40 "$excerpt_ref" >"$tmp/ex40_ref.csv"  # at rest: movement 0 everywhere
bad ex40 "ex40_ref\.csv: no row with movement = 1 and a finite quaternion \(0 with movement = 1\)" --reference "$tmp/ex40_ref.csv"
echo '{"K": [[1, 0], [0, 1]]}' >"$tmp/bad_cal.json"
bad good "bad_cal\.json: not a calibration \(need K \[3\]\[3\] and b_g \[3\]\)" --calibration "$tmp/bad_cal.json"
bad good "no_cal\.json: cannot open: No such file" --calibration "$tmp/no_cal.json"
bad good "--filter: .*magic" --filter magic
bad good "--frame: .*xyz" --frame xyz
bad good "--upper-length is for the arm" --upper-length 0.3
bad good "--score-json needs --reference" --score-json "$tmp/s.json"
bad good "--offline smooths the quat filter; --filter euler has no offline form" --offline --filter euler
bad good "--offline-heading needs --offline" --offline-heading smoothed
bad good "--offline-heading: .*sideways" --offline --offline-heading sideways
bad good "--imu \(one IMU\) and --upper/--fore \(arm\) cannot be combined" --upper "$tmp/good.csv"
bad no_such "no_such\.csv: cannot open: No such file"
run "$armsim" track -o "$tmp/x.csv"
check "no input exits 2" test "$rc" -eq 2
check "no input: says what to give" grep -q "give --imu FILE (one IMU) or --upper FILE --fore FILE (arm)" "$tmp/err"
run "$armsim" track --imu "$tmp/good.csv"
check "no -o exits 2" test "$rc" -eq 2
# an existing output is left untouched by a failed run
echo keep >"$tmp/kept.csv"
run "$armsim" track --imu "$tmp/text.csv" -o "$tmp/kept.csv"
check "failed run exits 2" test "$rc" -eq 2
check "failed run leaves the old output" test "$(cat "$tmp/kept.csv")" = keep

# an output that cannot be written: exit 3, one line
: >"$tmp/a_file"
run "$armsim" track --imu "$tmp/good.csv" -o "$tmp/a_file/out.csv"
check "unwritable output exits 3" test "$rc" -eq 3
check "unwritable output: one line" one_line
run "$armsim" track --imu "$excerpt_imu" --reference "$excerpt_ref" -o "$tmp/ok.csv" --score-json "$tmp/a_file/s.json"
check "unwritable score JSON exits 3" test "$rc" -eq 3

# --reference: the BROAD excerpt, the score printed and in <OUT stem>.score.json
run "$armsim" track --imu "$excerpt_imu" --reference "$excerpt_ref" -o "$tmp/broad01.csv"
check "--reference exits 0" test "$rc" -eq 0
check "score printed" grep -q "score against .*RMSE total [0-9.]*°, heading [0-9.]*°, inclination [0-9.]*°" "$tmp/out"
check "score JSON at the default path" test -s "$tmp/broad01.score.json"
check "score JSON has the RMSEs" grep -q '"inclination":' "$tmp/broad01.score.json"
check "score JSON counts the scored samples" grep -q '"scored_samples": [1-9]' "$tmp/broad01.score.json"
check "score JSON says online" grep -q '"offline": false' "$tmp/broad01.score.json"

# --offline: one row per input row, the forward pass's time column and flags, another estimate
# (except at the last row, where the forward estimate already has every sample), and recorded in
# the score JSON; the arm refuses it
for h in forward smoothed; do
  run "$armsim" track --imu "$excerpt_imu" --reference "$excerpt_ref" -o "$tmp/off_$h.csv" \
    --offline --offline-heading "$h"
  check "--offline --offline-heading $h exits 0 (got $rc: $err)" test "$rc" -eq 0
  check "--offline ($h) named in the summary" grep -q "filter quat (offline):" "$tmp/out"
  check "--offline ($h): same rows, times and flags" test \
    "$(cut -d, -f1,6 "$tmp/off_$h.csv" | md5sum)" = "$(cut -d, -f1,6 "$tmp/broad01.csv" | md5sum)"
  check "--offline ($h): another estimate" test "$(md5sum <"$tmp/off_$h.csv")" != "$(md5sum <"$tmp/broad01.csv")"
  check "--offline ($h): the last row is the forward one" test \
    "$(tail -1 "$tmp/off_$h.csv")" = "$(tail -1 "$tmp/broad01.csv")"
  check "--offline ($h): score JSON says so" grep -q "\"offline_heading\": \"$h\"" "$tmp/off_$h.score.json"
done
check "--offline-heading forward and smoothed differ" \
  test "$(md5sum <"$tmp/off_forward.csv")" != "$(md5sum <"$tmp/off_smoothed.csv")"
run "$armsim" track --upper "$tmp/sq/imu_upper.csv" --fore "$tmp/sq/imu_fore.csv" -o "$tmp/arm_off" --offline
check "arm --offline exits 2 (got $rc)" test "$rc" -eq 2
check "arm --offline: says it is for --imu (got: $err)" grep -q -- "--offline is for --imu" "$tmp/err"

# --calibration: a known accelerometer error a_m = K a + b (g) put on the clean recording and
# taken off again gives the clean result
cat >"$tmp/cal.json" <<'EOF'
{"K": [[1.03, 0.01, 0.0], [0.0, 0.97, -0.02], [0.0, 0.0, 1.01]], "b_g": [0.02, -0.03, 0.05]}
EOF
distort() {  # distort IN OUT: a_m = g·(K·a/g + b)
  awk -F, -v OFS=, 'NR == 1 { print; next } { g = 9.80665; x = $5 / g; y = $6 / g; z = $7 / g;
    $5 = sprintf("%.12g", g * (1.03*x + 0.01*y + 0.02)); $6 = sprintf("%.12g", g * (0.97*y - 0.02*z - 0.03));
    $7 = sprintf("%.12g", g * (1.01*z + 0.05)); print }' "$1" >"$2"
}
distort "$tmp/sq/imu_fore.csv" "$tmp/fore_raw.csv"
distort "$tmp/sq/imu_upper.csv" "$tmp/upper_raw.csv"
# max angle between the rows of two track outputs, degrees: from |q1 − q2| (w ≥ 0 in both),
# 4·asin(|q1 − q2|/2), which keeps the files' 1e-9 resolution (an acos of the dot would not)
max_angle() {
  awk -F, 'NR == FNR { w[FNR] = $2; x[FNR] = $3; y[FNR] = $4; z[FNR] = $5; next }
    FNR > 1 { d = sqrt(($2 - w[FNR])^2 + ($3 - x[FNR])^2 + ($4 - y[FNR])^2 + ($5 - z[FNR])^2) / 2; if (d > 1) d = 1;
      a = 4 * atan2(d, sqrt(1 - d*d)) * 57.29578; if (a > m) m = a } END { printf "%.6f\n", m }' "$1" "$2"
}
run "$armsim" track --imu "$tmp/fore_raw.csv" -o "$tmp/raw.csv"
raw_err=$(max_angle "$tmp/enu.csv" "$tmp/raw.csv")
run "$armsim" track --imu "$tmp/fore_raw.csv" --calibration "$tmp/cal.json" -o "$tmp/cal.csv"
check "--calibration exits 0" test "$rc" -eq 0
cal_err=$(max_angle "$tmp/enu.csv" "$tmp/cal.csv")
check "uncalibrated error is visible (got $raw_err°)" awk -v a="$raw_err" 'BEGIN { exit !(a > 0.5) }'
check "calibrated = clean within 1e-4° (got $cal_err°)" awk -v a="$cal_err" 'BEGIN { exit !(a < 1e-4) }'

# the arm: both IMUs of the run, wrist against the run's truth
run "$armsim" track --upper "$tmp/sq/imu_upper.csv" --fore "$tmp/sq/imu_fore.csv" -o "$tmp/arm"
check "arm exits 0" test "$rc" -eq 0
check "arm: nothing on stderr (got: $err)" test -z "$err"
check "arm wrote arm.csv" test -s "$tmp/arm/arm.csv"
check "arm.csv header" test "$(head -n1 "$tmp/arm/arm.csv")" = \
  "t_s,elbow_x_m,elbow_y_m,elbow_z_m,wrist_x_m,wrist_y_m,wrist_z_m,flexion_deg,carrying_deg,pronation_deg,q_world_upper_w,q_world_upper_x,q_world_upper_y,q_world_upper_z,q_world_fore_w,q_world_fore_x,q_world_fore_y,q_world_fore_z"
check "arm: one row per upper sample" test "$(($(wc -l <"$tmp/arm/arm.csv") - 1))" -eq "$(($(wc -l <"$tmp/sq/imu_upper.csv") - 1))"
check "summary says NED relative to the shoulder" grep -q "positions NED, m, relative to the shoulder" "$tmp/out"
# wrist_err ARM_CSV: max 3-D wrist error against the truth, cm
wrist_err() {
  awk -F, 'NR == FNR { if (FNR == 1) { for (i = 1; i <= NF; i++) c[$i] = i; next }
      x[FNR] = $c["true_wrist_x_m"]; y[FNR] = $c["true_wrist_y_m"]; z[FNR] = $c["true_wrist_z_m"]; next }
    FNR > 1 { e = sqrt(($5 - x[FNR])^2 + ($6 - y[FNR])^2 + ($7 - z[FNR])^2) * 100; if (e > m) m = e; n++ }
    END { if (n == 0) m = 99; printf "%.4f\n", m }' "$tmp/sq/timeseries.csv" "$1"
}
arm_err=$(wrist_err "$tmp/arm/arm.csv")
check "arm: wrist within 1 cm of the truth (max $arm_err cm)" awk -v a="$arm_err" 'BEGIN { exit !(a < 1.0) }'
check "arm: the default tracker is armsim" grep -q "tracker armsim:" "$tmp/out"
# the other named trackers: tilt_compensated close too, the paper's eq. 9 heading tens of cm off
run "$armsim" track --upper "$tmp/sq/imu_upper.csv" --fore "$tmp/sq/imu_fore.csv" -o "$tmp/arm_tc" \
  --variant tilt_compensated
tc_err=$(wrist_err "$tmp/arm_tc/arm.csv")
check "arm --variant tilt_compensated: within 1 cm (max $tc_err cm)" awk -v a="$tc_err" 'BEGIN { exit !(a < 1.0) }'
check "arm --variant tilt_compensated: not the armsim rows" test "$tc_err" != "$arm_err"
run "$armsim" track --upper "$tmp/sq/imu_upper.csv" --fore "$tmp/sq/imu_fore.csv" -o "$tmp/arm_paper" \
  --variant paper
paper_err=$(wrist_err "$tmp/arm_paper/arm.csv")
check "arm --variant paper: eq. 9's heading is far off (max $paper_err cm)" awk -v a="$paper_err" 'BEGIN { exit !(a > 10.0) }'
run "$armsim" track --upper "$tmp/upper_raw.csv" --fore "$tmp/fore_raw.csv" -o "$tmp/arm_cal" \
  --calibration-upper "$tmp/cal.json" --calibration-fore "$tmp/cal.json"
check "arm with calibrations exits 0" test "$rc" -eq 0
check "arm with calibrations = clean arm" test "$(wrist_err "$tmp/arm_cal/arm.csv")" = "$arm_err"
run "$armsim" track --upper "$tmp/sq/imu_upper.csv" --fore "$tmp/sq/imu_fore.csv" -o "$tmp/arm_long" \
  --upper-length 0.35
check "--upper-length changes the elbow" test "$(awk -F, 'NR == 2 { printf "%.3f", sqrt($2^2 + $3^2 + $4^2) }' "$tmp/arm_long/arm.csv")" = 0.350
# arm errors
arm_bad() {  # arm_bad NAME MESSAGE-REGEX ARGS...
  local name=$1 msg=$2
  shift 2
  run "$armsim" track "$@" -o "$tmp/never_arm_$name"
  check "arm $name exits 2 (got $rc)" test "$rc" -eq 2
  check "arm $name: one line" one_line
  check "arm $name: message '$msg' (got: $err)" grep -q -E -e "$msg" "$tmp/err"
  check "arm $name writes nothing" test ! -e "$tmp/never_arm_$name"
}
arm_bad no_fore "the arm needs both --upper FILE and --fore FILE" --upper "$tmp/sq/imu_upper.csv"
arm_bad frame "--frame is for --imu" --upper "$tmp/sq/imu_upper.csv" --fore "$tmp/sq/imu_fore.csv" --frame ned
arm_bad cal "--calibration is for --imu; give the arm's IMUs --calibration-upper" \
  --upper "$tmp/sq/imu_upper.csv" --fore "$tmp/sq/imu_fore.csv" --calibration "$tmp/cal.json"
arm_bad variant "--variant: .*magic" \
  --upper "$tmp/sq/imu_upper.csv" --fore "$tmp/sq/imu_fore.csv" --variant magic
bad good "--variant is for the arm" --variant paper
arm_bad length "--upper-length -1: must be in \(0, 2\] m" \
  --upper "$tmp/sq/imu_upper.csv" --fore "$tmp/sq/imu_fore.csv" --upper-length -1
arm_bad bad_fore "text\.csv:9: column 'gyr_y_radps': 'abc' is not a number" \
  --upper "$tmp/sq/imu_upper.csv" --fore "$tmp/text.csv"
run "$armsim" track --upper "$tmp/sq/imu_upper.csv" --fore "$tmp/sq/imu_fore.csv" -o "$tmp/a_file/arm"
check "arm: unwritable folder exits 3" test "$rc" -eq 3
finish
