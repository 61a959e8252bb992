#!/usr/bin/env bash
# armsim sweep end to end (docs/sweeps.md): -j1 and -j2 give identical rows; a sweep killed with
# SIGKILL midway (and one whose journal ends in a half-written line) resumes to the very same
# results.csv; shards 1/3..3/3 merged equal the unsharded sweep; the generated Slurm scripts pass
# bash -n and, run locally in sequence, give the same result; failed runs are recorded and counted
# in the exit status; bad sweep files exit 2 before any run starts.
# Usage: sweep_cli_test.sh ARMSIM_BINARY SOURCE_DIR
set -u
armsim=$1
src=$2
source "$src/tests/cli_lib.sh"
smoke="$src/scenarios/sweeps/smoke.yaml"
same() { cmp -s "$1/results.csv" "$2/results.csv" && cmp -s "$1/summary.csv" "$2/summary.csv"; }

# --help on every command
for c in "sweep" "sweep merge" "sweep slurm"; do
  run "$armsim" $c --help
  check "$c --help" test "$rc" -eq 0
done

# the reference: -j1; then -j2 on the same file
run "$armsim" sweep "$smoke" -o "$tmp/j1" -j1 -q
check "-j1 exit 0" test "$rc" -eq 0
check "-j1 writes results, summary, plan, journal, plots" \
  test -s "$tmp/j1/results.csv" -a -s "$tmp/j1/summary.csv" -a -s "$tmp/j1/sweep.json" \
  -a -s "$tmp/j1/journal.jsonl" -a -s "$tmp/j1/plots/position.wrist.rmse_3d_cm-vs-gyro_noise_radps_rthz.png"
check "results.csv: header + 8 runs × 2 variants" test "$(wc -l <"$tmp/j1/results.csv")" -eq 17
check "summary.csv: header + 4 points × 2 variants" test "$(wc -l <"$tmp/j1/summary.csv")" -eq 9
check "results.csv columns" grep -q '^run,point,repeat,seed,gyro_noise_radps_rthz,accel_noise_mps2_rthz,variant,status,message,' "$tmp/j1/results.csv"
check "summary.csv has mean/std/median/p95" grep -q 'position.wrist.rmse_3d_cm.mean,position.wrist.rmse_3d_cm.std,position.wrist.rmse_3d_cm.median,position.wrist.rmse_3d_cm.p95' "$tmp/j1/summary.csv"
run "$armsim" sweep "$smoke" -o "$tmp/j2" -j2 -q
check "-j2 exit 0" test "$rc" -eq 0
check "-j1 and -j2 give identical results.csv and summary.csv" same "$tmp/j1" "$tmp/j2"
# a run's seed comes from the sweep seed and its index: `armsim run` reproduces a row
seed3=$(awk -F, 'NR==2+2*3 {print $4}' "$tmp/j1/results.csv")
run "$armsim" run "$src/scenarios/paper_square.yaml" -q -o "$tmp/one" --seed "$seed3" --set motion.laps=1 \
  --set 'imu.upper.gyro={noise_density: 1e-04}' --set 'imu.fore.gyro={noise_density: 1e-04}' \
  --set 'imu.upper.accel={noise_density: 0.004}' --set 'imu.fore.accel={noise_density: 0.004}' \
  --set tracker.variant=tilt_compensated
want=$(grep -o '"rmse_3d_cm": [0-9.e-]*' "$tmp/one/metrics.json" | tail -1 | awk '{print $2}')
row=$(awk -F, 'NR==2+2*3' "$tmp/j1/results.csv")
check "run 3 reproduces with armsim run --seed (wrist $want)" bash -c "[[ '$row' == *',$want,'* ]]"

# refuse to overwrite, refuse another sweep's folder
run "$armsim" sweep "$smoke" -o "$tmp/j1" -q
check "a used folder without --resume: exit 2" test "$rc" -eq 2
check "  …says --resume" grep -q -- '--resume' "$tmp/err"
cat >"$tmp/other.yaml" <<EOF
base: $src/scenarios/paper_square.yaml
set: {motion.laps: 1}
axes: [{key: motion.side_m, values: [0.2]}]
EOF
run "$armsim" sweep "$tmp/other.yaml" -o "$tmp/j1" --resume -q
check "another sweep's folder with --resume: exit 2" test "$rc" -eq 2
check "  …names it" grep -q 'another sweep' "$tmp/err"
run "$armsim" sweep "$smoke" -o "$tmp/j1" --resume -q
check "resume of a finished sweep: nothing to run, exit 0, same results" bash -c "test $rc -eq 0 && cmp -s '$tmp/j1/results.csv' '$tmp/j2/results.csv'"

# SIGKILL midway, then --resume: identical results.csv. A longer sweep (40 runs) so that the
# kill lands while runs are under way.
sed -e 's/^repeats: 2/repeats: 10/' "$smoke" >"$tmp/long.yaml"
sed -i -e "s|base: ../paper_square.yaml|base: $src/scenarios/paper_square.yaml|" "$tmp/long.yaml"
run "$armsim" sweep "$tmp/long.yaml" -o "$tmp/long_ref" -j2 -q --no-plots
check "40-run reference" test "$rc" -eq 0
"$armsim" sweep "$tmp/long.yaml" -o "$tmp/killed" -j1 -q --no-plots >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 500); do
  n=$(cat "$tmp/killed/journal.jsonl" 2>/dev/null | wc -l)
  [ "$n" -ge 3 ] && break
  sleep 0.01
done
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
n=$(wc -l <"$tmp/killed/journal.jsonl")
check "killed midway ($n of 40 runs journalled)" test "$n" -ge 3 -a "$n" -lt 40
check "a killed sweep leaves no results.csv" test ! -e "$tmp/killed/results.csv"
run "$armsim" sweep "$tmp/long.yaml" -o "$tmp/killed" -j2 -q --no-plots --resume
check "resume exit 0" test "$rc" -eq 0
check "killed + resumed = uninterrupted (results.csv, summary.csv)" same "$tmp/killed" "$tmp/long_ref"
check "journal holds each run once" test "$(wc -l <"$tmp/killed/journal.jsonl")" -eq 40
# a kill in the middle of writing a line: the half line is dropped and that run runs again
head -n 5 "$tmp/long_ref/journal.jsonl" >"$tmp/cut.jsonl"
sed -n 6p "$tmp/long_ref/journal.jsonl" | head -c 100 >>"$tmp/cut.jsonl"
mkdir -p "$tmp/cut" && cp "$tmp/long_ref/sweep.json" "$tmp/cut/" && cp "$tmp/cut.jsonl" "$tmp/cut/journal.jsonl"
run "$armsim" sweep "$tmp/long.yaml" -o "$tmp/cut" -j2 -q --no-plots --resume
check "half-written last line: resume exit 0" test "$rc" -eq 0
check "half-written last line: same results" same "$tmp/cut" "$tmp/long_ref"
# a journal corrupt in its middle is an error, not a silent loss
mkdir -p "$tmp/corrupt" && cp "$tmp/long_ref/sweep.json" "$tmp/corrupt/"
{ head -n 2 "$tmp/long_ref/journal.jsonl"; echo '{"run": oops'; sed -n 3p "$tmp/long_ref/journal.jsonl"; } >"$tmp/corrupt/journal.jsonl"
run "$armsim" sweep "$tmp/long.yaml" -o "$tmp/corrupt" -q --no-plots --resume
check "corrupt journal line: non-zero exit" test "$rc" -ne 0
check "  …one line naming the journal and byte" grep -q 'journal.jsonl: corrupt journal line at byte' "$tmp/err"

# shards 1/3, 2/3, 3/3 merged = unsharded
for i in 1 2 3; do
  run "$armsim" sweep "$smoke" -o "$tmp/shard$i" --shard "$i/3" -q
  check "shard $i/3 exit 0" test "$rc" -eq 0
done
check "shard 1/3 holds runs 0, 3, 6" test "$(cut -d, -f1 "$tmp/shard1/results.csv" | sort -u | tr '\n' ' ')" = "0 3 6 run "
run "$armsim" sweep merge "$tmp/shard3" "$tmp/shard1" "$tmp/shard2" -o "$tmp/merged" -q
check "merge exit 0" test "$rc" -eq 0
check "merged shards = unsharded" same "$tmp/merged" "$tmp/j1"
check "merge draws the plots" test -s "$tmp/merged/plots/position.wrist.rmse_3d_cm-vs-accel_noise_mps2_rthz.png"
run "$armsim" sweep merge "$tmp/shard1" "$tmp/shard2" -o "$tmp/partial" -q
check "merge of 2 of 3 shards: exit 4 (incomplete)" test "$rc" -eq 4
check "  …says which runs are missing" grep -q 'runs missing (2, 5)' "$tmp/err"
# the merged folder is a whole sweep's: --resume on it runs only the missing runs
check "partial merge: journal of the 6 merged runs" test "$(wc -l <"$tmp/partial/journal.jsonl")" -eq 6
run "$armsim" sweep "$smoke" -o "$tmp/partial" --resume -q
check "resume of a partial merge: exit 0" test "$rc" -eq 0
check "resume of a partial merge = unsharded" same "$tmp/partial" "$tmp/j1"
run "$armsim" sweep merge "$tmp/shard1" "$tmp/long_ref" -o "$tmp/mixed" -q
check "merge of two different sweeps: exit 2" test "$rc" -eq 2
run "$armsim" sweep "$smoke" -o "$tmp/bad_shard" --shard 4/3 -q
check "--shard 4/3: exit 2" test "$rc" -eq 2

# the Slurm scripts: bash -n, then their shard commands run locally in sequence, then the merge
run "$armsim" sweep slurm "$smoke" -o "$tmp/cluster" --array 3 --partition debug -q
check "sweep slurm exit 0" test "$rc" -eq 0
for f in shards.sbatch merge.sbatch submit.sh; do
  check "$f passes bash -n" bash -n "$tmp/cluster/slurm/$f"
done
check "shards.sbatch is a 3-task array" grep -q '^#SBATCH --array=1-3$' "$tmp/cluster/slurm/shards.sbatch"
check "submit.sh chains the merge after the array" grep -q 'dependency=afterok' "$tmp/cluster/slurm/submit.sh"
for i in 1 2 3; do
  SLURM_ARRAY_TASK_ID=$i SLURM_CPUS_PER_TASK=1 bash "$tmp/cluster/slurm/shards.sbatch" >/dev/null 2>&1
  check "shard script task $i exit 0" test $? -eq 0
done
bash "$tmp/cluster/slurm/merge.sbatch" >/dev/null 2>&1
check "merge script exit 0" test $? -eq 0
check "Slurm scripts run locally = unsharded sweep" same "$tmp/cluster" "$tmp/j1"
run "$armsim" sweep slurm "$smoke" -o "$tmp/cluster2" --array 9 -q
check "--array larger than the runs: exit 2" test "$rc" -eq 2

# failed runs are recorded with their message; the sweep goes on; exit 64 + failures
cat >"$tmp/failing.yaml" <<EOF
base: $src/scenarios/paper_square.yaml
set: {motion.laps: 1}
axes:
  - {key: motion.side_m, values: [0.2, 0.95]}
repeats: 2
EOF
run "$armsim" sweep "$tmp/failing.yaml" -o "$tmp/failing" -q
check "2 failed runs: exit 66" test "$rc" -eq 66
check "failed rows in results.csv with the message" grep -q ',failed,.*motion' "$tmp/failing/results.csv"
check "the good runs are there" test "$(grep -c ',ok,' "$tmp/failing/results.csv")" -eq 2
check "summary counts them" grep -q '^1,0.95,scenario,0,2' "$tmp/failing/summary.csv"

# bad sweep files: exit 2 with FILE:LINE:COL, before any run starts (no folder written)
bad() {  # bad NAME PATTERN YAML
  printf '%s\n' "$3" >"$tmp/bad.yaml"
  run "$armsim" sweep "$tmp/bad.yaml" -o "$tmp/bad_out" -q
  check "$1: exit 2" test "$rc" -eq 2
  check "$1: message '$2'" grep -q -- "$2" "$tmp/err"
  check "$1: one line" test "$(wc -l <"$tmp/err")" -eq 1
  check "$1: nothing written" test ! -e "$tmp/bad_out"
}
base="base: $src/scenarios/paper_square.yaml"
bad "unknown key path" "bad.yaml:2:.*imu.upper.gyro.noise_densty.*unknown key" \
  "$base
axes: [{key: imu.upper.gyro.noise_densty, values: [1]}]"
bad "empty axis" "bad.yaml:2:.*values: is empty" "$base
axes: [{key: motion.side_m, values: []}]"
bad "zero repeats" "bad.yaml:3:.*repeats: must be in" "$base
axes: [{key: motion.side_m, values: [0.2]}]
repeats: 0"
bad "no axes" "axes: required" "$base"
bad "unknown sweep key" "bad.yaml:3:1: axis: unknown key" "$base
axes: [{key: motion.side_m, values: [0.2]}]
axis: 1"
bad "value the scenario rejects" "motion.side_m.*must be in" "$base
axes: [{key: motion.side_m, values: [0.2, -1]}]"
bad "zip of unequal axes" "mode zip needs axes of one length" "$base
axes: [{key: motion.side_m, values: [0.2, 0.3]}, {key: motion.laps, values: [1]}]
mode: zip"
bad "logspace from 0" "logspace needs from > 0" "$base
axes: [{key: motion.side_m, logspace: {from: 0, to: 1, num: 3}}]"
bad "bad variant" "variants\\[0\\] v" "$base
axes: [{key: motion.side_m, values: [0.2]}]
variants: [{name: v, tracker: {variant: nosuch}}]"
bad "missing base" "base: scenario file not found" "base: nosuch.yaml
axes: [{key: motion.side_m, values: [0.2]}]"
bad "YAML syntax" "YAML syntax error" "axes: [unclosed"
run "$armsim" sweep "$tmp/nosuch.yaml" -q
check "missing sweep file: exit 2" test "$rc" -eq 2

finish
