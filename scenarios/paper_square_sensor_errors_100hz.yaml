# Error set "sensor errors": the paper's square with the paper's parts on both IMUs
# (ADXL345, L3G4200D, HMC5883L at their data-sheet tolerances, each unit its own draw from the
# seed), each unit bench-calibrated before it is strapped on (accelerometer and magnetometer;
# docs/calibration.md, "Bench calibration"), and each sensor mounted 2° off its segment about a
# random axis. The recording starts with the calibration posture (arm hanging, then forward, palm
# down, each pose held 4 s as in paper_square_full.yaml) from which the tracker estimates the
# mounting. The gyro's zero-rate level (up to ±10 °/s) is left to the filter's bias estimation.
# 100 Hz.
name: paper_square_sensor_errors_100hz
description: Paper's square, 100 Hz, paper parts bench-calibrated, 2° random mounting, armsim tracker
model: ../models/arm.xml
seed: 1
motion:
  kind: wrist_path
  path: square
  side_m: 0.25
  center_m: [0.33, -0.05, -0.25]
  corner_radius_m: 0.02
  lap_time_s: 10
  laps: 2
  ramp_s: 1.0
  hold_start_s: 1.0
  hold_end_s: 1.0
  swivel_deg: 20
  pronation_deg: 0
  calibration_posture: {hang_s: 4, reference_s: 4}
imu:
  upper: {rate_hz: 100, accel: adxl345, gyro: l3g4200d, mag: hmc5883l, mounting_random_deg: 2, bench_calibration: {gyro: false}}
  fore: {rate_hz: 100, accel: adxl345, gyro: l3g4200d, mag: hmc5883l, mounting_random_deg: 2, bench_calibration: {gyro: false}}
tracker:
  variant: armsim
  alignment: posture
compare:
  - {name: paper, tracker: {variant: paper}}
  - {name: tilt_compensated, tracker: {variant: tilt_compensated}}
  - {name: armsim, tracker: {variant: armsim, alignment: posture}}
  - {name: armsim without alignment, tracker: {variant: armsim}}
  - {name: armsim without bias estimation, tracker: {variant: armsim, alignment: posture, quat: {estimate_gyro_bias: false}}}
  - {name: armsim with warm start, tracker: {variant: armsim, alignment: posture, warm_start_s: 5}}
  - {name: armsim without smoothing, tracker: {variant: armsim, alignment: posture, smoothing_s: 0}}
  - {name: armsim acc low-pass 1 s, tracker: {variant: armsim, alignment: posture, quat: {acc_lp_tau_s: 1}}}
  - {name: armsim constraints none, tracker: {variant: armsim, alignment: posture, constraints: {mode: none}}}
  - {name: armsim constraints reject, tracker: {variant: armsim, alignment: posture, constraints: {mode: reject}}}
  - {name: armsim constraints pseudo_measurement, tracker: {variant: armsim, alignment: posture, constraints: {mode: pseudo_measurement}}}
  - {name: "armsim pseudo_measurement, acc 1 s, unsmoothed", tracker: {variant: armsim, alignment: posture, smoothing_s: 0, constraints: {mode: pseudo_measurement}, quat: {acc_lp_tau_s: 1, mag_ref_settle_s: 0}}}
# Bounds (docs/accuracy.md): wrist ≤ 0.4 cm and elbow ≤ 0.3 cm on every one of 10 seeds: met.
# `armsim run --seeds 10`: wrist median 0.146, worst 0.181 cm; elbow 0.083 / 0.100 cm; seed 1
# 0.133 / 0.080 (docs/accuracy.md).
expect:
  - {metric: position.wrist.rmse_3d_cm, max: 0.4}
  - {metric: position.elbow.rmse_3d_cm, max: 0.3}
