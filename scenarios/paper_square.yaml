# The paper's square (§5, Table 2): the hand traces a 25 cm × 25 cm square on the table at constant
# speed, 10 s a lap, 2 laps, both IMUs sampled at 25 Hz. Ideal sensors: the chain must be almost
# exact, so the expectations below are tight; they catch bugs, not sensor error.
name: paper_square
description: Paper's square on the table, 2 laps of 10 s, 25 Hz, ideal sensors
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
  upper: {rate_hz: 25}
  fore: {rate_hz: 25}
tracker:
  variant: tilt_compensated
expect:
  - {metric: position.wrist.rmse_3d_cm, max: 0.3}
  - {metric: position.elbow.rmse_3d_cm, max: 0.2}
  - {metric: orientation.upper.rmse_deg, max: 0.3}
  - {metric: orientation.fore.rmse_deg, max: 0.3}
