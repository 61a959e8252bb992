# Ten minutes of everyday reaching with rests, for orientation drift. From a relaxed rest
# pose (arm down, elbow slightly bent) the arm reaches 75 times to targets spread over the front
# work space (shoulder flexion 30–120°, abduction −10–60°, rotation ±30°, elbow 10–110°, pronation
# −40–60°), holds 0.5–1.5 s, and returns to rest for 2–6 s. Targets and timings were drawn once by
# a throw-away script (Python random.seed(20261215)) and are fixed here. Sensors as in
# paper_square_sensor_errors.yaml (paper parts, bench-calibrated, 2° random mounting), 25 Hz.
# orientation.*.drift_deg_per_min is the least-squares slope of the orientation error over the run.
name: long_reaching
description: 10 min of reaching with rests, 25 Hz, paper parts bench-calibrated, armsim tracker
model: ../models/arm.xml
seed: 1
motion:
  kind: keyframes
  calibration_posture: true
  keyframes:
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.0, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 85, shoulder_abduction: -5, shoulder_rotation: 5, elbow_flexion: 50, elbow_carrying: 0, forearm_pronation: 40}, move_s: 1.8, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 65, shoulder_abduction: 55, shoulder_rotation: -25, elbow_flexion: 95, elbow_carrying: 0, forearm_pronation: 0}, move_s: 1.2, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 2.0}
    - {joints_deg: {shoulder_flexion: 65, shoulder_abduction: 45, shoulder_rotation: 10, elbow_flexion: 25, elbow_carrying: 0, forearm_pronation: 60}, move_s: 2.0, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 100, shoulder_abduction: 15, shoulder_rotation: 30, elbow_flexion: 55, elbow_carrying: 0, forearm_pronation: -30}, move_s: 1.2, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 70, shoulder_abduction: 45, shoulder_rotation: 5, elbow_flexion: 70, elbow_carrying: 0, forearm_pronation: -20}, move_s: 2.0, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 6.0}
    - {joints_deg: {shoulder_flexion: 115, shoulder_abduction: 5, shoulder_rotation: 10, elbow_flexion: 45, elbow_carrying: 0, forearm_pronation: 60}, move_s: 1.5, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 2.0}
    - {joints_deg: {shoulder_flexion: 95, shoulder_abduction: 25, shoulder_rotation: 5, elbow_flexion: 25, elbow_carrying: 0, forearm_pronation: 35}, move_s: 1.2, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 70, shoulder_abduction: 45, shoulder_rotation: -30, elbow_flexion: 50, elbow_carrying: 0, forearm_pronation: -30}, move_s: 2.0, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 2.0}
    - {joints_deg: {shoulder_flexion: 95, shoulder_abduction: 0, shoulder_rotation: -30, elbow_flexion: 75, elbow_carrying: 0, forearm_pronation: 55}, move_s: 1.8, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 6.0}
    - {joints_deg: {shoulder_flexion: 75, shoulder_abduction: 15, shoulder_rotation: -15, elbow_flexion: 55, elbow_carrying: 0, forearm_pronation: -30}, move_s: 2.0, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 50, shoulder_abduction: 40, shoulder_rotation: 10, elbow_flexion: 80, elbow_carrying: 0, forearm_pronation: 25}, move_s: 1.8, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 2.0}
    - {joints_deg: {shoulder_flexion: 55, shoulder_abduction: 20, shoulder_rotation: 15, elbow_flexion: 10, elbow_carrying: 0, forearm_pronation: 25}, move_s: 1.2, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 65, shoulder_abduction: 25, shoulder_rotation: 15, elbow_flexion: 35, elbow_carrying: 0, forearm_pronation: 20}, move_s: 1.8, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 2.0}
    - {joints_deg: {shoulder_flexion: 40, shoulder_abduction: 20, shoulder_rotation: -20, elbow_flexion: 100, elbow_carrying: 0, forearm_pronation: 15}, move_s: 1.2, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 90, shoulder_abduction: 30, shoulder_rotation: 30, elbow_flexion: 75, elbow_carrying: 0, forearm_pronation: 60}, move_s: 2.0, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 85, shoulder_abduction: 25, shoulder_rotation: -30, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 40}, move_s: 1.5, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 2.0}
    - {joints_deg: {shoulder_flexion: 35, shoulder_abduction: 10, shoulder_rotation: 5, elbow_flexion: 85, elbow_carrying: 0, forearm_pronation: -20}, move_s: 2.0, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 105, shoulder_abduction: 55, shoulder_rotation: -25, elbow_flexion: 50, elbow_carrying: 0, forearm_pronation: -5}, move_s: 1.8, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 2.0}
    - {joints_deg: {shoulder_flexion: 120, shoulder_abduction: 40, shoulder_rotation: -20, elbow_flexion: 55, elbow_carrying: 0, forearm_pronation: -25}, move_s: 1.8, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 85, shoulder_abduction: 20, shoulder_rotation: -10, elbow_flexion: 60, elbow_carrying: 0, forearm_pronation: 20}, move_s: 1.2, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 35, shoulder_abduction: 30, shoulder_rotation: -5, elbow_flexion: 35, elbow_carrying: 0, forearm_pronation: -40}, move_s: 1.2, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 55, shoulder_abduction: -5, shoulder_rotation: -25, elbow_flexion: 30, elbow_carrying: 0, forearm_pronation: 10}, move_s: 2.0, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 100, shoulder_abduction: 15, shoulder_rotation: 30, elbow_flexion: 25, elbow_carrying: 0, forearm_pronation: 40}, move_s: 1.2, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 80, shoulder_abduction: -10, shoulder_rotation: 20, elbow_flexion: 85, elbow_carrying: 0, forearm_pronation: 30}, move_s: 1.5, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 6.0}
    - {joints_deg: {shoulder_flexion: 120, shoulder_abduction: 10, shoulder_rotation: 0, elbow_flexion: 90, elbow_carrying: 0, forearm_pronation: 20}, move_s: 1.5, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 35, shoulder_abduction: 40, shoulder_rotation: 5, elbow_flexion: 25, elbow_carrying: 0, forearm_pronation: -20}, move_s: 1.8, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 65, shoulder_abduction: -5, shoulder_rotation: 25, elbow_flexion: 75, elbow_carrying: 0, forearm_pronation: 30}, move_s: 1.8, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 2.0}
    - {joints_deg: {shoulder_flexion: 85, shoulder_abduction: 60, shoulder_rotation: 15, elbow_flexion: 100, elbow_carrying: 0, forearm_pronation: 55}, move_s: 1.2, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 55, shoulder_abduction: 10, shoulder_rotation: -25, elbow_flexion: 100, elbow_carrying: 0, forearm_pronation: 45}, move_s: 1.2, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 6.0}
    - {joints_deg: {shoulder_flexion: 35, shoulder_abduction: 45, shoulder_rotation: -20, elbow_flexion: 45, elbow_carrying: 0, forearm_pronation: -10}, move_s: 1.2, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 2.0}
    - {joints_deg: {shoulder_flexion: 40, shoulder_abduction: 40, shoulder_rotation: 25, elbow_flexion: 50, elbow_carrying: 0, forearm_pronation: -20}, move_s: 1.5, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 6.0}
    - {joints_deg: {shoulder_flexion: 55, shoulder_abduction: 40, shoulder_rotation: -30, elbow_flexion: 60, elbow_carrying: 0, forearm_pronation: -25}, move_s: 1.5, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 100, shoulder_abduction: 40, shoulder_rotation: -15, elbow_flexion: 60, elbow_carrying: 0, forearm_pronation: 45}, move_s: 2.0, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 35, shoulder_abduction: 5, shoulder_rotation: 30, elbow_flexion: 50, elbow_carrying: 0, forearm_pronation: 30}, move_s: 1.8, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 35, shoulder_abduction: 15, shoulder_rotation: 30, elbow_flexion: 50, elbow_carrying: 0, forearm_pronation: -35}, move_s: 1.5, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 115, shoulder_abduction: -10, shoulder_rotation: -5, elbow_flexion: 15, elbow_carrying: 0, forearm_pronation: -20}, move_s: 1.2, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 2.0}
    - {joints_deg: {shoulder_flexion: 35, shoulder_abduction: 30, shoulder_rotation: 25, elbow_flexion: 10, elbow_carrying: 0, forearm_pronation: -5}, move_s: 2.0, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 6.0}
    - {joints_deg: {shoulder_flexion: 35, shoulder_abduction: 60, shoulder_rotation: -10, elbow_flexion: 35, elbow_carrying: 0, forearm_pronation: 0}, move_s: 2.0, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 90, shoulder_abduction: 15, shoulder_rotation: -5, elbow_flexion: 45, elbow_carrying: 0, forearm_pronation: -20}, move_s: 2.0, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 110, shoulder_abduction: 35, shoulder_rotation: 15, elbow_flexion: 15, elbow_carrying: 0, forearm_pronation: 50}, move_s: 1.2, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 105, shoulder_abduction: -5, shoulder_rotation: 15, elbow_flexion: 90, elbow_carrying: 0, forearm_pronation: 5}, move_s: 2.0, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 6.0}
    - {joints_deg: {shoulder_flexion: 75, shoulder_abduction: 5, shoulder_rotation: -30, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 2.0, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 95, shoulder_abduction: 10, shoulder_rotation: -5, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: -35}, move_s: 2.0, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 2.0}
    - {joints_deg: {shoulder_flexion: 35, shoulder_abduction: 35, shoulder_rotation: -20, elbow_flexion: 85, elbow_carrying: 0, forearm_pronation: 0}, move_s: 2.0, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 65, shoulder_abduction: 45, shoulder_rotation: -20, elbow_flexion: 70, elbow_carrying: 0, forearm_pronation: 20}, move_s: 2.0, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 2.0}
    - {joints_deg: {shoulder_flexion: 55, shoulder_abduction: 15, shoulder_rotation: 25, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: -35}, move_s: 1.8, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 6.0}
    - {joints_deg: {shoulder_flexion: 50, shoulder_abduction: 20, shoulder_rotation: 0, elbow_flexion: 10, elbow_carrying: 0, forearm_pronation: -30}, move_s: 1.8, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 2.0}
    - {joints_deg: {shoulder_flexion: 110, shoulder_abduction: 60, shoulder_rotation: 5, elbow_flexion: 45, elbow_carrying: 0, forearm_pronation: 20}, move_s: 1.2, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 55, shoulder_abduction: 40, shoulder_rotation: -30, elbow_flexion: 90, elbow_carrying: 0, forearm_pronation: 25}, move_s: 1.8, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 75, shoulder_abduction: 5, shoulder_rotation: -30, elbow_flexion: 70, elbow_carrying: 0, forearm_pronation: 35}, move_s: 1.8, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 6.0}
    - {joints_deg: {shoulder_flexion: 85, shoulder_abduction: 15, shoulder_rotation: 25, elbow_flexion: 40, elbow_carrying: 0, forearm_pronation: -35}, move_s: 1.2, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 70, shoulder_abduction: 20, shoulder_rotation: -15, elbow_flexion: 10, elbow_carrying: 0, forearm_pronation: 35}, move_s: 1.5, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 2.0}
    - {joints_deg: {shoulder_flexion: 45, shoulder_abduction: 0, shoulder_rotation: 15, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: -20}, move_s: 2.0, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 6.0}
    - {joints_deg: {shoulder_flexion: 115, shoulder_abduction: 0, shoulder_rotation: -30, elbow_flexion: 15, elbow_carrying: 0, forearm_pronation: -35}, move_s: 1.2, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 30, shoulder_abduction: 60, shoulder_rotation: 10, elbow_flexion: 45, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 115, shoulder_abduction: 10, shoulder_rotation: -10, elbow_flexion: 55, elbow_carrying: 0, forearm_pronation: 20}, move_s: 1.2, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 65, shoulder_abduction: 35, shoulder_rotation: 0, elbow_flexion: 65, elbow_carrying: 0, forearm_pronation: 25}, move_s: 1.2, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 80, shoulder_abduction: 25, shoulder_rotation: -25, elbow_flexion: 65, elbow_carrying: 0, forearm_pronation: 40}, move_s: 1.8, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 2.0}
    - {joints_deg: {shoulder_flexion: 75, shoulder_abduction: 40, shoulder_rotation: 0, elbow_flexion: 70, elbow_carrying: 0, forearm_pronation: -20}, move_s: 1.5, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 70, shoulder_abduction: 45, shoulder_rotation: 20, elbow_flexion: 90, elbow_carrying: 0, forearm_pronation: -5}, move_s: 1.2, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 6.0}
    - {joints_deg: {shoulder_flexion: 35, shoulder_abduction: -10, shoulder_rotation: 25, elbow_flexion: 50, elbow_carrying: 0, forearm_pronation: 20}, move_s: 1.5, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 6.0}
    - {joints_deg: {shoulder_flexion: 90, shoulder_abduction: 15, shoulder_rotation: -20, elbow_flexion: 35, elbow_carrying: 0, forearm_pronation: 15}, move_s: 2.0, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 120, shoulder_abduction: 20, shoulder_rotation: -25, elbow_flexion: 35, elbow_carrying: 0, forearm_pronation: 55}, move_s: 1.5, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 6.0}
    - {joints_deg: {shoulder_flexion: 60, shoulder_abduction: -5, shoulder_rotation: -5, elbow_flexion: 95, elbow_carrying: 0, forearm_pronation: 5}, move_s: 1.5, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 60, shoulder_abduction: 50, shoulder_rotation: 25, elbow_flexion: 30, elbow_carrying: 0, forearm_pronation: -15}, move_s: 1.5, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 6.0}
    - {joints_deg: {shoulder_flexion: 45, shoulder_abduction: 15, shoulder_rotation: -25, elbow_flexion: 50, elbow_carrying: 0, forearm_pronation: -10}, move_s: 1.8, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 2.0}
    - {joints_deg: {shoulder_flexion: 55, shoulder_abduction: 40, shoulder_rotation: 15, elbow_flexion: 95, elbow_carrying: 0, forearm_pronation: 0}, move_s: 1.8, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 6.0}
    - {joints_deg: {shoulder_flexion: 40, shoulder_abduction: 35, shoulder_rotation: 0, elbow_flexion: 65, elbow_carrying: 0, forearm_pronation: 50}, move_s: 2.0, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 6.0}
    - {joints_deg: {shoulder_flexion: 110, shoulder_abduction: 20, shoulder_rotation: 10, elbow_flexion: 55, elbow_carrying: 0, forearm_pronation: 40}, move_s: 1.2, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 2.0}
    - {joints_deg: {shoulder_flexion: 120, shoulder_abduction: 35, shoulder_rotation: -20, elbow_flexion: 70, elbow_carrying: 0, forearm_pronation: 25}, move_s: 1.2, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 100, shoulder_abduction: 50, shoulder_rotation: 0, elbow_flexion: 40, elbow_carrying: 0, forearm_pronation: 50}, move_s: 1.2, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 115, shoulder_abduction: 45, shoulder_rotation: -10, elbow_flexion: 15, elbow_carrying: 0, forearm_pronation: 0}, move_s: 1.2, hold_s: 0.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 3.0}
    - {joints_deg: {shoulder_flexion: 40, shoulder_abduction: 60, shoulder_rotation: 0, elbow_flexion: 100, elbow_carrying: 0, forearm_pronation: 30}, move_s: 2.0, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.5, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 55, shoulder_abduction: 45, shoulder_rotation: 5, elbow_flexion: 40, elbow_carrying: 0, forearm_pronation: 45}, move_s: 1.8, hold_s: 1.5}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.8, hold_s: 4.0}
    - {joints_deg: {shoulder_flexion: 120, shoulder_abduction: 0, shoulder_rotation: 5, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 25}, move_s: 1.2, hold_s: 1.0}
    - {joints_deg: {shoulder_flexion: 10, shoulder_abduction: 5, shoulder_rotation: 0, elbow_flexion: 20, elbow_carrying: 0, forearm_pronation: 10}, move_s: 1.2, hold_s: 6.0}
imu:
  upper: {rate_hz: 25, accel: adxl345, gyro: l3g4200d, mag: hmc5883l, mounting_random_deg: 2, bench_calibration: {gyro: false}}
  fore: {rate_hz: 25, accel: adxl345, gyro: l3g4200d, mag: hmc5883l, mounting_random_deg: 2, bench_calibration: {gyro: false}}
tracker:
  variant: armsim
  alignment: posture
compare:
  - {name: paper, tracker: {variant: paper}}
  - {name: armsim, tracker: {variant: armsim, alignment: posture}}
expect:
  - {metric: orientation.upper.drift_deg_per_min, min: -0.05, max: 0.05}
  - {metric: orientation.fore.drift_deg_per_min, min: -0.05, max: 0.05}
