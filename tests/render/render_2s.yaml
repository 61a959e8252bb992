# A 2 s elbow flexion for the rendering tests (tests/render/): short, so a 320x240 video of it
# renders in about a second, and slow enough that the tracker with ideal sensors stays within
# ~0.5 cm of the truth (its ghost then covers the true arm to a pixel or two at 320x240). Not under
# scenarios/, so it is not a CTest regression of its own.
name: render_2s
description: Elbow flexion 20-40 deg and back in 1.8 s, upper arm 40 deg forward, ideal sensors
model: ../../models/arm.xml
seed: 1
motion:
  kind: elbow_cycles
  posture_deg: {shoulder_flexion: 40, shoulder_abduction: 10, shoulder_rotation: 0, forearm_pronation: 0}
  flexion_min_deg: 20
  flexion_max_deg: 40
  count: 1
  period_s: 1.8
  hold_start_s: 0.1
  hold_end_s: 0.1
imu:
  upper: {rate_hz: 25}
  fore: {rate_hz: 25}
tracker:
  variant: tilt_compensated
