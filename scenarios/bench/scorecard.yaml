# The scorecard: every tracker on every motion family under every error set, on the very same
# signals per cell, 3 seeds each. Motions: the paper's slow square (the motion the built-in
# trackers were tuned on), a real drinking movement's elbow (UE_ADL ADL001, a development-set
# subject), fast reaches to a shelf (keyframes), and a daily-activity session (the sequence).
# Error sets: ideal parts; the wide-range paper parts with the harness's error models, bench
# calibrated ("parts"); the same on foam mounts ("parts_foam"). Rooms: a uniform field, or a
# steel object under the table. `armsim sweep scenarios/bench/scorecard.yaml -o out/scorecard` runs it
# (docs/benchmark.md: the table, how to read it, and what fails).
name: scorecard
description: Trackers × motion families × error sets × rooms (3 seeds each)
base: ../drinking_elbow.yaml
set:
  expect: []
  imu.upper.rate_hz: 100
  imu.fore.rate_hz: 100
axes:
  - name: motion
    key: motion
    labels: [square, drinking, reaches, session]
    values:
      - {kind: wrist_path, path: square}
      - {kind: joint_angles, file: data/drinking_elbow_adl001_dr1.csv, posture_deg: {shoulder_flexion: 30}, repeat: 2}
      - kind: keyframes
        keyframes:
          - {joints_deg: {shoulder_flexion: 20, elbow_flexion: 90}}
          - {joints_deg: {shoulder_flexion: 120, shoulder_abduction: 20, elbow_flexion: 10}, move_s: 0.6, hold_s: 0.3}
          - {joints_deg: {shoulder_flexion: 20, shoulder_abduction: 0, elbow_flexion: 90}, move_s: 0.6, hold_s: 0.5}
          - {joints_deg: {shoulder_flexion: 90, shoulder_abduction: -30, elbow_flexion: 30, forearm_pronation: 60}, move_s: 0.5, hold_s: 0.3}
          - {joints_deg: {shoulder_flexion: 20, shoulder_abduction: 0, elbow_flexion: 90, forearm_pronation: 0}, move_s: 0.5, hold_s: 0.5}
      - kind: sequence
        parts:
          - {kind: joint_angles, file: data/drinking_elbow_adl001_dr1.csv, posture_deg: {shoulder_flexion: 30}}
          - {kind: wrist_path, laps: 1, hold_start_s: 0.5, hold_end_s: 0.5}
          - {kind: elbow_cycles, posture_deg: {shoulder_flexion: 70, shoulder_abduction: 20}, flexion_min_deg: 10, flexion_max_deg: 120, count: 3, period_s: 2.0}
  - name: errors
    keys: [imu.upper, imu.fore]
    labels: [ideal, parts, parts_foam]
    values:
      - {rate_hz: 100}
      - {rate_hz: 100, accel: adxl345_8g, gyro: l3g4200d_2000dps, mag: hmc5883l, bench_calibration: true}
      - {rate_hz: 100, accel: adxl345_8g, gyro: l3g4200d_2000dps, mag: hmc5883l, bench_calibration: true, soft_tissue: foam}
  - name: room
    key: magnetic
    labels: [uniform, steel_under_table]
    values:
      - {}
      - {dipoles: [{position_m: [0.45, -0.05, -0.45], moment_Am2: [0, 0, 3]}]}
mode: grid
repeats: 3
seed: 2026
variants:
  - {name: armsim, tracker: {variant: armsim}}
  - {name: tilt_compensated, tracker: {variant: tilt_compensated}}
  - {name: paper, tracker: {variant: paper}}
plot: {metrics: [position.wrist.rmse_3d_cm, orientation.fore.rmse_deg], band: iqr, log_y: true}
