#!/usr/bin/env bash
# `armsim track --reference` on real recordings of BROAD (Laidig et al., Data 2021, 6(7), 72; CC BY
# 4.0; docs/accuracy.md): each trial's total RMSE (BROAD's metric, movement = 1 rows) must stay
# within its bound, and the mean over the trials within MEAN_BOUND.
# Usage: broad_test.sh ARMSIM DATA_DIR MEAN_BOUND_DEG [TRACK_OPTIONS...] TRIAL=BOUND_DEG...
#   TRIAL is a file prefix in DATA_DIR: TRIAL_imu.csv and TRIAL_ref.csv; TRACK_OPTIONS (those
#   before the first TRIAL, e.g. --filter euler, --offline) are passed on to armsim track.
# Exits 77 (CTest SKIP_RETURN_CODE) when DATA_DIR does not exist: the full trials live in
# ../shared/data/broad beside the source tree, which not every checkout has.
set -uo pipefail
armsim=$1
data=$2
mean_bound=$3
shift 3
filter=()
while [ $# -gt 0 ] && [ "${1#--}" != "$1" ]; do
  case $1 in
    --filter | --offline-heading | --gyro-samples | --mag-delay)
      filter+=("$1" "$2")
      shift 2
      ;;
    *)
      filter+=("$1")
      shift
      ;;
  esac
done
if [ ! -d "$data" ]; then
  echo "SKIP: BROAD data not found at $data (the full trials are in ../shared/data/broad beside the source tree)"
  exit 77
fi
source "$(dirname "${BASH_SOURCE[0]}")/../cli_lib.sh"
# json_total FILE: rmse_deg.total of a score JSON
json_total() { awk '/"rmse_deg"/ { inside = 1 } inside && /"total":/ { sub(/.*: /, ""); sub(/,$/, ""); print; exit }' "$1"; }

sum=0
n=0
echo "armsim track ${filter[*]:-(defaults)} on $data"
printf '%-44s %9s %9s %9s %9s\n' trial "total°" "heading°" "incl°" "bound°"
for spec in "$@"; do
  trial=${spec%=*}
  bound=${spec#*=}
  name=$(basename "$trial")
  run "$armsim" track --imu "$data/${trial}_imu.csv" --reference "$data/${trial}_ref.csv" \
    -o "$tmp/$name.csv" -q "${filter[@]}"
  check "$name: exits 0 (got $rc: $err)" test "$rc" -eq 0
  check "$name: score JSON written" test -s "$tmp/$name.score.json"
  total=$(json_total "$tmp/$name.score.json")
  heading=$(awk '/"heading":/ { sub(/.*: /, ""); sub(/,$/, ""); print; exit }' "$tmp/$name.score.json")
  incl=$(awk '/"inclination":/ { sub(/.*: /, ""); sub(/,$/, ""); print; exit }' "$tmp/$name.score.json")
  printf '%-44s %9.3f %9.3f %9.3f %9s\n' "$name" "${total:-nan}" "${heading:-nan}" "${incl:-nan}" "$bound"
  check "$name: total RMSE ${total:-none}° <= $bound°" awk -v a="${total:-1e9}" -v b="$bound" 'BEGIN { exit !(a <= b) }'
  sum=$(awk -v s="$sum" -v a="${total:-1e9}" 'BEGIN { print s + a }')
  n=$((n + 1))
done
mean=$(awk -v s="$sum" -v n="$n" 'BEGIN { printf "%.3f", s / n }')
echo "mean total RMSE over $n trials: $mean° (bound $mean_bound°)"
check "mean total RMSE $mean° <= $mean_bound°" awk -v a="$mean" -v b="$mean_bound" 'BEGIN { exit !(a <= b) }'
finish
