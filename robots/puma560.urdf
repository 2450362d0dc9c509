<?xml version="1.0"?>
<!-- Unimation Puma 560 as URDF: the same robot, numbers and joint variables as
     robots/puma560.yaml (Corke RTB mdl_puma560, Armstrong/Corke data; see that file for the
     sources and caveats), written the way URDF places joints. Link frame i is DH frame i-1
     turned by q_i about z_{i-1} (URDF puts the joint axis through the child frame's origin),
     so each joint's origin holds the previous DH row (Tz(d) Tx(a) Rx(alpha)) and each
     inertial origin the offset and twist of DH frame i. The shoulder link's mass is split
     between `link2` and a body fixed to it (`link2_cover`, turned by a quarter turn about z)
     whose merge gives back the published data exactly; `flange` is a massless fixed frame.
     Friction (<dynamics>) is joint-side: damping = G^2 B, friction = |G| Tc, as in the YAML.
     Rotor inertias and gear ratios are given as Drake's <drake:rotor_inertia>/<drake:gear_ratio>.
     Position limits: Corke's qlim (degrees, converted to rad). Velocity and effort limits
     are ILLUSTRATIVE values (not published with these data). -->
<robot name="puma560" xmlns:drake="http://drake.mit.edu">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792526803190927" upper="2.792526803190927" velocity="8" effort="97.6"/>
    <dynamics damping="5.8018217679508" friction="24.7313845"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.35" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853981633974483" upper="3.9269908169872414" velocity="10" effort="186.4"/>
    <dynamics damping="9.496868641825" friction="13.58469"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.068 0.006 0.2275" rpy="0 0 0"/>
      <mass value="8.7"/>
      <inertia ixx="0.065" ixy="0" ixz="0" iyy="0.262" iyz="0" izz="0.2695"/>
    </inertial>
  </link>
  <joint name="link2_cover_mount" type="fixed">
    <parent link="link2"/>
    <child link="link2_cover"/>
    <origin xyz="0.1 0.02 0.03" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="link2_cover">
    <inertial>
      <origin xyz="-0.014 0.032 0.1975" rpy="0 0 -1.5707963267948966"/>
      <mass value="8.7"/>
      <inertia ixx="0.065" ixy="0" ixz="0" iyy="0.262" iyz="0" izz="0.2695"/>
    </inertial>
  </link>
  <joint name="j3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.9269908169872414" upper="0.7853981633974483" velocity="8" effort="89.4"/>
    <dynamics damping="3.9804259903722" friction="7.0892316"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0.07 0.16415" rpy="-1.5707963267948966 0 0"/>
      <mass value="4.8"/>
      <inertia ixx="0.066" ixy="0" ixz="0" iyy="0.086" iyz="0" izz="0.0125"/>
    </inertial>
  </link>
  <joint name="j4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0203 0 0.15005" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.9198621771937625" upper="2.9670597283903604" velocity="10" effort="24.2"/>
    <dynamics damping="0.411645229697152" friction="0.85160768"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 0.4508" rpy="1.5707963267948966 0 0"/>
      <mass value="0.82"/>
      <inertia ixx="0.0018" ixy="0" ixz="0" iyy="0.0013" iyz="0" izz="0.0018"/>
    </inertial>
  </link>
  <joint name="j5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0.4318" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7453292519943295" upper="1.7453292519943295" velocity="10" effort="20.1"/>
    <dynamics damping="0.4272830209354" friction="0.66600698"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
      <mass value="0.34"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="j6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.642575810304916" upper="4.642575810304916" velocity="10" effort="21.3"/>
    <dynamics damping="0.2158232532732" friction="0.30367656"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 0.032" rpy="0 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="0.00015" ixy="0" ixz="0" iyy="0.00015" iyz="0" izz="0.00004"/>
    </inertial>
  </link>
  <joint name="flange_mount" type="fixed">
    <parent link="link6"/>
    <child link="flange"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="flange"/>
  <transmission name="t1">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j1"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="m1">
      <drake:rotor_inertia value="200e-6"/>
      <drake:gear_ratio value="-62.6111"/>
    </actuator>
  </transmission>
  <transmission name="t2">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j2"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="m2">
      <drake:rotor_inertia value="200e-6"/>
      <drake:gear_ratio value="107.815"/>
    </actuator>
  </transmission>
  <transmission name="t3">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j3"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="m3">
      <drake:rotor_inertia value="200e-6"/>
      <drake:gear_ratio value="-53.7063"/>
    </actuator>
  </transmission>
  <transmission name="t4">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j4"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="m4">
      <drake:rotor_inertia value="33e-6"/>
      <drake:gear_ratio value="76.0364"/>
    </actuator>
  </transmission>
  <transmission name="t5">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j5"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="m5">
      <drake:rotor_inertia value="33e-6"/>
      <drake:gear_ratio value="71.923"/>
    </actuator>
  </transmission>
  <transmission name="t6">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j6"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="m6">
      <drake:rotor_inertia value="33e-6"/>
      <drake:gear_ratio value="76.686"/>
    </actuator>
  </transmission>
</robot>
