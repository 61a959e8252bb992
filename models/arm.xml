<!--
  armsim right arm: a fixed shoulder above a table, 3 shoulder hinges, elbow flexion, a small
  carrying/laxity hinge (the paper's α) and forearm pronation/supination.

  MuJoCo world: x forward (the way the person faces, geographic south), y to the person's left
  (east), z up. The tracker's world (NED: north = −x, east = y, down = −z) is derived in
  sim/frames.h. The shoulder is at (0, 0, 1.0); the table top is 0.28 m below it.

  Segment and IMU frames follow the paper: with the arm stretched forward, palm down, X points
  distally, Y down, Z = X × Y. At qpos = 0 the arm hangs straight down (shoulder_flexion = 90°
  is the paper's reference pose "arm forward"), the elbow is straight and the palm faces backward
  (pronation 0 = palm down in the reference pose).

  Masses and inertias: de Leva (1996), male, 75 kg body: upper arm 2.71 % (2.03 kg), centre of
  mass 57.7 % of its length from the shoulder, radii of gyration 28.5 / 26.9 / 15.8 % (sagittal /
  transverse / longitudinal); forearm 1.62 % (1.22 kg), 45.7 %, 27.6 / 26.5 / 12.1 %; hand 0.61 %
  (0.46 kg) carried on the forearm body. Lengths: upper arm and forearm 0.30 m (the paper's L1, L2).

  Magnetic field in µT (the harness's unit): 52 µT, dip 58° (central Europe / northern China):
  horizontal 27.56 µT toward north (−x), vertical 44.10 µT downward (−z). MuJoCo's own sensor noise
  stays off; every error is injected by sim/ with a seeded generator.
-->
<mujoco model="armsim_right_arm">
  <compiler angle="degree" autolimits="true"/>
  <!-- kinematic playback needs no contacts, constraint or joint-limit forces: disabling them
       makes mj_inverse 2.4× faster. Joint ranges stay in the model and are checked by sim/. -->
  <option timestep="0.001" gravity="0 0 -9.80665" magnetic="-27.56 0 -44.10">
    <flag contact="disable" constraint="disable" energy="disable" limit="disable"/>
  </option>
  <size nuserdata="0"/>
  <visual>
    <global offwidth="1920" offheight="1080" fovy="40"/>
    <quality shadowsize="4096"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
  </visual>
  <asset>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.78 0.80 0.82" rgb2="0.70 0.72 0.75"
             width="512" height="512"/>
    <material name="floor" texture="floor" texrepeat="6 6" reflectance="0.05"/>
    <material name="skin" rgba="0.87 0.70 0.58 1"/>
    <material name="shirt" rgba="0.25 0.38 0.60 1"/>
    <material name="wood" rgba="0.62 0.47 0.32 1"/>
    <material name="imu" rgba="0.95 0.55 0.10 1"/>
  </asset>
  <worldbody>
    <light name="key" pos="1.2 -1.0 2.6" dir="-0.5 0.4 -1" diffuse="0.8 0.8 0.8" castshadow="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="floor"/>
    <geom name="table" type="box" pos="0.45 -0.05 0.70" size="0.35 0.45 0.02" material="wood"/>
    <geom name="table_leg" type="box" pos="0.45 -0.05 0.34" size="0.04 0.04 0.34" material="wood"/>
    <!-- torso and head: props for the eye, not part of the kinematic chain -->
    <geom name="torso" type="capsule" fromto="-0.02 0.18 0.55 -0.02 0.18 1.00" size="0.15"
          material="shirt" contype="0" conaffinity="0"/>
    <geom name="head" type="sphere" pos="-0.02 0.18 1.30" size="0.10" material="skin"
          contype="0" conaffinity="0"/>
    <site name="shoulder" pos="0 0 1.0" size="0.01"/>

    <body name="upper_arm" pos="0 0 1.0" xyaxes="0 0 -1 -1 0 0">
      <!-- body frame at qpos=0: X down (distal), Y back, Z left (the flexion axis) -->
      <joint name="shoulder_flexion" type="hinge" axis="0 0 -1" range="-60 180"/>
      <joint name="shoulder_abduction" type="hinge" axis="0 1 0" range="-45 150"/>
      <joint name="shoulder_rotation" type="hinge" axis="-1 0 0" range="-90 90"/>
      <inertial pos="0.1732 0 0" mass="2.03" diaginertia="0.00455 0.0147 0.0165"/>
      <geom name="upper_arm" type="capsule" fromto="0 0 0 0.30 0 0" size="0.045" material="shirt"
            contype="0" conaffinity="0"/>
      <site name="imu_upper" pos="0.27 0 0" size="0.01"/>
      <geom name="imu_upper_box" type="box" pos="0.27 0 -0.048" size="0.015 0.012 0.004"
            material="imu" contype="0" conaffinity="0"/>

      <body name="forearm" pos="0.30 0 0">
        <!-- joint chain: R_upper_fore = Rot(−Z, flexion) · Rot(Y, carrying) · Rot(X, pronation) -->
        <joint name="elbow_flexion" type="hinge" axis="0 0 -1" range="0 145"/>
        <joint name="elbow_carrying" type="hinge" axis="0 1 0" range="-20 20"/>
        <joint name="forearm_pronation" type="hinge" axis="1 0 0" range="-80 85"/>
        <inertial pos="0.158 0 0" mass="1.68" diaginertia="0.00134 0.00918 0.00999"/>
        <geom name="forearm" type="capsule" fromto="0 0 0 0.30 0 0" size="0.035" material="skin"
              contype="0" conaffinity="0"/>
        <geom name="hand" type="box" pos="0.37 0 0" size="0.07 0.015 0.045" material="skin"
              contype="0" conaffinity="0"/>
        <site name="imu_fore" pos="0.27 0 0" size="0.01"/>
        <geom name="imu_fore_box" type="box" pos="0.27 -0.038 0" size="0.015 0.004 0.012"
              material="imu" contype="0" conaffinity="0"/>
        <site name="wrist" pos="0.30 0 0" size="0.01"/>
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
