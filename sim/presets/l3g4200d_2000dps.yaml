# STMicroelectronics L3G4200D 3-axis gyroscope at ±2000 dps: a range for arm motion (the
# power-on ±250 dps clips it: the scorecard's fast reaches turn the forearm at 299 dps about one
# axis).
# Source: L3G4200D data sheet Doc ID 17116 Rev 3 (ST, 2010), Table 4 "Mechanical characteristics"
# (FS = 2000 dps column).
kind: gyroscope
range: 34.9066                 # ±2000 dps
resolution: 1.2217e-3          # 70 mdps/digit at ±2000 dps
noise_density: [5.236e-4, 5.236e-4, 5.236e-4]     # rate noise density 0.03 dps/√Hz (typ.; stated at ±250 dps only) †
bias_tolerance: [1.3090, 1.3090, 1.3090]          # zero-rate level ±75 dps at ±2000 dps (typ.)
scale_tolerance: [0.02, 0.02, 0.02]               # sensitivity change ±2 % over temperature (typ.) †
misalignment_tolerance_deg: 0.5                   # not in the data sheet: typical consumer MEMS †
# not specified by the data sheet (left 0): bias instability, rate random walk, g-sensitivity
bandwidth_hz: 12.5              # ODR 100 Hz, BW bits 00: cut-off 12.5 Hz (Table 21, CTRL_REG1) †
