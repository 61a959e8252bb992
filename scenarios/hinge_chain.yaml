# A two-segment hinge chain (models/hinge_chain.xml: two 0.20 m links, one hinge that bends both
# ways) moved by hand, as in the chain recordings of the inertial-sensor literature: the hinge
# swings through ±90° while the first link turns about its base. The sensors sit on foam pads
# (the `foam` soft-tissue preset), at 40 Hz, with the wide-range paper parts calibrated on the
# bench; the trackers are told the link lengths. orientation.relative is the joint's
# relative-orientation error, the figure chain papers report (seed 1: tilt_compensated 6.6° mean).
# Sensors mounted at unknown orientations, as on the real rigs (`--set
# imu.upper.mounting_random_deg=180 --set imu.fore.mounting_random_deg=180`), break both built-in
# trackers: 94–146° over seeds 1–3, since they take each sensor's frame for its segment's.
name: hinge_chain
description: Two-segment hinge chain moved by hand, sensors on foam, 40 Hz
model: ../models/hinge_chain.xml
seed: 1
motion:
  kind: keyframes
  keyframes:
    - {joints_deg: {shoulder_flexion: 40, elbow_flexion: 0}, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 80, shoulder_abduction: 30, elbow_flexion: 90}, move_s: 1.2, hold_s: 0.3}
    - {joints_deg: {shoulder_flexion: 20, shoulder_abduction: -20, shoulder_rotation: 60, elbow_flexion: -90}, move_s: 1.5, hold_s: 0.3}
    - {joints_deg: {shoulder_flexion: 110, shoulder_abduction: 10, shoulder_rotation: -40, elbow_flexion: 45}, move_s: 1.5, hold_s: 0.3}
    - {joints_deg: {shoulder_flexion: 60, shoulder_abduction: 40, shoulder_rotation: 20, elbow_flexion: -60}, move_s: 1.2, hold_s: 0.3}
    - {joints_deg: {shoulder_flexion: 40, shoulder_abduction: 0, shoulder_rotation: 0, elbow_flexion: 0}, move_s: 1.5, hold_s: 1.0}
imu:
  upper: {rate_hz: 40, accel: adxl345_8g, gyro: l3g4200d_2000dps, mag: hmc5883l, bench_calibration: true, soft_tissue: foam}
  fore: {rate_hz: 40, accel: adxl345_8g, gyro: l3g4200d_2000dps, mag: hmc5883l, bench_calibration: true, soft_tissue: foam}
tracker: {variant: tilt_compensated, upper_length_m: 0.2, fore_length_m: 0.2}
compare:
  - {name: armsim, tracker: {variant: armsim, upper_length_m: 0.2, fore_length_m: 0.2}}
# bounds: about 1.8× what seed 1 gives today (relative 6.6° mean, 7.2° RMS; wrist 2.7 cm), and no
# part may clip the motion
expect:
  - {metric: orientation.relative.mean_abs_deg, max: 12}
  - {metric: orientation.relative.rmse_deg, max: 13}
  - {metric: position.wrist.rmse_3d_cm, max: 5}
  - {metric: imu.fore.saturated_fraction.gyro, max: 0}
  - {metric: imu.fore.saturated_fraction.accel, max: 0}
