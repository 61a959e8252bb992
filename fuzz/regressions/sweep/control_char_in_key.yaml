base: ../paper_square.yaml
axes:
  - key: "imu.fore.gyro.\"
    values: []
