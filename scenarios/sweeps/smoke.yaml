# A small sweep for the tests (tests/apps/sweep_cli_test.sh, make test-slurm): the paper's square
# with white gyro and accelerometer noise on ideal parts, one lap, 2 × 2 points × 2 repeats, two
# trackers on the very same signals. 8 runs, about a second on two cores.
name: smoke
description: Gyro × accelerometer white noise on the paper's square (1 lap), two trackers
base: ../paper_square.yaml
set:
  motion.laps: 1
  imu.upper.gyro: {noise_density: 0.0}
  imu.fore.gyro: {noise_density: 0.0}
  imu.upper.accel: {noise_density: 0.0}
  imu.fore.accel: {noise_density: 0.0}
axes:
  - name: gyro_noise_radps_rthz
    keys: [imu.upper.gyro.noise_density, imu.fore.gyro.noise_density]
    logspace: {from: 1.0e-4, to: 1.0e-3, num: 2}
  - name: accel_noise_mps2_rthz
    keys: [imu.upper.accel.noise_density, imu.fore.accel.noise_density]
    values: [0.001, 0.004]
mode: grid
repeats: 2
seed: 7
variants:
  - {name: tilt_compensated, tracker: {variant: tilt_compensated}}
  - {name: armsim, tracker: {variant: armsim}}
