# How good must the accelerometer and the gyro be? Wrist RMSE on the paper's square (the
# "sensor errors" set: the paper's parts, bench-calibrated, 2° random mounting, calibration
# posture) against the white-noise density of both IMUs' accelerometers and gyros, each over two
# decades around the data sheets (ADXL345 ≈ 2.8e-3 m/s²/√Hz, L3G4200D ≈ 5.2e-4 rad/s/√Hz), 5 × 5
# points × 5 seeds, the paper's tracker and ours on the very same signals. Every other error of
# the parts (scale, misalignment, bias, zero-rate level, hard/soft iron, quantisation) stays as
# drawn from the data-sheet tolerances. docs/sweeps.md shows and discusses the result.
#   armsim sweep scenarios/sweeps/acc_gyro_noise.yaml -o out/sweeps/acc_gyro_noise
name: acc_gyro_noise
description: Wrist RMSE against accelerometer × gyro noise density, paper tracker vs armsim
base: ../paper_square_sensor_errors.yaml
set:
  imu.upper.accel: {preset: adxl345}
  imu.fore.accel: {preset: adxl345}
  imu.upper.gyro: {preset: l3g4200d}
  imu.fore.gyro: {preset: l3g4200d}
axes:
  - name: accel_noise_mps2_rthz
    keys: [imu.upper.accel.noise_density, imu.fore.accel.noise_density]
    logspace: {from: 3.0e-4, to: 3.0e-2, num: 5}
  - name: gyro_noise_radps_rthz
    keys: [imu.upper.gyro.noise_density, imu.fore.gyro.noise_density]
    logspace: {from: 5.0e-5, to: 5.0e-3, num: 5}
mode: grid
repeats: 5
seed: 2026
variants:
  - {name: paper, tracker: {variant: paper}}
  - {name: armsim, tracker: {variant: armsim, alignment: posture}}
plot:
  metrics: [position.wrist.rmse_3d_cm, position.elbow.rmse_3d_cm, orientation.upper.rmse_deg, orientation.fore.rmse_deg]
  band: iqr
  log_y: true
