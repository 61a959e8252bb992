#!/usr/bin/env bash
# Runs armsim's libFuzzer targets (docs/fuzzing.md): for each, first every committed regression
# input (fuzz/regressions/<target>/), then SECONDS of fuzzing from a corpus seeded with our own
# files. A finding (crash, sanitizer report, hang over 10 s, an error message that breaks the
# one-line contract) is saved under WORK/findings/<target>/ and makes the exit status 1; the
# reproduce command is printed. The corpus is kept in WORK/corpus/ between runs.
# Usage: tools/fuzz.sh BIN_DIR SECONDS [TARGET...]   (targets: scenario sweep imu_csv chunked_reader)
# Environment: FUZZ_WORK (default BIN_DIR/../fuzz-work).
set -uo pipefail
if [ $# -lt 2 ]; then
  echo "usage: tools/fuzz.sh BIN_DIR SECONDS [TARGET...]" >&2
  exit 2
fi
bin=$(cd "$1" && pwd) || exit 2
seconds=$2
shift 2
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scenario sweep imu_csv chunked_reader)
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
work=${FUZZ_WORK:-$bin/../fuzz-work}
mkdir -p "$work"
work=$(cd "$work" && pwd)

seed() {  # seed TARGET CORPUS: our own files as the starting corpus
  local t=$1 corpus=$2 f
  case $t in
    scenario) cp "$src"/scenarios/*.yaml "$src"/examples/trackers/*.yaml "$corpus"/ ;;
    sweep) cp "$src"/scenarios/sweeps/*.yaml "$src"/examples/trackers/sweeps/*.yaml "$corpus"/ ;;
    imu_csv)
      # the first 4 KB of each recording: header and rows, and a cut last row
      for f in "$src"/tests/data/broad/*.csv "$src"/../shared/data/broad/*.csv; do
        [ -f "$f" ] && head -c 4096 "$f" >"$corpus/$(basename "$f")"
      done ;;
    chunked_reader)
      # two bytes of chunk and line limit, then the start of a recording
      for f in "$src"/tests/data/broad/*.csv; do
        { printf '\x07\x50'; head -c 2048 "$f"; } >"$corpus/$(basename "$f")"
      done ;;
  esac
  cp "$src/fuzz/regressions/$t"/* "$corpus"/ 2>/dev/null || true
}

status=0
for t in "${targets[@]}"; do
  exe=$bin/fuzz_$t
  if [ ! -x "$exe" ]; then
    echo "fuzz: $exe not built (make fuzz builds it)" >&2
    exit 2
  fi
  corpus=$work/corpus/$t findings=$work/findings/$t log=$work/$t.log
  mkdir -p "$corpus" "$findings"
  seed "$t" "$corpus"
  case $t in imu_csv | scenario) max_len=8192 ;; *) max_len=4096 ;; esac
  echo "fuzz $t: regression inputs, then ${seconds} s (log: $log)"
  if ! "$exe" "$src/fuzz/regressions/$t"/* >"$log" 2>&1; then
    echo "fuzz $t: a regression input fails again:" >&2
    tail -n 30 "$log" >&2
    status=1
    continue
  fi
  "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" \
    -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" >>"$log" 2>&1
  st=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -n1 | grep -o '[0-9]*$')
  if [ $st -ne 0 ]; then
    status=1
    echo "fuzz $t: FINDING (exit $st) after ${runs:-?} inputs:" >&2
    grep -E 'ERROR|armsim fuzz|SUMMARY|Test unit written' "$log" | tail -n 8 >&2
    for a in "$findings"/*; do
      [ -f "$a" ] && echo "  reproduce: $exe $a" >&2
    done
  else
    echo "fuzz $t: no finding in ${runs:-?} inputs, corpus $(ls "$corpus" | wc -l) files"
  fi
done
exit $status
