<!--
  armsim generic two-segment hinge chain: two rigid links of 0.20 m joined by one hinge, the first
  link pivoting about a fixed point (three hinges: the chain is moved by hand about its base), an
  IMU site on each link. It stands in for the test rigs of the inertial-sensor literature (e.g.
  the two-segment chains of Bachhuber et al. 2024, RING) beside the human arm of arm.xml.

  It has the arm model's names, so every motion kind, the trackers and the scoring work on it
  unchanged: `upper_arm` and `forearm` are the two links, `elbow_flexion` is the hinge, and the
  base's three hinges are `shoulder_flexion`, `shoulder_abduction` and `shoulder_rotation`. Unlike
  the elbow, the hinge bends both ways (±150°). `elbow_carrying` and `forearm_pronation` are
  locked (a range of ±0.001°): a rigid chain has no carrying angle and no forearm roll.

  Frames as in arm.xml: MuJoCo world x forward, y left, z up; at qpos = 0 the chain hangs straight
  down from its base at (0, 0, 1.0); link frames X along the link (distal), Y back, Z left (the
  hinge axis). The IMU sites sit on the links' surfaces at mid-length, 2 cm off their axes;
  `imu.<which>.position_m` moves them along the link. Links: aluminium-like bars of 0.2 kg.
  The tracker is not told this geometry: set tracker.upper_length_m / fore_length_m to 0.20.
-->
<mujoco model="armsim_hinge_chain">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.001" gravity="0 0 -9.80665" magnetic="-27.56 0 -44.10">
    <flag contact="disable" constraint="disable" energy="disable" limit="disable"/>
  </option>
  <visual>
    <global offwidth="1920" offheight="1080" fovy="40"/>
    <quality shadowsize="4096"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
  </visual>
  <asset>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.78 0.80 0.82" rgb2="0.70 0.72 0.75"
             width="512" height="512"/>
    <material name="floor" texture="floor" texrepeat="6 6" reflectance="0.05"/>
    <material name="metal" rgba="0.72 0.74 0.78 1"/>
    <material name="imu" rgba="0.95 0.55 0.10 1"/>
  </asset>
  <worldbody>
    <light name="key" pos="1.2 -1.0 2.6" dir="-0.5 0.4 -1" diffuse="0.8 0.8 0.8" castshadow="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="floor"/>
    <site name="shoulder" pos="0 0 1.0" size="0.01"/>
    <body name="upper_arm" pos="0 0 1.0" xyaxes="0 0 -1 -1 0 0">
      <joint name="shoulder_flexion" type="hinge" axis="0 0 -1" range="-180 180"/>
      <joint name="shoulder_abduction" type="hinge" axis="0 1 0" range="-180 180"/>
      <joint name="shoulder_rotation" type="hinge" axis="-1 0 0" range="-180 180"/>
      <inertial pos="0.10 0 0" mass="0.2" diaginertia="0.00001 0.00067 0.00067"/>
      <geom name="upper_arm" type="box" pos="0.10 0 0" size="0.10 0.01 0.01" material="metal"
            contype="0" conaffinity="0"/>
      <site name="imu_upper" pos="0.10 0 0.02" size="0.01"/>
      <geom name="imu_upper_box" type="box" pos="0.10 0 0.024" size="0.015 0.012 0.004"
            material="imu" contype="0" conaffinity="0"/>
      <body name="forearm" pos="0.20 0 0">
        <joint name="elbow_flexion" type="hinge" axis="0 0 -1" range="-150 150"/>
        <joint name="elbow_carrying" type="hinge" axis="0 1 0" range="-0.001 0.001"/>
        <joint name="forearm_pronation" type="hinge" axis="1 0 0" range="-0.001 0.001"/>
        <inertial pos="0.10 0 0" mass="0.2" diaginertia="0.00001 0.00067 0.00067"/>
        <geom name="forearm" type="box" pos="0.10 0 0" size="0.10 0.01 0.01" material="metal"
              contype="0" conaffinity="0"/>
        <site name="imu_fore" pos="0.10 0 0.02" size="0.01"/>
        <geom name="imu_fore_box" type="box" pos="0.10 0 0.024" size="0.015 0.012 0.004"
              material="imu" contype="0" conaffinity="0"/>
        <site name="wrist" pos="0.20 0 0" size="0.01"/>
      </body>
    </body>
  </worldbody>
  <sensor>
    <accelerometer name="upper_acc" site="imu_upper"/>
    <gyro name="upper_gyr" site="imu_upper"/>
    <magnetometer name="upper_mag" site="imu_upper"/>
    <accelerometer name="fore_acc" site="imu_fore"/>
    <gyro name="fore_gyr" site="imu_fore"/>
    <magnetometer name="fore_mag" site="imu_fore"/>
  </sensor>
</mujoco>
