#!/bin/sh
# A protocol-correct external tracker that tracks nothing: every upper-arm sample is answered
# with the identity for both segments (tests, and the protocol's overhead in docs/performance.md).
exec awk -F, 'BEGIN { print "t_s,q_world_upper_w,q_world_upper_x,q_world_upper_y,q_world_upper_z,q_world_fore_w,q_world_fore_x,q_world_fore_y,q_world_fore_z" }
  $1 == "upper" { print $2 ",1,0,0,0,1,0,0,0" }'
