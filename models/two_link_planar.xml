<!-- The paper's case-study arm (Table I) in MJCF, for the MuJoCo plant (docs/simulation.md):
     two links in the vertical x-z plane, gravity -z, both links along +x at q = 0 (horizontal).
     Hinge axes are -y, so a positive angle lifts a link (angles from the horizontal, as the model's
     potential energy g (theta4 sin q1 + theta5 sin(q1 + q2))); joint 2 sits in link 1's frame, so
     q2 is relative to link 1. Body frames: x along the link, z in the plane, y the joint axis; the
     in-plane moment about the centre of mass is diaginertia's second entry (I1 = m1 l1^2 / 12,
     I2 = m2 l2^2 / 12); the first only has to satisfy MuJoCo's triangle inequality and never enters
     planar motion. No geoms (no contacts), no damping, armature or friction: the nominal arm.
     Joint names are the robot's joint_names() (joint1, joint2). The plant sets RK4 and its own
     timestep; the values below are only for standalone use. -->
<mujoco model="two_link_planar">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 -9.81" integrator="RK4" timestep="0.0001">
    <flag contact="disable"/>
  </option>
  <worldbody>
    <body name="link1" pos="0 0 0">
      <joint name="joint1" type="hinge" pos="0 0 0" axis="0 -1 0" damping="0" armature="0"
             frictionloss="0" limited="false"/>
      <inertial pos="0.5 0 0" mass="10" diaginertia="0.008333333333333333 0.8333333333333334 0.8333333333333334"/>
      <body name="link2" pos="1 0 0">
        <joint name="joint2" type="hinge" pos="0 0 0" axis="0 -1 0" damping="0" armature="0"
               frictionloss="0" limited="false"/>
        <inertial pos="0.5 0 0" mass="5" diaginertia="0.004166666666666667 0.4166666666666667 0.4166666666666667"/>
      </body>
    </body>
  </worldbody>
</mujoco>
