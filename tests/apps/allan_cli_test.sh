#!/usr/bin/env bash
# `armsim allan` as a user meets it: --help, the two output files with their headers, a known
# white noise recovered from a static recording, the same result from BROAD's short header, and
# bad CSVs (missing column, NaN, time going back, …) exiting 2 with one line naming file:line.
# Usage: allan_cli_test.sh ARMSIM SOURCE_DIR
set -uo pipefail
armsim=$1
src=$(cd "$2" && pwd)  # unused beyond the check that it exists: the CSVs are made here
source "$(dirname "${BASH_SOURCE[0]}")/../cli_lib.sh"
one_line() { test "$(wc -l <"$tmp/err")" -eq 1; }
# near VALUE EXPECTED REL_TOL: |value/expected − 1| ≤ tol
near() { awk -v v="$1" -v e="$2" -v t="$3" 'BEGIN { r = v / e - 1; exit !(r <= t && -r <= t) }'; }
# json_num FILE AXIS KEY: the number after "KEY": inside the AXIS block of allan_fit.json
json_num() {
  awk -v axis="\"$2\": {" -v key="\"$3\":" '
    index($0, axis) { inside = 1 }
    inside && index($0, key) { sub(/.*: /, ""); sub(/,$/, ""); print; exit }' "$1"
}

# A static IMU, 100 Hz for 200 s: white noise only, from a fixed Park–Miller generator and
# Box–Muller (exact in awk's doubles, so every awk gives the same file).
# Gyro N = 1e-3 rad/s/√Hz (σ_d = N·√100 = 0.01 rad/s), accelerometer N = 2e-3 m/s²/√Hz on
# (0, 0, 9.81) m/s²; magnetometer constant.
make_csv() {  # make_csv HEADER > FILE
  awk -v header="$1" 'BEGIN {
    seed = 20240601; pi = 3.14159265358979
    print header
    for (i = 0; i < 20000; i++) {
      line = sprintf("%.2f", i / 100)
      for (k = 0; k < 6; k++) {
        seed = (16807 * seed) % 2147483647; u1 = seed / 2147483647
        seed = (16807 * seed) % 2147483647; u2 = seed / 2147483647
        g = sqrt(-2 * log(u1)) * cos(2 * pi * u2)
        v = (k < 3) ? 0.01 * g : 0.02 * g + (k == 5 ? 9.81 : 0)
        line = line "," sprintf("%.9g", v)
      }
      print line ",20,0,-40"
    }
  }'
}
long_header="t_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2,mag_x_uT,mag_y_uT,mag_z_uT"
make_csv "$long_header" >"$tmp/static.csv"
make_csv "t,gx,gy,gz,ax,ay,az,mx,my,mz" >"$tmp/short.csv"

# --help
run "$armsim" allan --help
check "help exits 0" test "$rc" -eq 0
check "help prints usage" grep -q -i "usage" "$tmp/out"
check "help names --rate" grep -q -- "--rate" "$tmp/out"

# a static recording: files, headers, the injected noise recovered
run "$armsim" allan "$tmp/static.csv" -o "$tmp/a"
check "allan exits 0" test "$rc" -eq 0
check "allan: nothing on stderr" test -z "$err"
check "wrote allan.csv" test -s "$tmp/a/allan.csv"
check "wrote allan_fit.json" test -s "$tmp/a/allan_fit.json"
check "wrote allan.png" test -s "$tmp/a/allan.png"
if command -v ffprobe >/dev/null 2>&1; then
  check "allan.png decodes as a 1400x620 PNG" test "$(ffprobe -v error -select_streams v:0 \
    -show_entries stream=codec_name,width,height -of csv=p=0 "$tmp/a/allan.png")" = "png,1400,620"
fi
check "no temporary files left" test -z "$(ls "$tmp/a" | grep tmp)"
check "allan.csv header" test "$(head -n1 "$tmp/a/allan.csv")" = \
  "tau_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2"
check "allan.csv has ≥ 30 tau rows" test "$(($(wc -l <"$tmp/a/allan.csv") - 1))" -ge 30
check "allan.csv rows have 7 fields" test "$(awk -F, 'NR > 1 && NF != 7' "$tmp/a/allan.csv" | wc -l)" -eq 0
check "first tau is 1/rate" test "$(awk -F, 'NR == 2 { print ($1 > 0.00999 && $1 < 0.01001) }' "$tmp/a/allan.csv")" = 1
check "summary table lists gyr_x" grep -q "^gyr_x " "$tmp/out"
check "summary table lists acc_z" grep -q "^acc_z " "$tmp/out"
check "summary names the results folder" grep -q "results in $tmp/a/" "$tmp/out"
json="$tmp/a/allan_fit.json"
n_gx=$(json_num "$json" gyr_x white_density_radps_per_rthz)
n_az=$(json_num "$json" acc_z white_density_mps2_per_rthz)
k_gx=$(json_num "$json" gyr_x random_walk_radps_per_rts)
check "gyr_x N = 1e-3 rad/s/rtHz within 5 % (got $n_gx)" near "${n_gx:-0}" 1e-3 0.05
check "acc_z N = 2e-3 m/s2/rtHz within 5 % (got $n_az)" near "${n_az:-0}" 2e-3 0.05
check "gyr_x K = 0 for white noise (got $k_gx)" test "${k_gx:-x}" = "0.0"
check "json has bias_instability_radps" grep -q '"bias_instability_radps":' "$json"
check "json has bias_instability_mps2" grep -q '"bias_instability_mps2":' "$json"
check "json has fit messages" grep -q '"message": "N from' "$json"
check "json: rate from the median step" grep -q '"rate_source": "median time step"' "$json"

# BROAD's short header gives the same curves; the default folder is <stem>_allan beside the CSV
run "$armsim" allan "$tmp/short.csv"
check "short header exits 0" test "$rc" -eq 0
check "default folder <stem>_allan" test -s "$tmp/short_allan/allan.csv"
check "short header: same allan.csv" cmp -s "$tmp/a/allan.csv" "$tmp/short_allan/allan.csv"

# --rate overrides the median step (and says that it differs)
run "$armsim" allan "$tmp/static.csv" -o "$tmp/r" --rate 50
check "--rate exits 0" test "$rc" -eq 0
check "--rate: first tau is 1/50 s" test "$(awk -F, 'NR == 2 { print ($1 > 0.01999 && $1 < 0.02001) }' "$tmp/r/allan.csv")" = 1
check "--rate mismatch noted" grep -q "differs from the CSV's median rate" "$tmp/out"
run "$armsim" allan "$tmp/static.csv" -o "$tmp/r2" --rate -5
check "--rate -5 exits 2" test "$rc" -eq 2
check "--rate -5: one line" one_line
run "$armsim" allan "$tmp/static.csv" -o "$tmp/r2" --rate abc
check "--rate abc exits 2" test "$rc" -eq 2

# bad CSVs: exit 2, one line "FILE:LINE: column 'x': what", no results folder
head -n 30 "$tmp/short.csv" >"$tmp/good_short.csv"
bad() {  # bad NAME EXPECTED-MESSAGE-REGEX  (reads $tmp/NAME.csv)
  run "$armsim" allan "$tmp/$1.csv" -o "$tmp/never_$1"
  check "$1 exits 2" test "$rc" -eq 2
  check "$1: one line on stderr" one_line
  check "$1: message '$2' (got: $err)" grep -q -E "$2" "$tmp/err"
  check "$1 writes nothing" test ! -e "$tmp/never_$1"
}
sed '1s/,gy,/,gyro_y,/' "$tmp/good_short.csv" >"$tmp/missing_col.csv"
bad missing_col "missing_col\.csv:1: column 'gy': missing"
awk -F, -v OFS=, 'NR == 5 { $2 = "nan" } 1' "$tmp/good_short.csv" >"$tmp/nan.csv"
bad nan "nan\.csv:5: column 'gx': 'nan' is not a finite number"
awk -F, -v OFS=, 'NR == 7 { $5 = "inf" } 1' "$tmp/good_short.csv" >"$tmp/inf.csv"
bad inf "inf\.csv:7: column 'ax': 'inf' is not a finite number"
awk -F, -v OFS=, 'NR == 9 { $7 = "1.2.3" } 1' "$tmp/good_short.csv" >"$tmp/text.csv"
bad text "text\.csv:9: column 'az': '1\.2\.3' is not a number"
awk -F, -v OFS=, 'NR == 6 { $1 = "0.01" } 1' "$tmp/good_short.csv" >"$tmp/time_back.csv"
bad time_back "time_back\.csv:6: column 't': time 0\.01 s does not increase \(line 5 has 0\.03 s\)"
awk -F, -v OFS=, 'NR == 4 { NF = 9 } 1' "$tmp/good_short.csv" >"$tmp/columns.csv"
bad columns "columns\.csv:4: expected 10 columns as in the header, found 9"
: >"$tmp/empty.csv"
bad empty "empty\.csv:1: empty file"
head -n 1 "$tmp/good_short.csv" >"$tmp/header_only.csv"
bad header_only "header_only\.csv:2: no data rows"
head -n 5 "$tmp/good_short.csv" >"$tmp/too_short.csv"
bad too_short "too_short\.csv: only 4 samples"
run "$armsim" allan "$tmp/no_such.csv"
check "missing file exits 2" test "$rc" -eq 2
check "missing file: one line naming it" grep -q "no_such\.csv: cannot open: No such file" "$tmp/err"
check "missing file: one line" one_line
run "$armsim" allan
check "no CSV argument exits 2" test "$rc" -eq 2

# an output that cannot be written: exit 3, one line
: >"$tmp/a_file"
run "$armsim" allan "$tmp/static.csv" -o "$tmp/a_file/sub"
check "unwritable folder exits 3" test "$rc" -eq 3
check "unwritable folder: one line" one_line

echo "allan_cli_test: $passes passed, $fails failed"
test "$fails" -eq 0
