# STMicroelectronics L3G4200D 3-axis gyroscope (the paper's part), ±250 dps range.
# Source: L3G4200D data sheet Doc ID 17116 Rev 3 (ST, 2010), Table 4 "Mechanical characteristics".
kind: gyroscope
range: 4.3633                  # ±250 dps
resolution: 1.5272e-4          # 8.75 mdps/digit at ±250 dps
noise_density: [5.236e-4, 5.236e-4, 5.236e-4]     # rate noise density 0.03 dps/√Hz (typ.)
bias_tolerance: [0.17453, 0.17453, 0.17453]       # zero-rate level ±10 dps at ±250 dps (typ.)
scale_tolerance: [0.02, 0.02, 0.02]               # sensitivity change ±2 % over temperature (typ.) †
misalignment_tolerance_deg: 0.5                   # not in the data sheet: typical consumer MEMS †
# not specified by the data sheet (left 0): bias instability, rate random walk, g-sensitivity
bandwidth_hz: 12.5              # ODR 100 Hz, BW bits 00: cut-off 12.5 Hz (Table 21, CTRL_REG1) †
