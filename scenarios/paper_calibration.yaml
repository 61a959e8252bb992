# Static accelerometer calibration of the forearm IMU (the paper, §1): one continuous recording in
# which the forearm sensor is turned through 26 held poses covering the whole sphere of gravity
# directions in its frame (each held 2 s, minimum-jerk moves of 1 s), the paper's uncalibrated
# ADXL345 (presets/paper_raw_accel.yaml: Table 1 raw mean 1.056 g, std 0.094 g) at 25 Hz. The
# harness detects the static intervals on the measured stream, fits the calibration and reports
# raw / corrected / held-out magnitude statistics (docs/calibration.md, "In the harness").
#
# Poses chosen by a throw-away search (MuJoCo forward kinematics of models/arm.xml on a joint grid,
# carrying 0°, the pose nearest each of 26 Fibonacci-sphere directions of "up" in the imu_fore
# frame, ordered nearest-neighbour in joint space). Coverage achieved: every direction on the
# sphere lies within 30.9° of a pose (covering radius), poses are ≥ 35.4° apart, |mean of the 26
# unit directions| = 0.004, scatter matrix diag (0.332, 0.336, 0.332) (isotropic: 1/3 each),
# off-diagonals ≤ 0.006. The comment on each keyframe is "up" in the sensor frame.
name: paper_calibration
description: Forearm IMU turned through 26 static poses over the sphere, paper raw ADXL345, 25 Hz, accelerometer calibration
model: ../models/arm.xml
seed: 1
motion:
  kind: keyframes
  keyframes:
    - {joints_deg: {shoulder_flexion: 30, shoulder_abduction: 0, shoulder_rotation: -20, elbow_flexion: 0, elbow_carrying: 0, forearm_pronation: -15}, move_s: 1.0, hold_s: 3.0}  # up_s = (-0.87, -0.50, 0.04)
    - {joints_deg: {shoulder_flexion: 75, shoulder_abduction: 15, shoulder_rotation: -60, elbow_flexion: 30, elbow_carrying: 0, forearm_pronation: 0}, move_s: 1.0, hold_s: 2.0}  # up_s = (0.05, -0.59, 0.80)
    - {joints_deg: {shoulder_flexion: 75, shoulder_abduction: 45, shoulder_rotation: -40, elbow_flexion: 30, elbow_carrying: 0, forearm_pronation: 60}, move_s: 1.0, hold_s: 2.0}  # up_s = (0.27, -0.00, 0.96)
    - {joints_deg: {shoulder_flexion: 30, shoulder_abduction: -15, shoulder_rotation: -80, elbow_flexion: 75, elbow_carrying: 0, forearm_pronation: 75}, move_s: 1.0, hold_s: 2.0}  # up_s = (-0.35, 0.31, 0.88)
    - {joints_deg: {shoulder_flexion: 75, shoulder_abduction: -30, shoulder_rotation: -60, elbow_flexion: 135, elbow_carrying: 0, forearm_pronation: 30}, move_s: 1.0, hold_s: 2.0}  # up_s = (0.42, 0.54, 0.73)
    - {joints_deg: {shoulder_flexion: 30, shoulder_abduction: 15, shoulder_rotation: -20, elbow_flexion: 135, elbow_carrying: 0, forearm_pronation: 0}, move_s: 1.0, hold_s: 2.0}  # up_s = (0.98, -0.21, -0.04)
    - {joints_deg: {shoulder_flexion: 15, shoulder_abduction: 0, shoulder_rotation: 20, elbow_flexion: 120, elbow_carrying: 0, forearm_pronation: 60}, move_s: 1.0, hold_s: 2.0}  # up_s = (0.69, -0.43, 0.57)
    - {joints_deg: {shoulder_flexion: 0, shoulder_abduction: -15, shoulder_rotation: -40, elbow_flexion: 75, elbow_carrying: 0, forearm_pronation: 15}, move_s: 1.0, hold_s: 2.0}  # up_s = (-0.41, -0.81, 0.42)
    - {joints_deg: {shoulder_flexion: 0, shoulder_abduction: -30, shoulder_rotation: 0, elbow_flexion: 30, elbow_carrying: 0, forearm_pronation: 30}, move_s: 1.0, hold_s: 2.0}  # up_s = (-0.75, -0.12, 0.65)
    - {joints_deg: {shoulder_flexion: -45, shoulder_abduction: -15, shoulder_rotation: 20, elbow_flexion: 30, elbow_carrying: 0, forearm_pronation: 30}, move_s: 1.0, hold_s: 2.0}  # up_s = (-0.89, 0.36, 0.27)
    - {joints_deg: {shoulder_flexion: -30, shoulder_abduction: 15, shoulder_rotation: 0, elbow_flexion: 15, elbow_carrying: 0, forearm_pronation: 45}, move_s: 1.0, hold_s: 2.0}  # up_s = (-0.94, 0.03, -0.35)
    - {joints_deg: {shoulder_flexion: -45, shoulder_abduction: 60, shoulder_rotation: 60, elbow_flexion: 15, elbow_carrying: 0, forearm_pronation: 30}, move_s: 1.0, hold_s: 2.0}  # up_s = (-0.57, 0.81, -0.12)
    - {joints_deg: {shoulder_flexion: -30, shoulder_abduction: 75, shoulder_rotation: 60, elbow_flexion: 0, elbow_carrying: 0, forearm_pronation: -30}, move_s: 1.0, hold_s: 2.0}  # up_s = (-0.22, 0.84, 0.50)
    - {joints_deg: {shoulder_flexion: -15, shoulder_abduction: 120, shoulder_rotation: 20, elbow_flexion: 45, elbow_carrying: 0, forearm_pronation: -15}, move_s: 1.0, hold_s: 2.0}  # up_s = (-0.03, 0.87, -0.49)
    - {joints_deg: {shoulder_flexion: 30, shoulder_abduction: 105, shoulder_rotation: 40, elbow_flexion: 0, elbow_carrying: 0, forearm_pronation: -15}, move_s: 1.0, hold_s: 2.0}  # up_s = (0.22, 0.40, -0.89)
    - {joints_deg: {shoulder_flexion: 15, shoulder_abduction: 60, shoulder_rotation: 40, elbow_flexion: 15, elbow_carrying: 0, forearm_pronation: -15}, move_s: 1.0, hold_s: 2.0}  # up_s = (-0.55, 0.40, -0.73)
    - {joints_deg: {shoulder_flexion: 60, shoulder_abduction: 15, shoulder_rotation: 40, elbow_flexion: 30, elbow_carrying: 0, forearm_pronation: 30}, move_s: 1.0, hold_s: 2.0}  # up_s = (-0.13, -0.97, -0.20)
    - {joints_deg: {shoulder_flexion: 120, shoulder_abduction: -15, shoulder_rotation: 40, elbow_flexion: 45, elbow_carrying: 0, forearm_pronation: -15}, move_s: 1.0, hold_s: 2.0}  # up_s = (0.75, 0.10, -0.65)
    - {joints_deg: {shoulder_flexion: 120, shoulder_abduction: 30, shoulder_rotation: 60, elbow_flexion: 75, elbow_carrying: 0, forearm_pronation: -45}, move_s: 1.0, hold_s: 2.0}  # up_s = (0.74, 0.62, -0.27)
    - {joints_deg: {shoulder_flexion: 135, shoulder_abduction: 30, shoulder_rotation: 0, elbow_flexion: 120, elbow_carrying: 0, forearm_pronation: 15}, move_s: 1.0, hold_s: 2.0}  # up_s = (0.31, 0.95, 0.11)
    - {joints_deg: {shoulder_flexion: 45, shoulder_abduction: 90, shoulder_rotation: -20, elbow_flexion: 45, elbow_carrying: 0, forearm_pronation: 0}, move_s: 1.0, hold_s: 2.0}  # up_s = (0.64, -0.64, -0.42)
    - {joints_deg: {shoulder_flexion: 0, shoulder_abduction: 75, shoulder_rotation: -20, elbow_flexion: 0, elbow_carrying: 0, forearm_pronation: -15}, move_s: 1.0, hold_s: 2.0}  # up_s = (-0.26, -0.08, -0.96)
    - {joints_deg: {shoulder_flexion: -30, shoulder_abduction: 60, shoulder_rotation: -60, elbow_flexion: 60, elbow_carrying: 0, forearm_pronation: 0}, move_s: 1.0, hold_s: 2.0}  # up_s = (0.13, -0.57, -0.81)
    - {joints_deg: {shoulder_flexion: 0, shoulder_abduction: -15, shoulder_rotation: 40, elbow_flexion: 105, elbow_carrying: 0, forearm_pronation: 0}, move_s: 1.0, hold_s: 2.0}  # up_s = (0.41, -0.89, 0.20)
    - {joints_deg: {shoulder_flexion: -15, shoulder_abduction: 0, shoulder_rotation: 80, elbow_flexion: 60, elbow_carrying: 0, forearm_pronation: -60}, move_s: 1.0, hold_s: 2.0}  # up_s = (-0.52, -0.63, -0.58)
    - {joints_deg: {shoulder_flexion: 165, shoulder_abduction: 15, shoulder_rotation: -60, elbow_flexion: 15, elbow_carrying: 0, forearm_pronation: 0}, move_s: 1.0, hold_s: 2.0}  # up_s = (0.88, 0.33, 0.35)
imu:
  upper: {rate_hz: 25}
  fore:
    rate_hz: 25
    accel: paper_raw_accel
calibration:
  solver: lm
  imu: fore
  folds: 5
  # static detector: a 2 s hold leaves ≈ 2 s − 2 windows after the centred window and the trim
  window_s: 0.4
  acc_noise_mps2: 0.02     # ADXL345 at 25 Hz: ≈ 0.015-0.025 m/s² per axis with quantisation
  min_interval_s: 0.6
# Bounds a little above what this scenario measured (seed 1, lm upper9; docs/calibration.md
# "In the harness"): raw 1.0560 / 0.0936 g (the paper's Table 1 raw: 1.056 / 0.094 g), corrected
# 1.0000 / 0.000228 g, held-out std 0.000363 g against a floor of 0.000399 g (the true K, b),
# ‖CᵀC − C_trueᵀC_true‖_F = 0.00129, ‖b − b_true‖ = 0.00035 g.
expect:
  - {metric: calibration.poses, min: 26, max: 26}
  - {metric: calibration.raw.mean_g, min: 1.050, max: 1.062}
  - {metric: calibration.raw.std_g, min: 0.090, max: 0.097}
  - {metric: calibration.corrected.mean_g, min: 0.999, max: 1.001}
  - {metric: calibration.corrected.std_g, max: 0.0003}
  - {metric: calibration.heldout.std_g, max: 0.00045}
  - {metric: calibration.heldout.failed_folds, max: 0}
  - {metric: calibration.floor_g, max: 0.00045}
  - {metric: calibration.parameter_error.ctc_frobenius, max: 0.0016}
  - {metric: calibration.parameter_error.bias_g, max: 0.00045}
