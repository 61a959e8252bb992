#!/usr/bin/env bash
# What an external tracker costs a whole run (docs/performance.md, "External trackers"): the
# same scenario with its built-in tracker, with the protocol's echo (an awk program that answers
# every sample with a constant quaternion: the pipe alone) and with the C++ example tracker, each
# the best of RUNS timed CLI runs, as ratios to the built-in run.
# Usage: bench/external_overhead.sh ARMSIM BIN_DIR [SCENARIO (scenarios/paper_square.yaml)] [RUNS (15)]
set -euo pipefail
armsim=$1
bin=$2
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
scenario=${3:-$src/scenarios/paper_square.yaml}
runs=${4:-15}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
best() {  # best wall time of $runs runs of "$@", seconds
  local b=1e9 s e
  for ((i = 0; i < runs; i++)); do
    s=$(date +%s.%N)
    "$@" >/dev/null 2>&1 || true
    e=$(date +%s.%N)
    b=$(awk -v b="$b" -v s="$s" -v e="$e" 'BEGIN { d = e - s; print (d < b ? d : b) }')
  done
  echo "$b"
}
run() { "$armsim" run "$scenario" -o "$out/run" -q --set "expect=[]" "$@"; }
builtin=$(best run)
echo_s=$(best run --set "tracker={external: {command: [$src/tests/apps/external/echo_identity.sh]}}")
cpp_s=$(best run --set "tracker={external: {command: [$bin/armsim-example-complementary]}}")
echo "scenario $(basename "$scenario"); nproc $(nproc); best of $runs"
awk -v b="$builtin" -v e="$echo_s" -v c="$cpp_s" 'BEGIN {
  printf "built-in tracker          %.4f s\n", b
  printf "external echo (awk)       %.4f s  (%.2f x)\n", e, e / b
  printf "external C++ example      %.4f s  (%.2f x)\n", c, c / b }'
