#!/bin/sh
# An external tracker that breaks the protocol in the way $1 names (tests/apps/
# external_tracker_test.sh). Every variant leaves a marker process `sleep 9871` in its process
# group where it can, so that the test sees whether the harness killed the whole group.
header="t_s,q_world_upper_w,q_world_upper_x,q_world_upper_y,q_world_upper_z,q_world_fore_w,q_world_fore_x,q_world_fore_y,q_world_fore_z"
case "$1" in
  exit-early)   # fails at once, without reading its input
    echo "cannot open the model: no such file" >&2
    exit 1 ;;
  garbage)      # a header, then a row that is not numbers
    echo "$header"
    echo "hello,world"
    cat >/dev/null ;;
  bad-header)
    echo "time,qw,qx,qy,qz"
    cat >/dev/null ;;
  too-few)      # answers only the first 10 upper-arm samples
    awk -F, -v h="$header" 'BEGIN { print h } $1 == "upper" && n++ < 10 { print $2 ",1,0,0,0,1,0,0,0" }' ;;
  wrong-time)   # every answer 0.5 s late
    awk -F, -v h="$header" 'BEGIN { print h } $1 == "upper" { print $2 + 0.5 ",1,0,0,0,1,0,0,0" }' ;;
  not-unit)     # a quaternion of norm 2
    awk -F, -v h="$header" 'BEGIN { print h } $1 == "upper" { print $2 ",2,0,0,0,1,0,0,0" }' ;;
  no-read)      # never reads its input: the harness's writes block until the timeout
    sleep 9871 &
    sleep 9872 ;;
  sleep-after)  # reads everything, then sleeps past the timeout
    sleep 9871 &
    cat >/dev/null
    sleep 9872 ;;
  flood)        # 100000 stderr lines, then a correct answer
    sleep 9871 &
    awk 'BEGIN { for (i = 0; i < 100000; ++i) print "debug line " i > "/dev/stderr" }'
    kill $! 2>/dev/null
    exec "$(dirname "$0")/echo_identity.sh" ;;
  exit-late)    # answers everything, then exits 3
    "$(dirname "$0")/echo_identity.sh"
    echo "segfault in the smoother (pretend)" >&2
    exit 3 ;;
  *) echo "misbehave.sh: unknown mode $1" >&2; exit 64 ;;
esac
