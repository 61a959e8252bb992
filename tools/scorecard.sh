#!/usr/bin/env bash
# The scorecard table of docs/benchmark.md from a sweep's summary.csv: one row per point (the
# sweep's axes, by their labels), and per tracker variant the median over the repeats of the
# wrist RMSE (cm) and the forearm orientation RMSE (°), "—" where a point's runs failed.
# Usage: tools/scorecard.sh SWEEP_DIR [METRIC_A METRIC_B]
#   e.g. armsim sweep scenarios/bench/scorecard.yaml -o out/scorecard && tools/scorecard.sh out/scorecard
# Writes the Markdown table to stdout and SWEEP_DIR/scorecard.csv (the same numbers).
set -euo pipefail
dir=${1:?usage: tools/scorecard.sh SWEEP_DIR [METRIC_A METRIC_B]}
a=${2:-position.wrist.rmse_3d_cm}
b=${3:-orientation.fore.rmse_deg}
summary=$dir/summary.csv
[ -f "$summary" ] || { echo "scorecard: $summary: no such file (run the sweep first)" >&2; exit 2; }
# axis columns: those between `point` and `variant` (labels never hold commas; values with
# commas are quoted by the sweep, so label the axes of a scorecard sweep)
awk -F, -v ma="$a.median" -v mb="$b.median" -v csv="$dir/scorecard.csv.tmp" '
NR == 1 {
  for (i = 1; i <= NF; ++i) {
    col[$i] = i
    if ($i == "variant") vcol = i
  }
  if (!(ma in col) || !(mb in col) || !vcol) { print "scorecard: summary.csv lacks " ma " or " mb > "/dev/stderr"; exit 2 }
  naxes = vcol - 2
  for (i = 2; i < vcol; ++i) axis[i - 1] = $i
  next
}
{
  key = ""
  for (i = 2; i < vcol; ++i) key = key (i > 2 ? " | " : "") $i
  if (!(key in seen)) { seen[key] = 1; order[++nk] = key }
  v = $vcol
  if (!(v in vseen)) { vseen[v] = 1; vorder[++nv] = v }
  ok = $(col["n_ok"]) + 0
  va[key, v] = ok > 0 ? sprintf("%.2f", $(col[ma])) : "—"
  vb[key, v] = ok > 0 ? sprintf("%.2f", $(col[mb])) : "—"
}
END {
  if (nk == 0) exit
  line = "|"; sep = "|"; cl = ""
  for (i = 1; i <= naxes; ++i) { line = line " " axis[i] " |"; sep = sep "---|"; cl = cl axis[i] "," }
  for (j = 1; j <= nv; ++j) {
    line = line " " vorder[j] " cm | " vorder[j] " ° |"; sep = sep "---:|---:|"
    cl = cl vorder[j] "." ma "," vorder[j] "." mb (j < nv ? "," : "")
  }
  print line; print sep; print cl > csv
  for (k = 1; k <= nk; ++k) {
    row = "| " order[k] " |"; c = order[k]; gsub(/ \| /, ",", c); c = c ","
    for (j = 1; j <= nv; ++j) {
      row = row " " va[order[k], vorder[j]] " | " vb[order[k], vorder[j]] " |"
      c = c va[order[k], vorder[j]] "," vb[order[k], vorder[j]] (j < nv ? "," : "")
    }
    print row; print c > csv
  }
}' "$summary"
mv "$dir/scorecard.csv.tmp" "$dir/scorecard.csv"
