#!/usr/bin/env bash
# Outputs stay where the user put them (docs/errors.md): a scenario's name is a label, never a
# path out of out/ or regress's -o; two scenarios of one name cannot share a run folder; an
# output never replaces an input (track); a stream input (/dev/stdin, a FIFO) gets no output
# folder "beside" it (allan, calibrate need -o); a run that fails or is interrupted leaves the
# folder's earlier run whole, and a folder being written refuses a second writer. Usage: outputs_in_place_test.sh ARMSIM SOURCE_DIR
set -uo pipefail
armsim=$1
src=$(cd "$2" && pwd)
source "$(dirname "${BASH_SOURCE[0]}")/../cli_lib.sh"

# a one-lap square, named so that its default folder would leave out/ (and delete a
# metrics.json there)
mkdir -p "$tmp/work/a/b" "$tmp/victim"
echo '{"keep": true}' >"$tmp/victim/metrics.json"
cat >"$tmp/work/a/b/escape.yaml" <<YAML
name: ../../../victim
model: $src/models/arm.xml
motion: {kind: elbow_cycles, count: 1, period_s: 1.0}
YAML
(cd "$tmp/work" && "$armsim" run a/b/escape.yaml -q >"$tmp/out" 2>"$tmp/err")
rc=$?
check "run with a hostile name exits 0" test "$rc" -eq 0
check "the victim's metrics.json is untouched" grep -q '"keep": true' "$tmp/victim/metrics.json"
check "the run went into out/ under a safe name" test -f "$tmp/work/out/_._.._.._victim/metrics.json"
check "nothing beside out/" test "$(ls "$tmp/work")" = "$(printf 'a\nout')"

# regress -o: the same hostile name stays inside DIR; two scenarios of one name are refused
run "$armsim" regress "$tmp/work/a/b/escape.yaml" -o "$tmp/reg"
check "regress -o keeps the run inside DIR" test -f "$tmp/reg/_._.._.._victim/metrics.json"
cp "$tmp/work/a/b/escape.yaml" "$tmp/work/a/twin.yaml"
run "$armsim" regress "$tmp/work/a/b/escape.yaml" "$tmp/work/a/twin.yaml" -o "$tmp/reg2"
check "regress -o with two scenarios of one name exits 2" test "$rc" -eq 2
check "... naming both files" grep -q "escape.yaml and .*twin.yaml are both named" "$tmp/err"
check "... before running any" test ! -e "$tmp/reg2"

# track: -o (or the score file) that is an input is refused and the input kept
"$armsim" run "$src/scenarios/paper_square.yaml" -o "$tmp/rec" -q >/dev/null 2>&1
cp "$tmp/rec/imu_upper.csv" "$tmp/in.csv"
cp "$tmp/in.csv" "$tmp/in.orig"
run "$armsim" track --imu "$tmp/in.csv" -o "$tmp/in.csv" -q
check "track -o INPUT exits 2" test "$rc" -eq 2
check "... says so" grep -q "is the --imu input" "$tmp/err"
check "... and the input is unchanged" cmp -s "$tmp/in.csv" "$tmp/in.orig"
ln -s "$tmp/in.csv" "$tmp/link.csv"
run "$armsim" track --imu "$tmp/in.csv" -o "$tmp/link.csv" -q
check "track -o LINK-TO-INPUT exits 2" test "$rc" -eq 2
check "... and the input is unchanged" cmp -s "$tmp/in.csv" "$tmp/in.orig"
mkdir -p "$tmp/armout"
cp "$tmp/rec/imu_fore.csv" "$tmp/armout/arm.csv"
run "$armsim" track --upper "$tmp/rec/imu_upper.csv" --fore "$tmp/armout/arm.csv" -o "$tmp/armout" -q
check "track arm whose arm.csv is an input exits 2" test "$rc" -eq 2
check "... and the input is unchanged" cmp -s "$tmp/armout/arm.csv" "$tmp/rec/imu_fore.csv"

# allan / calibrate on a stream: -o is required (nothing is created beside /dev/stdin or a FIFO)
mkfifo "$tmp/fifo"
run timeout 10 "$armsim" allan "$tmp/fifo"
check "allan FIFO without -o exits 2 at once" test "$rc" -eq 2
check "... naming -o" grep -q "give -o DIR" "$tmp/err"
check "... and creates nothing" test ! -e "$tmp/fifo_allan"
run timeout 10 "$armsim" calibrate "$tmp/fifo"
check "calibrate FIFO without -o exits 2 at once" test "$rc" -eq 2
check "... and creates nothing" test ! -e "$tmp/fifo_cal.json"
run bash -c "\"$armsim\" allan /dev/stdin < \"$tmp/in.csv\""
check "allan /dev/stdin without -o exits 2" test "$rc" -eq 2
check "... and creates no /dev/stdin_allan" test ! -e /dev/stdin_allan
run bash -c "\"$armsim\" allan /dev/stdin -o \"$tmp/al\" < \"$tmp/in.csv\""
check "allan /dev/stdin -o DIR works" test -f "$tmp/al/allan_fit.json"

# sweep slurm: hostile values never run as commands; the scripts run with a stub sbatch
mkdir -p "$tmp/bin"
printf '#!/bin/bash\necho 42\n' >"$tmp/bin/sbatch"
chmod +x "$tmp/bin/sbatch"
run "$armsim" sweep slurm "$src/scenarios/sweeps/smoke.yaml" -o "$tmp/sl\$(touch $tmp/pwned1)" -q
check "slurm -o with \$(...) exits 0" test "$rc" -eq 0
run env PATH="$tmp/bin:$PATH" bash "$tmp/sl\$(touch $tmp/pwned1)/slurm/submit.sh"
check "submit.sh runs with a stub sbatch" test "$rc" -eq 0
check "... and runs no \$(...) of the folder name" test ! -e "$tmp/pwned1"
run "$armsim" sweep slurm "$src/scenarios/sweeps/smoke.yaml" -o "$tmp/sl2" --partition "$(printf 'gpu\ntouch %s' "$tmp/pwned2")"
check "slurm --partition with a newline exits 2" test "$rc" -eq 2
check "... writes no script" test ! -e "$tmp/sl2/slurm/shards.sbatch"

# SIGTERM (SIGINT likewise, where it is not ignored) during a run into the folder of an earlier
# complete run: the new run's temporaries are removed and the earlier run is left whole
"$armsim" run "$src/scenarios/paper_square.yaml" -o "$tmp/killed" -q >/dev/null 2>&1
mkdir -p "$tmp/before"
cp "$tmp/killed"/* "$tmp/before/"
"$armsim" run "$src/scenarios/paper_square.yaml" --set motion.laps=400 -o "$tmp/killed" -q \
  >/dev/null 2>&1 &
pid=$!
for _ in $(seq 600); do  # until the run has its streams open (slow under sanitizers)
  ls "$tmp/killed"/*.tmp.* >/dev/null 2>&1 && break
  sleep 0.05
done
check "the run streams into temporaries" bash -c "ls '$tmp/killed'/*.tmp.* >/dev/null 2>&1"
kill -TERM "$pid"
wait "$pid"
check "SIGTERM ends the run" test "$?" -ne 0
check "... and leaves no temporary" bash -c "! ls '$tmp/killed'/*.tmp.* >/dev/null 2>&1"
check "... and the earlier run whole, file for file" diff -r "$tmp/before" "$tmp/killed"

# two runs into one folder at once: the second is refused (exit 2), the first's folder untouched
flock "$tmp/killed" bash -c 'for _ in $(seq 600); do [ -e "$0" ] && exit; sleep 0.05; done' \
  "$tmp/release" &
holder=$!
for _ in $(seq 100); do  # until flock(1) holds the folder's lock
  flock -n "$tmp/killed" true 2>/dev/null || break
  sleep 0.05
done
run "$armsim" run "$src/scenarios/paper_square.yaml" -o "$tmp/killed" -q
check "a run into a folder another process writes exits 2" test "$rc" -eq 2
check "... saying so" grep -q "another armsim process is writing this folder" "$tmp/err"
check "... and leaves the folder as it was" diff -r "$tmp/before" "$tmp/killed"
run "$armsim" sweep "$src/scenarios/sweeps/smoke.yaml" -o "$tmp/killed" -q
check "a sweep into it exits 2 too" test "$rc" -eq 2
touch "$tmp/release"
wait "$holder"

finish
