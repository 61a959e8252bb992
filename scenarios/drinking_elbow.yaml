# A real person's elbow while drinking (data/drinking_elbow_adl001_dr1.csv: UE_ADL database,
# subject ADL001, right arm, Vicon at 100 Hz, MIT licence): grasp a cup, bring it to the mouth,
# drink, put it back, played twice at its own speed from rest. The file gives the elbow only; the
# shoulder holds a posture (30° forward) and the forearm stays palm-down. Wide-range parts
# (ADXL345 ±8 g, L3G4200D ±2000 °/s), as for any motion faster than the paper's square, each
# calibrated on the bench first; 100 Hz.
name: drinking_elbow
description: Real drinking-task elbow flexion (UE_ADL ADL001 DR1) twice, shoulder still, wide-range paper parts, 100 Hz
model: ../models/arm.xml
seed: 1
motion:
  kind: joint_angles
  file: data/drinking_elbow_adl001_dr1.csv
  format: armsim
  posture_deg: {shoulder_flexion: 30}
  repeat: 2
  rest_s: 1.0
imu:
  upper: {rate_hz: 100, accel: adxl345_8g, gyro: l3g4200d_2000dps, mag: hmc5883l, bench_calibration: true}
  fore: {rate_hz: 100, accel: adxl345_8g, gyro: l3g4200d_2000dps, mag: hmc5883l, bench_calibration: true}
tracker:
  variant: tilt_compensated
# bounds: about 1.8× what seed 1 gives today (wrist 0.56 cm, elbow 0.38 cm, 0.77° / 0.61°), and
# no part may clip the motion
expect:
  - {metric: position.wrist.rmse_3d_cm, max: 1.0}
  - {metric: position.elbow.rmse_3d_cm, max: 0.7}
  - {metric: orientation.upper.rmse_deg, max: 1.4}
  - {metric: orientation.fore.rmse_deg, max: 1.4}
  - {metric: imu.fore.saturated_fraction.gyro, max: 0}
  - {metric: imu.fore.saturated_fraction.accel, max: 0}
