<?xml version="1.0"?>
<!--
A 3-link planar arm (3R) in a vertical plane, small enough to check by hand; written for armctl.
Source: none (a made-up arm): m = 3, 2, 1 kg; l = 0.5, 0.4, 0.3 m; centres of mass at mid-link;
I = m l^2 / 12 about the centre of mass; efforts 60, 25, 8 N m. Licence: part of armctl.
Frame as two_link_planar.urdf: vertical plane x-z, gravity -z, angles from the horizontal about -y.
-->
<robot name="three_link_planar">
  <link name="base"/>
  <joint name="q1" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit effort="60.0" velocity="10.0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.25 0.0 0.0" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.000625" ixy="0.0" ixz="0.0" iyy="0.0625" iyz="0.0" izz="0.0625"/>
    </inertial>
  </link>
  <joint name="q2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.5 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit effort="25.0" velocity="10.0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.2 0.0 0.0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.0002666666666666667" ixy="0.0" ixz="0.0" iyy="0.02666666666666667" iyz="0.0" izz="0.02666666666666667"/>
    </inertial>
  </link>
  <joint name="q3" type="continuous">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit effort="8.0" velocity="10.0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.15 0.0 0.0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="7.5e-05" ixy="0.0" ixz="0.0" iyy="0.0075" iyz="0.0" izz="0.0075"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link3"/>
    <child link="tool"/>
    <origin xyz="0.3 0.0 0.0" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
