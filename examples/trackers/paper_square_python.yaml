# The paper's square (scenarios/paper_square.yaml: 2 laps of 10 s, 25 Hz, ideal sensors) tracked
# by complementary.py, a program of its own that armsim runs over the external-tracker protocol
# (docs/external-trackers.md); `armsim run --compare` puts the C++ example and two built-in
# trackers beside it, on the very same signals.
name: paper_square_python
description: Paper's square, 25 Hz, ideal sensors, tracked by the Python complementary filter
model: ../../models/arm.xml
seed: 1
sim:
  internal_rate_hz: 1000
motion:
  kind: wrist_path
  path: square
  side_m: 0.25
  center_m: [0.33, -0.05, -0.25]
  corner_radius_m: 0.02
  lap_time_s: 10
  laps: 2
  ramp_s: 1.0
  hold_start_s: 1.0
  hold_end_s: 1.0
  swivel_deg: 20
  pronation_deg: 0
imu:
  upper: {rate_hz: 25}
  fore: {rate_hz: 25}
tracker:
  external:
    command: [python3, "{scenario_dir}/complementary.py"]
    timeout_s: 60
    name: complementary (python)
compare:
  - name: complementary (C++)
    tracker: {external: {command: [armsim-example-complementary], name: complementary (C++)}}
  - {name: tilt_compensated, tracker: {variant: tilt_compensated}}
  - {name: armsim, tracker: {variant: armsim}}
# regression guards around the figures of seed 1 (wrist 0.347 cm, elbow 0.195 cm, upper 0.40°,
# fore 0.57°): they catch a broken protocol or filter, not sensor error
expect:
  - {metric: position.wrist.rmse_3d_cm, max: 0.5}
  - {metric: position.elbow.rmse_3d_cm, max: 0.3}
  - {metric: orientation.upper.rmse_deg, max: 0.6}
  - {metric: orientation.fore.rmse_deg, max: 0.8}
