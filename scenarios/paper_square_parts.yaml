# The paper's square with the paper's parts on both IMUs: ADXL345, L3G4200D and HMC5883L, each
# unit drawing its own data-sheet tolerances from the seed, uncalibrated, the paper's 25 Hz.
# This is the honest baseline of the paper's pipeline without calibration and bias estimation:
# the L3G4200D's zero-rate level (up to ±10 °/s) alone ruins it. The bounds are regression guards
# around the figures of seed 1.
name: paper_square_parts
description: Paper's square, 2 laps of 10 s, 25 Hz, the paper's parts (uncalibrated)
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
  upper: {rate_hz: 25, accel: adxl345, gyro: l3g4200d, mag: hmc5883l}
  fore: {rate_hz: 25, accel: adxl345, gyro: l3g4200d, mag: hmc5883l}
tracker:
  variant: tilt_compensated
expect:
  - {metric: position.wrist.rmse_3d_cm, max: 45}
  - {metric: position.elbow.rmse_3d_cm, max: 38}
  - {metric: orientation.upper.rmse_deg, max: 95}
  - {metric: orientation.fore.rmse_deg, max: 105}
