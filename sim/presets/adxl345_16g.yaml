# Analog Devices ADXL345 3-axis accelerometer at ±16 g, full resolution: its widest range
# (impacts, throws).
# Source: ADXL345 data sheet Rev. G (Analog Devices, 2013), Table 1 "Specifications" and the
# DATA_FORMAT register (FULL_RES = 1 keeps 3.9 mg/LSB at every range). Everything but the range is
# the ±2 g preset's (adxl345.yaml): in full resolution the scale factor, noise and offsets do not
# change with the range.
kind: accelerometer
range: 156.9064                # ±16 g
resolution: 0.038246           # 3.9 mg/LSB full resolution (typ.; 3.5–4.3 mg/LSB)
noise_density: [0.0028439, 0.0028439, 0.0042169]  # 290 µg/√Hz X/Y, 430 µg/√Hz Z (typ.)
bias_tolerance: [1.4710, 1.4710, 2.4517]          # 0 g offset ±150 mg X/Y, ±250 mg Z (max) †
scale_tolerance: [0.10, 0.10, 0.10]               # sensitivity 230–282 LSB/g around 256: ±10 %
misalignment_tolerance_deg: 0.573                 # cross-axis sensitivity ±1 % ≈ ±0.57°
# not specified by the data sheet (left 0): bias instability, random walk
bandwidth_odr_ratio: 0.5        # "the bandwidth is half the output data rate" (Table 7, BW_RATE)
