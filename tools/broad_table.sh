#!/usr/bin/env bash
# The BROAD table of docs/accuracy.md: `armsim track --imu --reference` on every trial of a
# BROAD folder (NN_name_imu.csv with NN_name_ref.csv), once per column, BROAD's total RMSE with
# heading / inclination, then the mean per class of motion and over all trials.
#
#   tools/broad_table.sh ARMSIM DATA_DIR [LABEL=TRACK_ARGS ...]
#
# Each LABEL=TRACK_ARGS is a column: TRACK_ARGS (space-separated) are added to armsim track's
# options, e.g. 'instantaneous=--gyro-samples instantaneous'. Default: one column, the defaults.
# Classes by BROAD's trial names: undisturbed rotation, undisturbed translation, tapping and
# vibration, magnets.
set -euo pipefail
if [ $# -lt 2 ]; then
  sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
armsim=$1
data=$2
shift 2
columns=("$@")
[ ${#columns[@]} -gt 0 ] || columns=("defaults=")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

class_of() {
  case $1 in
    *undisturbed*rotation*) echo rotation ;;
    *undisturbed*translation*) echo translation ;;
    *tapping* | *vibration*) echo "tapping/vibration" ;;
    *magnet*) echo magnets ;;
    *) echo other ;;
  esac
}

header="| trial |"
rule="|---|"
for c in "${columns[@]}"; do
  header+=" ${c%%=*} |"
  rule+="---:|"
done
echo "$header"
echo "$rule"
declare -A sum count
declare -a sum_h sum_i
for imu in "$data"/*_imu.csv; do
  trial=$(basename "$imu" _imu.csv)
  row="| ${trial//_/ } |"
  k=0
  for c in "${columns[@]}"; do
    read -r -a extra <<<"${c#*=}"
    out="$tmp/$trial.$k.csv"
    if ! "$armsim" track --imu "$imu" --reference "$data/${trial}_ref.csv" -o "$out" -q \
      "${extra[@]}" >/dev/null 2>"$tmp/err"; then
      echo "broad_table: $trial (${c%%=*}): $(cat "$tmp/err")" >&2
      exit 1
    fi
    read -r total heading incl < <(awk '/"rmse_deg"/ { inside = 1 }
      inside && /"total":/ { sub(/.*: /, ""); sub(/,$/, ""); t = $0 }
      inside && /"heading":/ { sub(/.*: /, ""); sub(/,$/, ""); h = $0 }
      inside && /"inclination":/ { sub(/.*: /, ""); sub(/,$/, ""); i = $0 }
      END { print t, h, i }' "$tmp/$trial.$k.score.json")
    row+=$(printf ' %.2f (%.2f / %.2f) |' "$total" "$heading" "$incl")
    cls=$(class_of "$trial")
    sum["$k,$cls"]=$(awk -v s="${sum["$k,$cls"]:-0}" -v a="$total" 'BEGIN { print s + a }')
    count["$k,$cls"]=$(( ${count["$k,$cls"]:-0} + 1 ))
    sum["$k,all"]=$(awk -v s="${sum["$k,all"]:-0}" -v a="$total" 'BEGIN { print s + a }')
    sum_h[$k]=$(awk -v s="${sum_h[$k]:-0}" -v a="$heading" 'BEGIN { print s + a }')
    sum_i[$k]=$(awk -v s="${sum_i[$k]:-0}" -v a="$incl" 'BEGIN { print s + a }')
    count["$k,all"]=$(( ${count["$k,all"]:-0} + 1 ))
    k=$((k + 1))
  done
  echo "$row"
done
for cls in rotation translation "tapping/vibration" magnets other all; do
  [ -n "${count["0,$cls"]:-}" ] || continue
  label="mean, $cls"
  [ "$cls" = all ] && label="**mean of ${count["0,all"]}**"
  row="| $label |"
  for k in "${!columns[@]}"; do
    if [ "$cls" = all ]; then  # the mean total (mean heading / mean inclination)
      row+=$(awk -v s="${sum["$k,$cls"]}" -v h="${sum_h[$k]}" -v i="${sum_i[$k]}" \
        -v n="${count["$k,$cls"]}" 'BEGIN { printf " %.2f (%.2f / %.2f) |", s / n, h / n, i / n }')
    else
      row+=$(awk -v s="${sum["$k,$cls"]}" -v n="${count["$k,$cls"]}" 'BEGIN { printf " %.2f |", s / n }')
    fi
  done
  echo "$row"
done
