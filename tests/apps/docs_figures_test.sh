#!/usr/bin/env bash
# The console excerpts of README.md and docs/ are what the binary prints (tools/docs-figures.sh),
# and the check has teeth: a figure edited by hand in a copy of the README fails it, naming the
# block, and --update puts the printed figure back.
# Usage: docs_figures_test.sh ARMSIM SOURCE_DIR
set -uo pipefail
armsim=$1
src=$(cd "$2" && pwd)
source "$(dirname "${BASH_SOURCE[0]}")/../cli_lib.sh"
tool=$src/tools/docs-figures.sh

run bash "$tool" "$armsim" "$src"
check "the docs' console blocks are what armsim prints" test "$rc" -eq 0
[ "$rc" -eq 0 ] || cat "$tmp/out"
check "... and there are some" grep -q "docs-figures: [1-9][0-9]* console blocks checked" "$tmp/out"

# a copy of the tree's docs with one figure changed by hand
mkdir -p "$tmp/tree/docs"
ln -s "$src/scenarios" "$tmp/tree/scenarios"
ln -s "$src/models" "$tmp/tree/models"
sed '0,/wrist RMSE 0.056 cm/s//wrist RMSE 0.057 cm/' "$src/README.md" >"$tmp/tree/README.md"
check "the copy differs" bash -c "! cmp -s '$src/README.md' '$tmp/tree/README.md'"
run bash "$tool" "$armsim" "$tmp/tree"
check "a figure edited by hand fails the check" test "$rc" -eq 1
check "... naming the block" grep -q "README.md: the console block at line [0-9]* differs" "$tmp/out"
check "... and the figure" grep -q "wrist RMSE 0.057 cm" "$tmp/out"
run bash "$tool" "$armsim" "$tmp/tree" --update
check "--update exits 0" test "$rc" -eq 0
check "... and puts the printed figure back" grep -q "wrist RMSE 0.056 cm, elbow" "$tmp/tree/README.md"
check "... leaving the rest of the file as it was" \
  bash -c "diff <(grep -v ' simulated in ' '$src/README.md') <(grep -v ' simulated in ' '$tmp/tree/README.md')"
run bash "$tool" "$armsim" "$tmp/tree"
check "after --update the check passes" test "$rc" -eq 0

finish
