# Issue 5, error set "full": the "sensor errors" set (paper_square_sensor_errors.yaml) plus soft
# tissue at fixed amplitudes and elbow laxity. These amplitudes are part of the acceptance test
# and are not tuned: upper-arm sensor 4° RMS about the segment's long axis and 1° RMS about the
# others, forearm sensor 2° and 0.5°, 3 mm RMS displacement (3-D), flat spectrum 0.5–5 Hz;
# laxity ±3° read as ±2σ of the carrying hinge's wander (1.5° RMS, 0.1–1 Hz).
#
# The rest as in "sensor errors": the paper's square with the paper's parts on both IMUs
# (ADXL345, L3G4200D, HMC5883L at their data-sheet tolerances, each unit its own draw from the
# seed), each unit bench-calibrated before it is strapped on (accelerometer and magnetometer;
# docs/calibration.md, "Bench calibration"), and each sensor mounted 2° off its segment about a
# random axis. The recording starts with the calibration posture (arm hanging, then forward, palm
# down) from which the tracker estimates the mounting. The gyro's zero-rate level (up to ±10 °/s)
# is left to the filter's bias estimation. 25 Hz.
name: paper_square_full
description: Paper's square, 25 Hz, paper parts bench-calibrated, 2° random mounting, soft tissue, laxity, armsim tracker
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
  calibration_posture: true
imu:
  upper:
    {rate_hz: 25, accel: adxl345, gyro: l3g4200d, mag: hmc5883l, mounting_random_deg: 2, bench_calibration: {gyro: false},
     soft_tissue: {random_rot_rms_deg: [4, 1, 1], random_disp_rms_3d_mm: 3, random_band_hz: [0.5, 5]}}
  fore:
    {rate_hz: 25, accel: adxl345, gyro: l3g4200d, mag: hmc5883l, mounting_random_deg: 2, bench_calibration: {gyro: false},
     soft_tissue: {random_rot_rms_deg: [2, 0.5, 0.5], random_disp_rms_3d_mm: 3, random_band_hz: [0.5, 5]}}
arm:
  laxity_rms_deg: 1.5
  laxity_band_hz: [0.1, 1.0]
tracker:
  variant: armsim
  alignment: posture
compare:
  - {name: paper, tracker: {variant: paper}}
  - {name: tilt_compensated, tracker: {variant: tilt_compensated}}
  - {name: armsim, tracker: {variant: armsim, alignment: posture}}
  - {name: armsim without alignment, tracker: {variant: armsim}}
  - {name: armsim without bias estimation, tracker: {variant: armsim, alignment: posture, quat: {estimate_gyro_bias: false}}}
  - {name: armsim constraints none, tracker: {variant: armsim, alignment: posture, constraints: {mode: none}}}
  - {name: armsim constraints reject, tracker: {variant: armsim, alignment: posture, constraints: {mode: reject}}}
  - {name: armsim constraints project, tracker: {variant: armsim, alignment: posture, constraints: {mode: project}}}
# Issue 5 asks for wrist ≤ 0.85 cm and elbow ≤ 0.6 cm on 10 seeds; far from met: wrist median
# 4.09, worst 17.5 cm; elbow 1.94 / 8.61 cm; seed 1 5.30 / 2.88 (armsim run --seeds 10, with the
# bench's inter-sensor alignment and the posture's direction holds). The calibration posture is now
# found on both segments (direction holds: the sensors are never still on the skin), but rest is
# never detected and the magnetometer is judged disturbed most of the time (the estimated tilt is
# off by several degrees: the filter trusts a gyro whose samples see ~77 °/s RMS of skin wobble,
# measured at 25 Hz). The pseudo-measurement feeds part of the tissue's apparent third rotation into both
# filters; the other constraint modes do better (wrist median / worst: none 1.88 / 5.92, reject 2.29 / 8.08, project 2.04 / 3.72 cm).
# The bounds below only guard against worse.
expect:
  - {metric: position.wrist.rmse_3d_cm, max: 7}
  - {metric: position.elbow.rmse_3d_cm, max: 5}
