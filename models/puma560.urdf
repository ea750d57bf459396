<?xml version="1.0"?>
<!--
PUMA 560 (6R), written for armctl from published numbers.
Source: standard DH parameters, link masses, centres of mass and principal moments as in Corke's
Robotics Toolbox for Python, src/roboticstoolbox/models/DH/Puma560.py (MIT licence), after Corke &
Armstrong-Helouvry (ICRA 1994) and Armstrong, Khatib & Burdick (ICRA 1986); joint limits +-160, +-110,
+-135, +-266, +-100, +-266 deg from the same file; efforts 97.6, 186.4, 89.4, 24.2, 20.1, 21.3 N m as
widely quoted after Armstrong, Khatib & Burdick (1986). Licence of this file: part of armctl; the
numbers are facts.
Changes: as published, link 1 has zero mass and link 3's moments violate the triangle inequality
(0.066 + 0.0125 < 0.086), so it is not a rigid body. Fix leaving every joint torque unchanged
(joints 2 and 3 are parallel and orthogonal to joint 1): link 3 gets +0.01 kg m^2 on its two moments
normal to joint 3's axis (Ixx 0.076, Izz 0.0225), link 1 gets -0.01 on its moment about joint 1's
axis (Iyy 0.34), a mass of 1 kg on the joint-1 axis and Ixx = Izz = 0.18 kg m^2 (neither enters any
torque). Velocity limits are not published: 0 (not given).
Motor armature (link-side G^2 Jm) is NOT included in this file.
-->
<robot name="puma560">
  <link name="base"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="97.6" velocity="0.0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.0 0.0 0.67183" rpy="1.5707963267948966 0.0 0.0"/>
      <mass value="1.0"/>
      <inertia ixx="0.18" ixy="0.0" ixz="0.0" iyy="0.34" iyz="0.0" izz="0.18"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.0 0.0 0.67183" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.9198621771937625" upper="1.9198621771937625" effort="186.4" velocity="0.0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.068 0.006 0.2275" rpy="0.0 0.0 0.0"/>
      <mass value="17.4"/>
      <inertia ixx="0.13" ixy="0.0" ixz="0.0" iyy="0.524" iyz="0.0" izz="0.539"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="89.4" velocity="0.0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.0 0.07 0.16415" rpy="-1.5707963267948966 0.0 0.0"/>
      <mass value="4.8"/>
      <inertia ixx="0.076" ixy="0.0" ixz="0.0" iyy="0.086" iyz="0.0" izz="0.0225"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0203 0.0 0.15005" rpy="-1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.642575810304916" upper="4.642575810304916" effort="24.2" velocity="0.0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.0 1.1634144591899855e-18 0.45080000000000003" rpy="1.5707963267948966 0.0 0.0"/>
      <mass value="0.82"/>
      <inertia ixx="0.0018" ixy="0.0" ixz="0.0" iyy="0.0013" iyz="0.0" izz="0.0018"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.0 0.0 0.4318" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7453292519943295" upper="1.7453292519943295" effort="20.1" velocity="0.0"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/>
      <mass value="0.34"/>
      <inertia ixx="0.0003" ixy="0.0" ixz="0.0" iyy="0.0004" iyz="0.0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.642575810304916" upper="4.642575810304916" effort="21.3" velocity="0.0"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0.0 0.0 0.032" rpy="0.0 0.0 0.0"/>
      <mass value="0.09"/>
      <inertia ixx="0.00015" ixy="0.0" ixz="0.0" iyy="0.00015" iyz="0.0" izz="4e-05"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="link6"/>
    <child link="flange"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="flange"/>
</robot>
