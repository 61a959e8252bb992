name: seq
motion:
  kind: sequence
  rest_s: 0.5
  move_s: 1.0
  parts:
    - {kind: elbow_cycles, count: 1, period_s: 1.0}
    - {kind: keyframes, keyframes: [{joints_deg: {shoulder_flexion: 40}}, {joints_deg: {elbow_flexion: 30}, move_s: 0.5}]}
magnetic:
  dipoles:
    - {position_m: [0.4, -0.1, -0.3], moment_Am2: [0, 0, 2]}
  gradient_uT_per_m: [[1, 0, 0], [0, -1, 0], [0, 0, 0]]
imu:
  fore: {mounting_random_deg: 180, soft_tissue: foam}
