# A steel object near the forearm for 10 s in the middle of the paper's square. The
# forearm magnetometer reads an extra 20 µT (about 40 % of the Earth's field, turned away from it)
# from t = 20 s to 30 s with 1 s ramps at both ends; the upper-arm sensor is undisturbed. The
# tracker must notice (field norm and dip against its learned reference), hold the forearm's
# heading on the gyro, and take the magnetometer back once the field is clean again. Sensors as in
# paper_square_sensor_errors.yaml; 4 laps of 10 s after the calibration posture (7 s).
name: magnetic_disturbance
description: Paper's square, 4 laps, 25 Hz, paper parts, 20 µT disturbance at the forearm for 10 s
model: ../models/arm.xml
seed: 1
motion:
  kind: wrist_path
  path: square
  side_m: 0.25
  center_m: [0.33, -0.05, -0.25]
  corner_radius_m: 0.02
  lap_time_s: 10
  laps: 4
  ramp_s: 1.0
  hold_start_s: 1.0
  hold_end_s: 1.0
  swivel_deg: 20
  pronation_deg: 0
  calibration_posture: true
imu:
  upper: {rate_hz: 25, accel: adxl345, gyro: l3g4200d, mag: hmc5883l, mounting_random_deg: 2, bench_calibration: {gyro: false}}
  fore:
    rate_hz: 25
    accel: adxl345
    gyro: l3g4200d
    mag:
      preset: hmc5883l
      disturbances:
        - {start_s: 20, end_s: 30, ramp_s: 1, field: [12, -14, 8]}
    mounting_random_deg: 2
    bench_calibration: {gyro: false}
tracker:
  variant: armsim
  alignment: posture
compare:
  - {name: paper, tracker: {variant: paper}}
  - {name: armsim, tracker: {variant: armsim, alignment: posture}}
  - {name: armsim without disturbance rejection, tracker: {variant: armsim, alignment: posture, quat: {mag_norm_tol: 0.99, mag_dip_tol_deg: 89}}}
# Bounds: wrist ≤ 1.5 cm — met on all 10 seeds (median 0.151, worst 0.197 cm) — and the heading
# error back under 2° within 5 s after the disturbance: met on all 10 seeds (recovery_s 0 s: the
# heading error stays under 0.71° throughout). Without disturbance rejection: wrist median 4.7 cm.
expect:
  - {metric: position.wrist.rmse_3d_cm, max: 0.6}
  - {metric: magnetic.fore.recovery_s, max: 5}
