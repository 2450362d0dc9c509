<?xml version="1.0"?>
<!-- Staubli RX-90 as URDF: the same robot, numbers and joint variables as robots/rx90.yaml
     (modified DH, Khalil & Dombre geometry, GENERIC ILLUSTRATIVE inertial data and rotor
     inertias; see that file). Link frames are the modified-DH frames, except that the frames
     of links 2 and 5 are turned by a quarter turn about x, so that their joints turn about
     y (axis 0 1 0) and the neighbouring origins and inertials carry the turn. Joint 6 is
     `continuous`. `flange` is fixed 0.1 m along z6 (the tool frame). Rotor inertias as Drake's
     <drake:rotor_inertia> (gear ratio 1). Limits are ILLUSTRATIVE (rounded catalogue
     ranges), as are velocity and effort. -->
<robot name="rx90" xmlns:drake="http://drake.mit.edu">
  <link name="base_link"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792526803190927" upper="2.792526803190927" velocity="6" effort="300"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.015 -0.025 -0.12" rpy="0 0 0"/>
      <mass value="18.0"/>
      <inertia ixx="0.55" ixy="0.012" ixz="0.021" iyy="0.50" iyz="-0.018" izz="0.35"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.399827721492203" upper="2.399827721492203" velocity="6" effort="300"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.21 0.14 -0.012" rpy="-1.5707963267948966 0 0"/>
      <mass value="22.0"/>
      <inertia ixx="0.35" ixy="-0.035" ixz="0.045" iyy="1.10" iyz="0.025" izz="0.95"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.45 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.4870941840919194" upper="2.4870941840919194" velocity="7" effort="150"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.02 -0.14 0.015" rpy="0 0 0"/>
      <mass value="9.5"/>
      <inertia ixx="0.30" ixy="0.011" ixz="0.009" iyy="0.08" iyz="-0.014" izz="0.28"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 -0.45 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898038469" upper="4.71238898038469" velocity="8" effort="50"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.008 0.012 -0.1" rpy="0 0 0"/>
      <mass value="6.0"/>
      <inertia ixx="0.060" ixy="0.0025" ixz="0.0041" iyy="0.055" iyz="-0.0032" izz="0.018"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8325957145940461" upper="2.0943951023931953" velocity="8" effort="50"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0.006 0.012 0.009" rpy="-1.5707963267948966 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.0065" ixy="0.00031" ixz="0.00022" iyy="0.0058" iyz="-0.00027" izz="0.0042"/>
    </inertial>
  </link>
  <joint name="joint6" type="continuous">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit velocity="10" effort="30"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0.004 -0.003 0.045" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0012" ixy="0.00005" ixz="0.00006" iyy="0.0011" iyz="-0.00004" izz="0.0006"/>
    </inertial>
  </link>
  <joint name="flange_mount" type="fixed">
    <parent link="link6"/>
    <child link="flange"/>
    <origin xyz="0 0 0.1"/>
  </joint>
  <link name="flange"/>
  <transmission name="t1">
    <joint name="joint1"/>
    <actuator name="motor1"><drake:rotor_inertia value="1.25"/></actuator>
  </transmission>
  <transmission name="t2">
    <joint name="joint2"/>
    <actuator name="motor2"><drake:rotor_inertia value="1.05"/></actuator>
  </transmission>
  <transmission name="t3">
    <joint name="joint3"/>
    <actuator name="motor3"><drake:rotor_inertia value="0.55"/></actuator>
  </transmission>
  <transmission name="t4">
    <joint name="joint4"/>
    <actuator name="motor4"><drake:rotor_inertia value="0.11"/></actuator>
  </transmission>
  <transmission name="t5">
    <joint name="joint5"/>
    <actuator name="motor5"><drake:rotor_inertia value="0.085"/></actuator>
  </transmission>
  <transmission name="t6">
    <joint name="joint6"/>
    <actuator name="motor6"><drake:rotor_inertia value="0.045"/></actuator>
  </transmission>
</robot>
