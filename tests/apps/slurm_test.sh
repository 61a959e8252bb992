#!/usr/bin/env bash
# `armsim sweep` on a real Slurm cluster (the single-node one of tools/slurm-local.sh): the smoke
# sweep run unsharded, then as `armsim sweep slurm … --array 3` job scripts submitted with their
# submit.sh (a 3-task array of one CPU each, so tasks run side by side on a 2-CPU node, then a
# merge job after it), must give byte-identical results.csv and
# summary.csv. On failure prints the jobs' logs (DIR/slurm/logs/*).
# Usage: slurm_test.sh ARMSIM SOURCE_DIR   (what `make test-slurm` runs, after slurm-local.sh start)
# Starts the cluster itself if it is not running (and stops it again at the end); exits 77 (SKIP)
# when it cannot be started here, e.g. not root. SLURM_TEST_TIMEOUT: seconds to wait for the jobs
# (default 600).
set -uo pipefail
# absolute: the job scripts run it from wherever Slurm starts them
armsim=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
src=$(cd "$2" && pwd)
slurm_local=$src/tools/slurm-local.sh
sweep=$src/scenarios/sweeps/smoke.yaml
timeout_s=${SLURM_TEST_TIMEOUT:-600}

started_here=
if ! "$slurm_local" status >/dev/null 2>&1; then
  "$slurm_local" start </dev/null
  st=$?
  if [ "$st" -eq 77 ]; then
    echo "SKIP: no Slurm cluster running and tools/slurm-local.sh cannot start one here (needs root)"
    exit 77
  elif [ "$st" -ne 0 ]; then
    echo "FAIL: tools/slurm-local.sh start exited $st"
    echo "0 passed, 1 failed"
    exit 1
  fi
  started_here=1
fi
# the cluster's conf for sbatch/squeue, should /etc/slurm/slurm.conf not point to it
cluster_conf=${ARMSIM_SLURM_DIR:-/tmp/armsim-slurm}/etc/slurm.conf
if [ -z "${SLURM_CONF:-}" ] && [ -r "$cluster_conf" ]; then
  export SLURM_CONF=$cluster_conf
fi

source "$(dirname "${BASH_SOURCE[0]}")/../cli_lib.sh"
trap 'rm -rf "$tmp"; if [ -n "$started_here" ]; then "$slurm_local" stop; fi' EXIT
cluster=$tmp/cluster
# show_logs: every job log of the cluster run, for a failure
show_logs() {
  local f
  for f in "$cluster"/slurm/logs/*; do
    [ -f "$f" ] || continue
    echo "----- $f -----"
    tail -n 40 "$f"
  done
}

# the sweep unsharded, as the reference
run "$armsim" sweep "$sweep" -o "$tmp/serial" -q
check "serial sweep exits 0 (got $rc: $err)" test "$rc" -eq 0
check "serial results.csv written" test -s "$tmp/serial/results.csv"
check "serial summary.csv written" test -s "$tmp/serial/summary.csv"

# the job scripts
run "$armsim" sweep slurm "$sweep" -o "$cluster" --array 3 --cpus-per-task 1
check "sweep slurm exits 0 (got $rc: $err)" test "$rc" -eq 0
for f in shards.sbatch merge.sbatch submit.sh; do
  check "slurm/$f written" test -s "$cluster/slurm/$f"
  check "slurm/$f parses (bash -n)" bash -n "$cluster/slurm/$f"
done
check "shards.sbatch is a 3-task array" grep -q -- '--array=1-3' "$cluster/slurm/shards.sbatch"
check "shards.sbatch runs shard I of 3" grep -q -E -- '--shard[ =].*/3' "$cluster/slurm/shards.sbatch"
check "shards.sbatch takes I from the array" grep -q 'SLURM_ARRAY_TASK_ID' "$cluster/slurm/shards.sbatch"
check "merge.sbatch merges the shards" grep -q 'sweep merge' "$cluster/slurm/merge.sbatch"
check "submit.sh chains the merge afterok" grep -q -- '--dependency=afterok:' "$cluster/slurm/submit.sh"

# submit: two job ids, the array's then the merge's, one a line, bare or "jobid;cluster" as
# `sbatch --parsable` prints them (or sbatch's "Submitted batch job N")
run bash "$cluster/slurm/submit.sh"
check "submit.sh exits 0 (got $rc: $err)" test "$rc" -eq 0
mapfile -t ids < <(sed -nE 's/^[[:space:]]*([0-9]+)(;[^[:space:]]*)?[[:space:]]*$/\1/p' "$tmp/out")
if [ ${#ids[@]} -ne 2 ]; then
  mapfile -t ids < <(sed -nE 's/^Submitted batch job ([0-9]+).*/\1/p' "$tmp/out")
fi
check "submit.sh prints two job ids (got: $out)" test ${#ids[@]} -eq 2
if [ ${#ids[@]} -eq 2 ]; then
  echo "submitted: array job ${ids[0]}, merge job ${ids[1]}"
  t0=$(date +%s)
  "$slurm_local" wait --timeout "$timeout_s" "${ids[@]}" >"$tmp/wait" 2>&1
  rc=$?
  cat "$tmp/wait"
  echo "jobs done in $(($(date +%s) - t0)) s"
  check "every job COMPLETED (wait exit $rc)" test "$rc" -eq 0
  check "the array job ran 3 tasks" test "$(grep -c "^${ids[0]}_[0-9]* " "$tmp/wait")" -eq 3
fi

# the merged results equal the unsharded ones, byte for byte
for f in results.csv summary.csv; do
  check "cluster $f written" test -s "$cluster/$f"
  check "cluster $f = serial $f" cmp "$tmp/serial/$f" "$cluster/$f"
done
for i in 1 2 3; do
  check "shard $i wrote its journal" test -s "$cluster/shards/shard_$i/journal.jsonl"
done

if [ "$fails" -ne 0 ]; then
  show_logs
fi
finish
