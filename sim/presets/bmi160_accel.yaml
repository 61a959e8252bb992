# Bosch Sensortec BMI160 accelerometer (a current 16-bit consumer IMU) at ±8 g.
# Source: BMI160 data sheet BST-BMI160-DS000 (Bosch Sensortec), Table 1 "Electrical and physical
# characteristics, measurement performance" (typical values).
kind: accelerometer
range: 78.4532                 # ±8 g
resolution: 2.3942e-3          # 4096 LSB/g at ±8 g
noise_density: [1.7652e-3, 1.7652e-3, 1.7652e-3]  # output noise density 180 µg/√Hz (typ., normal mode)
bias_tolerance: [0.39227, 0.39227, 0.39227]       # zero-g offset ±40 mg (typ.)
scale_tolerance: [0.01, 0.01, 0.01]               # sensitivity tolerance ±1 % †
misalignment_tolerance_deg: 0.573                 # cross-axis sensitivity ±1 % ≈ ±0.57°
# not specified (left 0): bias instability, random walk. The part's digital low-pass is not
# modelled: the harness's ideal anti-alias filter stands in for it †
