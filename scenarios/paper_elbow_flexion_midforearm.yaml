# The paper's elbow flexion with the forearm IMU mid-forearm (0.15 m from the elbow) instead of
# 3 cm before the wrist (Fig. 8 compares the two). Same motion as paper_elbow_flexion.yaml.
name: paper_elbow_flexion_midforearm
description: Elbow flexion 0-90°, 4 slow repetitions, upper arm still, forearm IMU mid-segment, 25 Hz, ideal sensors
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
  fore: {rate_hz: 25, position_m: 0.15}
tracker:
  variant: tilt_compensated
expect:
  - {metric: position.wrist.rmse_3d_cm, max: 0.3}
  - {metric: position.elbow.rmse_3d_cm, max: 0.2}
  - {metric: orientation.upper.rmse_deg, max: 0.3}
  - {metric: orientation.fore.rmse_deg, max: 0.3}
