# Error set "full": the "sensor errors" set (paper_square_sensor_errors.yaml) plus soft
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
# down, each pose held 4 s) from which the tracker estimates the mounting.
# The holds are 4 s, not the default 2 s, because of the laxity: the carrying hinge's wander
# during a 2 s hanging hold is in the forearm's mounting estimate. 20 more seeds (11–30) at 100 Hz
# show it: wrist worst 0.926 cm with 2 s holds, 0.649 cm with 4 s (docs/accuracy.md). The
# gyro's zero-rate level (up to ±10 °/s) is left to the filter's bias estimation. 25 Hz.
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
  calibration_posture: {hang_s: 4, reference_s: 4}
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
  - {name: armsim with warm start, tracker: {variant: armsim, alignment: posture, warm_start_s: 5}}
  - {name: armsim without smoothing, tracker: {variant: armsim, alignment: posture, smoothing_s: 0}}
  - {name: armsim acc low-pass 1 s, tracker: {variant: armsim, alignment: posture, quat: {acc_lp_tau_s: 1}}}
  - {name: armsim constraints none, tracker: {variant: armsim, alignment: posture, constraints: {mode: none}}}
  - {name: armsim constraints reject, tracker: {variant: armsim, alignment: posture, constraints: {mode: reject}}}
  - {name: armsim constraints pseudo_measurement, tracker: {variant: armsim, alignment: posture, constraints: {mode: pseudo_measurement}}}
  - {name: "armsim pseudo_measurement, acc 1 s, unsmoothed", tracker: {variant: armsim, alignment: posture, smoothing_s: 0, constraints: {mode: pseudo_measurement}, quat: {acc_lp_tau_s: 1, mag_ref_settle_s: 0}}}
# Bounds (docs/accuracy.md): wrist ≤ 0.85 cm and elbow ≤ 0.6 cm on every one of 10 seeds: met.
# `armsim run --seeds 10`: wrist median 0.586, worst 0.644 cm; elbow 0.434 / 0.565 cm (with 2 s
# holds: 0.643 / 0.776 and 0.449 / 0.522 cm).
# Most of what is left is the skin itself: a sensor followed perfectly still carries the upper
# arm's 1° RMS about each cross axis to the elbow (0.74 cm at 0.3 m), which only the smoothing
# takes down (docs/accuracy.md, "full").
expect:
  - {metric: position.wrist.rmse_3d_cm, max: 0.85}
  - {metric: position.elbow.rmse_3d_cm, max: 0.6}
