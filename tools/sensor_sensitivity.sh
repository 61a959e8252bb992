#!/usr/bin/env bash
# One sensor error term at a time on the paper's square: how much each hurts the tracker.
# Prints the Markdown table of docs/sensor-models.md. Usage: tools/sensor_sensitivity.sh [ARMSIM]
# (default build/bin/armsim). Seed fixed (1); each term applied to both IMUs unless marked.
set -euo pipefail
armsim=${1:-build/bin/armsim}
scenario=scenarios/paper_square.yaml
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

both() {  # both KEY VALUE → --set for the upper and the fore IMU
  echo "--set imu.upper.$1=$2 --set imu.fore.$1=$2"
}
terms=(
  "ideal sensors|"
  "accel white noise 290 µg/√Hz|$(both accel.noise_density 0.002844)"
  "accel bias 50 mg (x)|$(both accel.bias '[0.49,0,0]')"
  "accel scale +2 %|$(both accel.scale 0.02)"
  "accel misalignment 1° (all six)|$(both accel.misalignment_deg '[1,1,1,1,1,1]')"
  "accel quantisation 3.9 mg|$(both accel.resolution 0.038246)"
  "gyro white noise 0.03 °/s/√Hz|$(both gyro.noise_density 5.236e-4)"
  "gyro bias 1 °/s (z)|$(both gyro.bias '[0,0,0.017453]')"
  "gyro bias instability 0.01 °/s|$(both gyro.bias_instability 1.745e-4) $(both gyro.bias_correlation_time_s 20)"
  "gyro rate random walk 0.001 °/s/√s|$(both gyro.random_walk 1.745e-5)"
  "gyro quantisation 8.75 mdps|$(both gyro.resolution 1.5272e-4)"
  "gyro g-sensitivity 0.1 °/s/g|$(both gyro.g_sensitivity '[[1.78e-4,0,0],[0,1.78e-4,0],[0,0,1.78e-4]]')"
  "mag white noise 0.05 µT/√Hz|$(both mag.noise_density 0.05164)"
  "mag hard iron 10 µT (x)|$(both mag.hard_iron '[10,0,0]')"
  "mag soft iron 5 % (x)|$(both mag.soft_iron '[[1.05,0,0],[0,1,0],[0,0,1]]')"
  "mag disturbance 30 µT, 8–14 s (fore)|--set imu.fore.mag.disturbances='[{start_s: 8, end_s: 14, ramp_s: 1, field: [0, 30, 0]}]'"
  "clock offset 20 ms (fore)|--set imu.fore.timing.clock_offset_s=0.02"
  "clock drift 1000 ppm (fore)|--set imu.fore.timing.clock_drift_ppm=1000"
  "sample jitter 2 ms|$(both timing.jitter_s 0.002)"
  "dropped samples 5 %|$(both timing.drop_probability 0.05)"
  "mounting 5° about x, the forearm's axis (fore)|--set imu.fore.mounting_deg=[5,0,0]"
  "mounting 5° about y (fore)|--set imu.fore.mounting_deg=[0,5,0]"
  "arm laxity 2° RMS, 0.1–1 Hz|--set arm.laxity_rms_deg=2"
  "all paper parts (ADXL345 + L3G4200D + HMC5883L, drawn)|$(both accel adxl345) $(both gyro l3g4200d) $(both mag hmc5883l)"
)
echo "| error term | tilt_compensated wrist cm | elbow cm | upper ° | fore ° | paper wrist cm | elbow cm | upper ° | fore ° |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|"
for entry in "${terms[@]}"; do
  name=${entry%%|*}
  sets=${entry#*|}
  row="| $name |"
  for variant in tilt_compensated paper; do
    rm -rf "$out/run"
    # shellcheck disable=SC2086
    if ! eval "\"$armsim\" run $scenario -o $out/run -q --set tracker.variant=$variant $sets" >/dev/null 2>"$out/err" &&
      [ ! -s "$out/run/metrics.json" ]; then
      echo "error in '$name': $(cat "$out/err")" >&2
      exit 1
    fi
    row+=$(awk -F'[:,]' '
      /"elbow": \{/ {seg="elbow"} /"wrist": \{/ {seg="wrist"}
      /"upper": \{/ {o="upper"} /"fore": \{/ {o="fore"}
      /"rmse_3d_cm"/ {p[seg]=$2}
      /"rmse_deg"/ && !/heading|inclination/ {r[o]=$2}
      END {printf " %.3f | %.3f | %.2f | %.2f |", p["wrist"], p["elbow"], r["upper"], r["fore"]}' "$out/run/metrics.json")
  done
  echo "$row"
done
