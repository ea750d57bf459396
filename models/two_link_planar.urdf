<?xml version="1.0"?>
<!--
The paper's 2-link arm (Section 6, eq. (26), Table I) as a URDF, written for armctl.
Source: the paper's Table I (m = 10, 5 kg; l = 1, 1 m; lc = 0.5, 0.5 m; I = m l^2 / 12 about the
centre of mass; tau_max = 150, 35 N m as efforts). Licence: the numbers are facts; this file is part
of armctl under its licence.
Changes: 3-D inertia completed as a thin rod (the moment about the rod's own axis, I/100, never
enters planar motion); joint velocity limits (10 rad/s) are placeholders, not used by the dynamics.
Frame: vertical plane x-z, gravity -z, angles from the horizontal about -y; it gives the same
Y theta, M and G as armctl's closed-form two_link_planar (tested to 1e-12).
-->
<robot name="two_link_planar">
  <link name="base"/>
  <joint name="q1" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit effort="150.0" velocity="10.0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.5 0.0 0.0" rpy="0 0 0"/>
      <mass value="10.0"/>
      <inertia ixx="0.008333333333333333" ixy="0.0" ixz="0.0" iyy="0.8333333333333334" iyz="0.0" izz="0.8333333333333334"/>
    </inertial>
  </link>
  <joint name="q2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="1.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit effort="35.0" velocity="10.0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.5 0.0 0.0" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.004166666666666667" ixy="0.0" ixz="0.0" iyy="0.4166666666666667" iyz="0.0" izz="0.4166666666666667"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link2"/>
    <child link="tool"/>
    <origin xyz="1.0 0.0 0.0" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
