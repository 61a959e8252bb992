#!/usr/bin/env bash
# The shipped scorecard (scenarios/bench/scorecard.yaml) runs whole and tools/scorecard.sh makes
# its table: one row per motion × error set × room (24), two columns per tracker, labels as the
# sweep names them; on the square with ideal parts in a uniform field the tilt-compensated tracker
# is near exact (the paper_square bound, 0.3 cm); a folder without a summary is exit 2.
# Usage: scorecard_test.sh ARMSIM SOURCE_DIR
set -uo pipefail
armsim=$1
src=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
"$armsim" sweep "$src/scenarios/bench/scorecard.yaml" -o "$dir/sc" -q >/dev/null || fail "the sweep failed"
bash "$src/tools/scorecard.sh" "$dir/sc" >"$dir/table.md" || fail "scorecard.sh failed"
rows=$(grep -c '^| [a-z]' "$dir/table.md")
[ "$rows" = 25 ] || fail "expected a header and 24 rows, got $rows lines"
head -1 "$dir/table.md" | grep -q '| motion | errors | room | armsim cm | armsim ° | tilt_compensated cm' ||
  fail "header: $(head -1 "$dir/table.md")"
row=$(grep '^| square | ideal | uniform |' "$dir/table.md") || fail "no square/ideal/uniform row"
tilt=$(echo "$row" | awk -F'|' '{gsub(/ /, "", $7); print $7}')
awk -v x="$tilt" 'BEGIN { exit !(x + 0 < 0.3) }' || fail "square/ideal/uniform tilt_compensated wrist $tilt cm ≥ 0.3"
[ "$(wc -l <"$dir/sc/scorecard.csv")" = 25 ] || fail "scorecard.csv: expected 25 lines"
mkdir -p "$dir/empty"
bash "$src/tools/scorecard.sh" "$dir/empty" >/dev/null 2>&1
[ $? = 2 ] || fail "a folder without summary.csv must exit 2"
echo "scorecard: 24 rows, square/ideal/uniform tilt_compensated wrist $tilt cm"
