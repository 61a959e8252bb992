# Bosch Sensortec BMI160 gyroscope (a current 16-bit consumer IMU) at ±2000 dps.
# Source: BMI160 data sheet BST-BMI160-DS000 (Bosch Sensortec), Table 1 "Electrical and physical
# characteristics, measurement performance" (typical values).
kind: gyroscope
range: 34.9066                 # ±2000 dps
resolution: 1.0642e-3          # 16.4 LSB/dps at ±2000 dps
noise_density: [1.2217e-4, 1.2217e-4, 1.2217e-4]  # output noise density 0.007 dps/√Hz (typ.)
bias_tolerance: [0.05236, 0.05236, 0.05236]       # zero-rate offset ±3 dps (typ.)
scale_tolerance: [0.01, 0.01, 0.01]               # sensitivity tolerance ±1 % †
misalignment_tolerance_deg: 0.573                 # cross-axis sensitivity ±1 % ≈ ±0.57° †
# not specified (left 0): bias instability, rate random walk, g-sensitivity. The part's digital
# low-pass is not modelled: the harness's ideal anti-alias filter stands in for it †
