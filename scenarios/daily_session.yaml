# A short "session" of everyday arm motion in one scenario (motion.kind: sequence): the
# calibration posture, a real drinking movement's elbow (data/drinking_elbow_adl001_dr1.csv, UE_ADL
# database, MIT licence) with the upper arm 30° forward, a reach forward and up to a shelf and
# back, one lap of the paper's square, and elbow cycles with the arm raised. Every part starts and
# ends at rest; between parts the arm rests 1 s and moves 1.5 s onto the next part's start.
# Wide-range paper parts calibrated on the bench, 100 Hz, the armsim tracker.
name: daily_session
description: Calibration posture, real drinking elbow, reach to a shelf, one square lap, elbow cycles; wide-range paper parts, 100 Hz
model: ../models/arm.xml
seed: 1
motion:
  kind: sequence
  calibration_posture: true
  rest_s: 1.0
  move_s: 1.5
  parts:
    - kind: joint_angles
      file: data/drinking_elbow_adl001_dr1.csv
      posture_deg: {shoulder_flexion: 30}
    - kind: keyframes
      keyframes:
        - {joints_deg: {shoulder_flexion: 30, elbow_flexion: 80}}
        - {joints_deg: {shoulder_flexion: 110, shoulder_abduction: 10, elbow_flexion: 20}, move_s: 1.2, hold_s: 0.5}
        - {joints_deg: {shoulder_flexion: 30, shoulder_abduction: 0, elbow_flexion: 80}, move_s: 1.2, hold_s: 0.5}
    - {kind: wrist_path, laps: 1, hold_start_s: 0.5, hold_end_s: 0.5}
    - kind: elbow_cycles
      posture_deg: {shoulder_flexion: 70, shoulder_abduction: 20}
      flexion_min_deg: 10
      flexion_max_deg: 120
      count: 3
      period_s: 2.0
imu:
  upper: {rate_hz: 100, accel: adxl345_8g, gyro: l3g4200d_2000dps, mag: hmc5883l, bench_calibration: true}
  fore: {rate_hz: 100, accel: adxl345_8g, gyro: l3g4200d_2000dps, mag: hmc5883l, bench_calibration: true}
tracker:
  variant: armsim
# bounds: about 1.8× what seed 1 gives today (wrist 0.77 cm, elbow 0.38 cm, 0.75° / 1.17°), and
# no part may clip the motion
expect:
  - {metric: position.wrist.rmse_3d_cm, max: 1.4}
  - {metric: position.elbow.rmse_3d_cm, max: 0.7}
  - {metric: orientation.upper.rmse_deg, max: 1.4}
  - {metric: orientation.fore.rmse_deg, max: 2.1}
  - {metric: imu.upper.saturated_fraction.gyro, max: 0}
  - {metric: imu.fore.saturated_fraction.gyro, max: 0}
  - {metric: imu.fore.saturated_fraction.accel, max: 0}
