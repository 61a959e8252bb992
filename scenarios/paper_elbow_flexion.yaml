# The paper's elbow flexion/extension (§5, Fig. 8): about 0 → 90°, slow, 4 repetitions, upper arm
# still. The upper arm hangs 30° forward of vertical (exactly vertical would put the upper-arm
# sensor at pitch −90°, the Euler filter's gimbal lock). Ideal sensors, 25 Hz.
name: paper_elbow_flexion
description: Elbow flexion 0-90°, 4 slow repetitions, upper arm still, 25 Hz, ideal sensors
model: ../models/arm.xml
seed: 1
motion:
  kind: elbow_cycles
  posture_deg: {shoulder_flexion: 30, shoulder_abduction: 0, shoulder_rotation: 0, forearm_pronation: 0}
  flexion_min_deg: 0
  flexion_max_deg: 90
  count: 4
  period_s: 6
  hold_start_s: 1.0
  hold_end_s: 1.0
imu:
  upper: {rate_hz: 25}
  fore: {rate_hz: 25}
tracker:
  variant: tilt_compensated
expect:
  - {metric: position.wrist.rmse_3d_cm, max: 0.3}
  - {metric: position.elbow.rmse_3d_cm, max: 0.2}
  - {metric: orientation.upper.rmse_deg, max: 0.3}
  - {metric: orientation.fore.rmse_deg, max: 0.3}
