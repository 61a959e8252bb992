# The paper's square in an indoor field: a steel object under the table (a point dipole of
# 3 A·m², 17 cm below the table top, under the square's far side) adds 10–73 µT to what the forearm
# IMU measures and 2–8 µT to the upper arm's, and the added field changes as the arm moves — the two
# magnetometers no longer see one field. Ideal sensors otherwise, so the figures are the field's
# alone: trackers that trust both magnetometers lose the forearm heading (seed 1: armsim wrist
# 2.27 cm, forearm 4.29°; in the uniform field 0.17 cm, 0.33°).
name: indoor_field
description: The paper's square with a steel object under the table (dipole field), ideal sensors, 25 Hz
model: ../models/arm.xml
seed: 1
motion:
  kind: wrist_path
  path: square
magnetic:
  dipoles:
    - {position_m: [0.45, -0.05, -0.45], moment_Am2: [0, 0, 3]}
imu:
  upper: {rate_hz: 25}
  fore: {rate_hz: 25}
tracker:
  variant: armsim
# bounds: about 1.8× what seed 1 gives today; a tracker robust to the field beats them by far
expect:
  - {metric: position.wrist.rmse_3d_cm, max: 4.1}
  - {metric: orientation.fore.rmse_deg, max: 7.7}
  - {metric: orientation.upper.rmse_deg, max: 0.75}
