# The paper's square at 200 Hz output instead of 25 Hz: ideal sensors; the residual error is
# the accelerometer seeing the arm's linear acceleration (docs/results.md); wrist within 1 mm.
name: paper_square_200hz
description: Paper's square on the table, 2 laps of 10 s, 200 Hz, ideal sensors
model: ../models/arm.xml
seed: 1
sim:
  internal_rate_hz: 1000
motion:
  kind: wrist_path
  path: square
  side_m: 0.25
  center_m: [0.33, -0.05, -0.25]   # person frame: forward, left, up from the shoulder
  corner_radius_m: 0.02
  lap_time_s: 10
  laps: 2
  ramp_s: 1.0
  hold_start_s: 1.0
  hold_end_s: 1.0
  swivel_deg: 20
  pronation_deg: 0
imu:
  upper: {rate_hz: 200}
  fore: {rate_hz: 200}
tracker:
  variant: tilt_compensated
expect:
  - {metric: position.wrist.rmse_3d_cm, max: 0.1}
  - {metric: position.elbow.rmse_3d_cm, max: 0.2}
  - {metric: orientation.upper.rmse_deg, max: 0.3}
  - {metric: orientation.fore.rmse_deg, max: 0.3}
