#!/usr/bin/env bash
# IMU-TK's test recording (Tedaldi, Pretto & Menegatti, ICRA 2014; BSD licence) as an armsim IMU
# CSV (docs/calibration.md, "A real recording: IMU-TK"): its two whitespace-separated files,
# `t ax ay az` and `t gx gy gz` in raw 16-bit ADC counts at the same times, joined and converted
# with the nominal scale of its README — an uncalibrated starting point, not a calibration:
#   acc = (counts − 32768) / 414 m/s²,   gyro = (counts − 32768) / 4770 rad/s.
# Every STEP-th sample is kept (default 1: all).
#
#   tools/imu_tk_to_csv.sh ACC.mat GYRO.mat [STEP] > OUT.csv
set -euo pipefail
if [ $# -lt 2 ]; then
  sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
step=${3:-1}
paste "$1" "$2" | awk -v step="$step" 'BEGIN { OFS = ","; print "t_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2" }
  NF != 8 { printf "imu_tk_to_csv: line %d: %d fields (expected 4 in each file)\n", NR, NF > "/dev/stderr"; exit 2 }
  $1 != $5 { printf "imu_tk_to_csv: line %d: times differ (%s, %s)\n", NR, $1, $5 > "/dev/stderr"; exit 2 }
  (NR - 1) % step == 0 {
    printf "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", $1, ($6 - 32768) / 4770, ($7 - 32768) / 4770,
      ($8 - 32768) / 4770, ($2 - 32768) / 414, ($3 - 32768) / 414, ($4 - 32768) / 414 }'
