# The two example trackers and a built-in one over gyro white noise on the paper's square (one
# lap): an external tracker is a sweep variant like any other, on the very same signals.
# 3 noise levels × 3 trackers × 2 repeats.
name: external_noise
description: Gyro white noise on the paper's square (1 lap), the example trackers beside tilt_compensated
base: ../paper_square_python.yaml
set:
  motion.laps: 1
  imu.upper.gyro: {noise_density: 0.0}
  imu.fore.gyro: {noise_density: 0.0}
axes:
  - name: gyro_noise_radps_rthz
    keys: [imu.upper.gyro.noise_density, imu.fore.gyro.noise_density]
    logspace: {from: 1.0e-4, to: 1.0e-2, num: 3}
mode: grid
repeats: 2
seed: 7
variants:
  - {name: complementary (python), tracker: {external: {command: [python3, "{scenario_dir}/complementary.py"], name: complementary (python)}}}
  - {name: complementary (C++), tracker: {external: {command: [armsim-example-complementary], name: complementary (C++)}}}
  - {name: tilt_compensated, tracker: {variant: tilt_compensated}}
