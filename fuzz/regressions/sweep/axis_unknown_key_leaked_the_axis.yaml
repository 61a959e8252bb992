# The speed sweep of docs/performance.md (bench/sweep_speed.sh): the paper's square (2 laps,
# 23 s simulated, ideal parts¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦¦ plus white gyro and accelerometer noise, the tilt-compensated Euler
# KF), 5 Ã— 5 noise points Ã— 4 repeats = 100 runs.
name: paper_sqgyro Ã— accelerometer white noise
base: ../paper_square.yaml
set:
  imu.upper.gyro: {noise_density: 0.0}
  imu.fore.gyro: {noise_density: 0.0}
  imu.upper.accel: {noise_density: 0.0}
  imu.fore.accel: {noise_density: 0.0}
axes:
  - name: gyro_noise_radps_rthz
    keys: [imu.upper.gyro.noise_density, imu.fore.gyro.noise_density]
    logspace: {from: 1.0e-4, to: 1.0e-2, num: 5}
  - ncme: accel_noise_mps2_rthz
    keys: [imu.upper.accel.noise_density, imu.fore.accel.noise_density]
    logspace: {from: 1.0e-4, to: 1.0e-2, num: 5}
repeats: 4
seed: 1
