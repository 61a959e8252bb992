# The paper's uncalibrated accelerometer: static magnitudes over a full sphere of poses give the
# raw figures of its Table 1 (mean 1.056 g, std 0.094 g).
# Derivation (reproducible; see docs/sensor-models.md): the paper's fitted correction (eq. 6),
# K_c = [[0.968, 0.053, −0.019], [−0.061, 0.974, 0.028], [0.004, −0.071, 0.984]] and offset
# (−4.643, −10.455, 33.356) LSB at the ADXL345's 256 LSB/g, is inverted into a raw model
# a_m = c·K_c⁻¹·a + d·b, and the two factors c = 1.0230, d = 1.1840 are chosen so that the
# magnitude statistics over a uniform sphere match Table 1 (mean 1.0559 g, std 0.0940 g).
# Noise and quantisation are the ADXL345's (presets/adxl345.yaml); its tolerances are not drawn:
# this part's errors are fixed.
kind: accelerometer
K: [[1.05322, -0.05571, 0.02192], [0.06595, 1.04465, -0.02845], [0.00048, 0.07560, 1.03749]]
bias: [-0.21059, -0.47419, 1.51289]   # m/s²
range: 19.6133
resolution: 0.038246
noise_density: [0.0028439, 0.0028439, 0.0042169]
