<!--
  The two-link arm of section 4 of the paper (dob-ilc-paper.txt).

  Point masses m1 = m2 = 0.5 kg at the link tips, l1 = 1.0 m, l2 = 1.4 m, moving in the vertical
  x-z plane. Joint angles follow the paper: q1 is measured from the horizontal (+x), counter-clockwise
  as seen from -y (towards +z), so q1 = -pi/2 hangs straight down; q2 is link 2 relative to link 1.
  The hinge axis is therefore -y. Gravity 9.81 m/s^2 along -z.

  Each tip mass carries a tiny rotational inertia (1e-6 kg m^2 about every axis through the mass)
  because MuJoCo rejects a moving body with zero inertia. It adds 2e-6 kg m^2 to M11 and 1e-6 to
  M12 and M22; tests account for it exactly (see dynamics::TwoLinkArm::tip_inertia).

  The link geoms are visual only: they have no mass (the explicit <inertial> wins) and no contacts.
  Torque enters through two motor actuators (gear 1, unlimited); the paper's disturbance d(t) enters
  through qfrc_applied, set by the program.
-->
<mujoco model="two_link_paper">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <default>
    <geom contype="0" conaffinity="0" group="1"/>
    <joint type="hinge" axis="0 -1 0" limited="false" damping="0" armature="0" frictionloss="0"/>
  </default>
  <worldbody>
    <light pos="0 -4 3" dir="0 0.8 -0.6"/>
    <geom name="base" type="cylinder" pos="0 0 0" zaxis="0 1 0" size="0.06 0.04" rgba="0.3 0.3 0.3 1"/>
    <body name="link1" pos="0 0 0">
      <joint name="q1"/>
      <inertial pos="1.0 0 0" mass="0.5" diaginertia="1e-6 1e-6 1e-6"/>
      <geom name="link1" type="capsule" fromto="0 0 0 1.0 0 0" size="0.03" rgba="0.2 0.5 0.8 1"/>
      <geom name="mass1" type="sphere" pos="1.0 0 0" size="0.06" rgba="0.8 0.3 0.2 1"/>
      <body name="link2" pos="1.0 0 0">
        <joint name="q2"/>
        <inertial pos="1.4 0 0" mass="0.5" diaginertia="1e-6 1e-6 1e-6"/>
        <geom name="link2" type="capsule" fromto="0 0 0 1.4 0 0" size="0.025" rgba="0.2 0.7 0.5 1"/>
        <geom name="mass2" type="sphere" pos="1.4 0 0" size="0.06" rgba="0.8 0.3 0.2 1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="tau1" joint="q1" gear="1" ctrllimited="false"/>
    <motor name="tau2" joint="q2" gear="1" ctrllimited="false"/>
  </actuator>
</mujoco>
