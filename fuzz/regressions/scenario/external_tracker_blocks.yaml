# a seed with every external-tracker key (no model: the default model is used, so the whole
# file is read): tracker.external, a compare: entry with one, and the keys allowed beside it
name: external
motion: {kind: elbow_cycles, count: 1}
tracker:
  external: {command: [python3, "{scenario_dir}/x.py", "{run_dir}"], timeout_s: 5, name: x}
  upper_length_m: 0.31
  calibrate: false
compare:
  - name: c
    tracker: {external: {command: [./x], name: "y"}, fore_length_m: 0.29}
  - {name: t, tracker: {variant: tilt_compensated}}
