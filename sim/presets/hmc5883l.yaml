# Honeywell HMC5883L 3-axis magnetometer (the paper's part), ±1.3 Ga default gain.
# Source: HMC5883L data sheet Form #900405 Rev E (Honeywell, 2013), "Specifications" and
# "Configuration Register B" (gain 1090 LSB/Ga, overflow reading −4096).
kind: magnetometer
range: 130.0                   # ±1.3 Ga = ±130 µT at the default gain
resolution: 0.091743           # 1/1090 Ga per LSB = 0.0917 µT (0.92 mG/LSB)
overflow_value: -375.78        # an over-range axis reads −4096 LSB = −4096 × 0.0917 µT
noise_density: [0.05164, 0.05164, 0.05164]  # noise floor 2 mG (σ, 15 Hz default ODR): 0.2 µT/√15 Hz
scale_tolerance: [0.05, 0.05, 0.05]         # linearity/gain tolerance, typical ±5 % †
misalignment_tolerance_deg: 0.5             # not in the data sheet: typical †
# not specified by the data sheet (left 0): bias instability, random walk. Hard and soft iron
# belong to the mounting, not the part: set them in the scenario.
