# Shared by the command-line test scripts (source it after setting nothing): a temporary folder
# removed on exit, `check NAME COMMAND...` counting passes and failures, `run COMMAND...` keeping
# the exit status in $rc and the output in $tmp/out, $tmp/err ($out, $err), and `finish`, which
# prints the closing "N passed, N failed" line and returns the status.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
passes=0
check() {  # check NAME CONDITION-COMMAND...
  local name=$1
  shift
  if "$@"; then
    passes=$((passes + 1))
  else
    echo "FAIL: $name"
    fails=$((fails + 1))
  fi
}
run() {  # run CMD... → $rc, $out / $tmp/out (stdout), $err / $tmp/err (stderr)
  "$@" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  out=$(cat "$tmp/out")
  err=$(cat "$tmp/err")
}
finish() {
  echo "$passes passed, $fails failed"
  test "$fails" -eq 0
}
