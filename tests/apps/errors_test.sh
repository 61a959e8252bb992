#!/usr/bin/env bash
# The bad-input catalogue (docs/errors.md) as a test: every case below makes a bad input, runs the
# command a user would, and checks the exit status and that stderr is one line naming the file
# (or, for the recoverable cases, that the run succeeds and says what it flagged). The table in
# docs/errors.md between the "catalogue" markers is this script's --markdown output: the test
# fails when the two differ, so the documented messages are the ones users see.
# Usage: errors_test.sh ARMSIM SOURCE_DIR [--markdown]
set -uo pipefail
armsim=$1
src=$2
mode=${3:-check}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir" || exit 1
fails=0
rows=()

# case_ CLASS BADNESS EXIT NAMES -- COMMAND...: NAMES is a text stderr's line must contain
# ("" for none); EXIT 0 means a recoverable input: the command succeeds and its stderr says so.
case_() {
  local class=$1 badness=$2 want=$3 names=$4
  shift 5
  local got msg lines
  "$@" >/dev/null 2>"$dir/stderr" </dev/null
  got=$?
  msg=$(grep -v '^$' "$dir/stderr" | tail -n 1)
  lines=$(grep -vc '^$' "$dir/stderr")
  local problem=""
  [ "$got" = "$want" ] || problem="exit $got, expected $want"
  if [ "$want" != 0 ]; then
    [ "$lines" = 1 ] || problem="$problem; stderr has $lines lines"
  fi
  [ -z "$names" ] || [[ "$msg" == *"$names"* ]] || problem="$problem; message does not name $names"
  grep -qE 'terminate called|Segmentation|Aborted|core dumped|std::' "$dir/stderr" &&
    problem="$problem; crash or C++ internals in stderr"
  if [ -n "$problem" ]; then
    echo "FAIL [$class / $badness]: $problem" >&2
    sed 's/^/    /' "$dir/stderr" >&2
    fails=$((fails + 1))
  fi
  # the row as docs/errors.md shows it: temp paths as bare names, the command as typed
  local cmd="${*#"$armsim"}" shown=${msg//$dir\//}
  shown=${shown//$src\//}
  cmd=${cmd//$dir\//}
  cmd="armsim${cmd//$src\//}"
  shown=${shown//|/\\|}
  rows+=("| $class | $badness | \`${cmd//|/\\|}\` | $got | \`\` $shown \`\` |")
}

# ---- inputs
sq=$src/scenarios/paper_square.yaml
printf 'name: x\nmotion: [unclosed\n' >syntax.yaml
printf 'name: x\nmotion: {kind: elbow_cycles}\nspeed: 3\n' >unknown_key.yaml
printf 'name: x\nmotion: {kind: elbow_cycles, count: many}\n' >wrong_type.yaml
printf 'name: x\nmotion: {kind: elbow_cycles, period_s: .nan}\n' >nan.yaml
printf 'name: x\nmotion: {kind: elbow_cycles, count: 0}\n' >out_of_range.yaml
printf 'name: x\nmotion: {kind: elbow_cycles, period_s: 1e300}\n' >huge.yaml
: >empty.yaml
head -c 300 "$sq" >truncated.yaml
# joint-angle files (motion.kind: joint_angles), each played by a scenario of its own name
for f in ja_no_column ja_nan ja_backwards ja_beyond ja_unknown_format; do
  printf 'name: x\nmotion: {kind: joint_angles, file: %s.csv}\n' "$f" >"$f.yaml"
done
printf 't_s,elbow_flexion\n0,10\n0.01\n' >ja_no_column.csv
printf 't_s,elbow_flexion\n0,10\n0.01,nan\n' >ja_nan.csv
printf 't_s,elbow_flexion\n0,10\n0.02,11\n0.01,12\n' >ja_backwards.csv
printf 't_s,elbow_flexion\n0,10\n1,170\n2,10\n' >ja_beyond.csv
cp ja_nan.csv ja_unknown_format.csv
printf 'name: x\nmotion: {kind: sequence, parts: [{kind: sequence, parts: []}]}\n' >seq_nested.yaml
printf 'name: x\nmotion: {kind: elbow_cycles}\nmagnetic: {dipoles: [{position_m: [0.4, 0, -0.3]}]}\n' >dipole_no_moment.yaml
printf 'name: x\nmotion: {kind: sequence, parts: [{kind: elbow_cycles}, {kind: dance}]}\n' >seq_unknown.yaml
printf 'name: x\nmotion: {kind: joint_angles, file: ja_unknown_format.csv, format: c3d}\n' >ja_unknown_format.yaml

printf 'base: %s\naxes:\n  - {key: imu.fore.gyro.no_such_key, values: [1]}\n' "$sq" >sweep_key.yaml
printf 'base: %s\naxes:\n  - {key: imu.fore.gyro.noise_density, values: []}\n' "$sq" >sweep_empty.yaml
printf 'base: %s\nrepeats: 0\naxes:\n  - {key: imu.fore.gyro.noise_density, values: [0.001]}\n' \
  "$sq" >sweep_zero.yaml

hdr='t,gx,gy,gz,ax,ay,az,mx,my,mz'
row() { printf '%s,0.01,0.02,0.03,0.1,0.2,9.8,20,0,40\n' "$1"; }
rows_ok() { local i; for ((i = 0; i < $1; i++)); do row "$(awk -v i=$i 'BEGIN{printf "%.2f", i/100}')"; done; }
: >imu_empty.csv
echo "$hdr" >imu_header_only.csv
{ echo 't,gx,gy,gz,ax,ay,az'; rows_ok 3 | cut -d, -f1-7; } >imu_no_mag.csv
{ echo "$hdr"; rows_ok 3; echo '0.03,0.01,nan,0.03,0.1,0.2,9.8,20,0,40'; row 0.04; row 0.05; } >imu_nan.csv
{ echo "$hdr"; row 0.00; row 0.02; row 0.01; } >imu_backwards.csv
{ echo "$hdr"; row 0.00; row 0.01; row 0.01; } >imu_duplicate.csv
{ echo "$hdr"; rows_ok 50; rows_ok 50 | awk -F, -v OFS=, '{$1=sprintf("%.2f",$1+5); print}'; } >imu_gap.csv
# a 2 rad/s turn written in deg/s
{ echo "$hdr"; rows_ok 200 | awk -F, -v OFS=, '{$4=114.6; print}'; } >imu_degps.csv
{ echo "$hdr"; rows_ok 200 | awk -F, -v OFS=, '{$5=0.01; $6=0.02; $7=1.0; print}'; } >imu_g.csv
# a slow 20 deg/s turn about x written in deg/s (far below the fast check's 35 "rad/s")
{ echo "$hdr"; awk 'BEGIN { for (i = 0; i < 1000; i++) { t = i / 100; a = 20 * t * 3.14159265358979 / 180
  printf "%.2f,20,0,0,0,%.6f,%.6f,20,%.6f,%.6f\n", t, -9.80665 * sin(a), -9.80665 * cos(a), 45 * sin(a), 45 * cos(a) } }'; } >imu_degps_slow.csv
{ echo "$hdr"; rows_ok 3; printf '0.03,0.01,0.0'; } >imu_truncated.csv
{ echo "$hdr"; rows_ok 3; echo '0.03,abc,0,0,0,0,9.8,20,0,40'; } >imu_text.csv
{ echo "$hdr"; rows_ok 3; echo '0.03,1e999,0,0,0,0,9.8,20,0,40'; } >imu_huge.csv

# rows 20-29 pinned at +2000 deg/s; rows 40-49 one stale reading repeated; rows 60-69 all zero
noisy() { awk -v n="$1" 'BEGIN { srand(7); for (i = 0; i < n; i++)
  printf "%.2f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f\n", i / 100, rand() / 100, rand() / 100,
    rand() / 100, rand() / 10, rand() / 10, 9.8 + rand() / 10, 20 + rand(), rand(), 40 + rand() }'; }
{ echo "$hdr"; noisy 100 | awk -F, -v OFS=, 'NR > 20 && NR <= 30 { $2 = 34.9 } { print }'; } >imu_saturated.csv
{ echo "$hdr"; noisy 100 | awk -F, -v OFS=, 'NR == 40 { split($0, f, ","); s = $0 }
  NR > 40 && NR <= 50 { t = $1; $0 = s; $1 = t } { print }'; } >imu_frozen.csv
{ echo "$hdr"; noisy 100 | awk -F, -v OFS=, 'NR > 60 && NR <= 70 { for (i = 2; i <= 10; i++) $i = 0 } { print }'; } >imu_zero.csv

printf '{"K": [[1,0,0],[0,1,0]' >cal_syntax.json
printf '{"hello": 1}\n' >cal_fields.json

mkdir -p run_empty
"$armsim" run "$src/scenarios/paper_elbow_flexion.yaml" -o run_ok -q >/dev/null 2>&1
mkdir -p run_no_ts && cp run_ok/metrics.json run_no_ts/ 2>/dev/null
mkdir -p run_cut && cp run_ok/metrics.json run_cut/ 2>/dev/null &&
  head -c 20000 run_ok/timeseries.csv >run_cut/timeseries.csv

# ---- the catalogue
C=scenario
case_ $C "malformed syntax" 2 syntax.yaml -- "$armsim" validate syntax.yaml
case_ $C "unknown key" 2 unknown_key.yaml -- "$armsim" validate unknown_key.yaml
case_ $C "wrong type" 2 wrong_type.yaml -- "$armsim" validate wrong_type.yaml
case_ $C "NaN" 2 nan.yaml -- "$armsim" validate nan.yaml
case_ $C "out of range" 2 out_of_range.yaml -- "$armsim" validate out_of_range.yaml
case_ $C "huge value" 2 huge.yaml -- "$armsim" validate huge.yaml
case_ $C "empty file" 2 empty.yaml -- "$armsim" validate empty.yaml
case_ $C "truncated file" 2 truncated.yaml -- "$armsim" validate truncated.yaml
case_ $C "unreachable motion" 2 paper_square.yaml -- "$armsim" validate "$sq" --set "motion.center_m=[0.50,-0.05,-0.25]"
case_ $C "missing file" 2 nowhere.yaml -- "$armsim" run nowhere.yaml -o out_nowhere -q
C="joint-angle file"
case_ "$C" "short row" 2 "ja_no_column.csv:3" -- "$armsim" validate ja_no_column.yaml
case_ "$C" "NaN" 2 "ja_nan.csv:3: column 'elbow_flexion'" -- "$armsim" validate ja_nan.yaml
case_ "$C" "time going backwards" 2 "ja_backwards.csv:4: column 't_s'" -- "$armsim" validate ja_backwards.yaml
case_ "$C" "beyond the joint's range" 2 "ja_beyond.csv:3: column 'elbow_flexion'" -- "$armsim" validate ja_beyond.yaml
case_ "$C" "unknown format" 2 "ja_unknown_format.yaml" -- "$armsim" validate ja_unknown_format.yaml
C="motion sequence"
case_ "$C" "a sequence as a part" 2 "seq_nested.yaml" -- "$armsim" validate seq_nested.yaml
case_ "$C" "unknown kind of a part" 2 "seq_unknown.yaml" -- "$armsim" validate seq_unknown.yaml
case_ scenario "a dipole without its moment" 2 "dipole_no_moment.yaml" -- "$armsim" validate dipole_no_moment.yaml
C=sweep
case_ $C "unknown key path" 2 sweep_key.yaml -- "$armsim" sweep sweep_key.yaml -o out_sweep1 -q
case_ $C "empty axis" 2 sweep_empty.yaml -- "$armsim" sweep sweep_empty.yaml -o out_sweep2 -q
case_ $C "zero repeats" 2 sweep_zero.yaml -- "$armsim" sweep sweep_zero.yaml -o out_sweep3 -q
C="IMU CSV"
case_ "$C" "empty file" 2 imu_empty.csv -- "$armsim" track --imu imu_empty.csv -o o.csv -q
case_ "$C" "header only" 2 imu_header_only.csv -- "$armsim" track --imu imu_header_only.csv -o o.csv -q
case_ "$C" "missing columns" 2 imu_no_mag.csv -- "$armsim" track --imu imu_no_mag.csv -o o.csv -q
case_ "$C" "not a number" 2 imu_text.csv -- "$armsim" track --imu imu_text.csv -o o.csv -q
case_ "$C" "huge value (overflows)" 2 imu_huge.csv -- "$armsim" track --imu imu_huge.csv -o o.csv -q
case_ "$C" "truncated last row" 2 imu_truncated.csv -- "$armsim" track --imu imu_truncated.csv -o o.csv -q
case_ "$C" "time going backwards" 2 imu_backwards.csv -- "$armsim" track --imu imu_backwards.csv -o o.csv -q
case_ "$C" "duplicated time" 2 imu_duplicate.csv -- "$armsim" track --imu imu_duplicate.csv -o o.csv -q
case_ "$C" "wrong units (deg/s)" 2 imu_degps.csv -- "$armsim" track --imu imu_degps.csv -o o.csv -q
case_ "$C" "wrong units (deg/s), slow motion" 2 imu_degps_slow.csv -- "$armsim" track --imu imu_degps_slow.csv -o o.csv -q
case_ "$C" "wrong units (g)" 2 imu_g.csv -- "$armsim" track --imu imu_g.csv -o o.csv -q
case_ "$C" "wrong units (g), calibrate" 2 imu_g.csv -- "$armsim" calibrate imu_g.csv -o cal_g.json
case_ "$C" "wrong units (deg/s), calibrate" 2 imu_degps.csv -- "$armsim" calibrate imu_degps.csv -o cal_d.json
case_ "$C" "wrong units (g), allan" 2 imu_g.csv -- "$armsim" allan imu_g.csv -o allan_g
case_ "$C" "NaN in a row (recoverable)" 0 "" -- "$armsim" track --imu imu_nan.csv -o o_nan.csv
case_ "$C" "gap (recoverable)" 0 "" -- "$armsim" track --imu imu_gap.csv -o o_gap.csv
case_ "$C" "saturated gyro (flagged)" 0 "" -- "$armsim" track --imu imu_saturated.csv -o o_sat.csv
case_ "$C" "frozen samples (flagged)" 0 "" -- "$armsim" track --imu imu_frozen.csv -o o_frozen.csv
case_ "$C" "all-zero samples (flagged)" 0 "" -- "$armsim" track --imu imu_zero.csv -o o_zero.csv
# the flagged rows carry their bit in OUT.csv's flags column, and only those rows
flagged() {  # flagged FILE BIT: the data rows (2-based file lines) whose flags have BIT
  awk -F, -v b="$2" 'NR > 1 && int($6 / b) % 2 == 1 { printf "%d ", NR }' "$1"
}
for spec in "o_sat.csv 256 22-31" "o_frozen.csv 512 44-51" "o_zero.csv 1024 62-71"; do
  set -- $spec
  want=$(seq -s ' ' "${3%-*}" "${3#*-}")
  got=$(flagged "$1" "$2")
  [ "$got" = "$want " ] || { echo "FAIL: $1: rows with flag $2 are '$got', expected '$want'" >&2
    fails=$((fails + 1)); }
done

C="calibration JSON"
case_ "$C" "malformed syntax" 2 cal_syntax.json -- "$armsim" track --imu "$src/tests/data/broad/01_undisturbed_slow_rotation_A_30-46s_imu.csv" --calibration cal_syntax.json -o o.csv -q
case_ "$C" "missing fields" 2 cal_fields.json -- "$armsim" track --imu "$src/tests/data/broad/01_undisturbed_slow_rotation_A_30-46s_imu.csv" --calibration cal_fields.json -o o.csv -q
C="run folder"
case_ "$C" "empty folder" 2 run_empty -- "$armsim" render run_empty -o v.mp4
case_ "$C" "no timeseries.csv" 2 run_no_ts -- "$armsim" render run_no_ts -o v.mp4
case_ "$C" "truncated timeseries.csv" 2 run_cut -- "$armsim" plot run_cut
case_ "$C" "rerun of a folder that is not a run" 2 run_empty -- "$armsim" rerun run_empty
case_ "$C" "export of a folder that is not a run" 2 run_empty -- "$armsim" export run_empty --format opensim
case_ "$C" "export of a truncated timeseries.csv" 2 run_cut -- "$armsim" export run_cut --format opensim
C="external tracker"
case_ "$C" "program not found" 2 "no-such-tracker" -- "$armsim" run "$sq" -o out_ext -q --set "tracker={external: {command: [no-such-tracker]}}"
case_ "$C" "malformed output" 2 "stdout line 2" -- "$armsim" run "$sq" -o out_ext -q --set "tracker={external: {command: [$src/tests/apps/external/misbehave.sh, garbage], name: mine}}"
case_ "$C" "stalls" 2 "timeout_s" -- "$armsim" run "$sq" -o out_ext -q --set "tracker={external: {command: [$src/tests/apps/external/misbehave.sh, no-read], timeout_s: 1, name: mine}}"
C="estimate CSV"
printf 't,qw,qx,qy,qz\n0,1,0,0,0\n' >est_header.csv
printf '%s\n0.013,1,0,0,0,1,0,0,0\n' "t_s,q_world_upper_w,q_world_upper_x,q_world_upper_y,q_world_upper_z,q_world_fore_w,q_world_fore_x,q_world_fore_y,q_world_fore_z" >est_time.csv
case_ "$C" "wrong header" 2 est_header.csv -- "$armsim" score run_ok est_header.csv -o score_out
case_ "$C" "a time with no truth" 2 est_time.csv -- "$armsim" score run_ok est_time.csv -o score_out
C="command line"
case_ "$C" "unknown option" 2 "--frobnicate" -- "$armsim" run "$sq" --frobnicate
case_ "$C" "bad option value" 2 "--jobs" -- "$armsim" regress "$sq" --jobs zero
case_ "$C" "unknown subcommand" 2 "'fly'" -- "$armsim" fly
case_ "$C" "bad --set" 2 "--set" -- "$armsim" validate "$sq" --set imu.fore.gyro.no_such=1
C="output place"
sed "s|^model: .*|model: $src/models/arm.xml|" "$sq" >twin.yaml  # another of the same name
case_ "$C" "two scenarios of one name, regress -o" 2 twin.yaml -- "$armsim" regress "$sq" twin.yaml -o out_twins
cp imu_nan.csv in_out.csv
case_ "$C" "track -o is the input" 2 in_out.csv -- "$armsim" track --imu in_out.csv -o in_out.csv -q
mkfifo stream.fifo
case_ "$C" "allan on a stream without -o" 2 stream.fifo -- "$armsim" allan stream.fifo
case_ "$C" "calibrate on a stream without -o" 2 stream.fifo -- "$armsim" calibrate stream.fifo
case_ "$C" "a control character in a Slurm header value" 2 "--partition" -- "$armsim" sweep slurm "$src/scenarios/sweeps/smoke.yaml" -o out_slurm --partition "$(printf 'gpu\tx')"

if [ "$mode" = --markdown ]; then
  printf '%s\n' "| input | badness | command | exit | message (stderr) |" "|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
  exit $fails
fi
# the documented table must be this one
doc=$src/docs/errors.md
printf '%s\n' "| input | badness | command | exit | message (stderr) |" "|---|---|---|---|---|" \
  "${rows[@]}" >"$dir/table.md"
awk '/<!-- catalogue: begin -->/{p=1; next} /<!-- catalogue: end -->/{p=0} p' "$doc" >"$dir/doc.md"
if ! diff -u "$dir/doc.md" "$dir/table.md" >"$dir/diff"; then
  echo "FAIL: docs/errors.md's catalogue differs from what the commands print (regenerate with" >&2
  echo "  bash tests/apps/errors_test.sh build/bin/armsim . --markdown):" >&2
  cat "$dir/diff" >&2
  fails=$((fails + 1))
fi
echo "errors_test: ${#rows[@]} cases, $fails failed"
[ $fails -eq 0 ]
