# A short wrist path for the rendering tests: one 20 cm square in 2 s (a target path to draw).
name: render_square
description: One 20 cm square lap in 2 s, ideal sensors
model: ../../models/arm.xml
seed: 1
motion:
  kind: wrist_path
  path: square
  side_m: 0.20
  center_m: [0.33, -0.05, -0.25]
  corner_radius_m: 0.02
  lap_time_s: 2
  laps: 1
  ramp_s: 0.3
  hold_start_s: 0.1
  hold_end_s: 0.1
  swivel_deg: 20
imu:
  upper: {rate_hz: 25}
  fore: {rate_hz: 25}
tracker:
  variant: tilt_compensated
