#!/usr/bin/env bash
# Keeps the console excerpts of README.md and docs/*.md what the binary prints: every ```console
# block is re-run — each `$ COMMAND` line in a scratch folder where build/bin/armsim is ARMSIM and
# scenarios/, models/ are the source tree's — and its printed lines compared with the block's
# (wall-clock times, "in 0.090 s", are not compared). A figure edited by hand, or a change that
# moves one, fails until the docs are regenerated with --update, which rewrites the blocks in
# place with what was printed.
# Usage: tools/docs-figures.sh ARMSIM SOURCE_DIR [--update]
set -uo pipefail
if [ $# -lt 2 ]; then
  echo "usage: tools/docs-figures.sh ARMSIM SOURCE_DIR [--update]" >&2
  exit 2
fi
armsim=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
src=$(cd "$2" && pwd)
update=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/run/build/bin"
ln -s "$armsim" "$work/run/build/bin/armsim"
ln -s "$src/scenarios" "$work/run/scenarios"
ln -s "$src/models" "$work/run/models"

mask() { sed -E 's/ in [0-9]+(\.[0-9]+)? s([;,)])/ in <wall> s\2/g'; }

status=0
blocks=0
for doc in "$src/README.md" "$src"/docs/*.md; do
  grep -q '^```console' "$doc" || continue
  out=$work/doc.new
  : >"$out"
  changed=0
  in_block=0
  expected=$work/expected
  actual=$work/actual
  flush() {  # compare the block just read; append what was printed (update) or the block
    blocks=$((blocks + 1))
    if ! diff <(mask <"$expected") <(mask <"$actual") >"$work/diff"; then
      echo "docs-figures: ${doc#"$src"/}: the console block at line $block_line differs from what the commands print:"
      sed 's/^/  /' "$work/diff"
      changed=1
      status=1
    fi
  }
  line_no=0
  while IFS= read -r line || [ -n "$line" ]; do
    line_no=$((line_no + 1))
    if [ $in_block -eq 0 ]; then
      printf '%s\n' "$line" >>"$out"
      if [ "$line" = '```console' ]; then
        in_block=1
        block_line=$line_no
        : >"$expected"
        : >"$actual"
      fi
      continue
    fi
    if [ "$line" = '```' ]; then
      flush
      cat "$actual" >>"$out"
      printf '%s\n' "$line" >>"$out"
      in_block=0
      continue
    fi
    printf '%s\n' "$line" >>"$expected"
    case $line in
      '$ '*)
        printf '%s\n' "$line" >>"$actual"
        (cd "$work/run" && bash -c "${line#\$ }" 2>&1) >>"$actual"
        ;;
    esac
  done <"$doc"
  if [ $changed -eq 1 ] && [ "$update" = "--update" ]; then
    cp "$out" "$doc"
    echo "docs-figures: ${doc#"$src"/}: updated"
  fi
done
echo "docs-figures: $blocks console blocks checked"
if [ $status -ne 0 ] && [ "$update" = "--update" ]; then
  echo "docs-figures: the docs were updated: review the change (git diff) and commit it"
  exit 0
fi
exit $status
