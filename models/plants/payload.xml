<!--
  Plant variant for robustness tests. Identical to the nominal arm models/two_link.xml (the
  arm the controller's model assumes: point masses m1 = m2 = 0.5 kg at the link tips, each with
  diaginertia 1e-6 kg m^2; l1 = 1.0 m, l2 = 1.4 m; hinge axis 0 -1 0, motion in the x-z plane;
  gravity 9.81 m/s^2 along -z; RK4, timestep 1 ms; contacts disabled; joints q1, q2 unlimited;
  motors tau1 -> q1 and tau2 -> q2, gear 1, ctrllimited false) EXCEPT for what is listed below.
  Joint names, angle conventions, actuators and everything not listed are unchanged, so the same
  controller drives this file without modification. The geoms stay visual only (no mass, since
  inertiafromgeom is false, and no contacts).

  DIFFERENCE: a 0.2 kg point payload at the tip of link 2. It is modelled as a separate body
  "payload", a child of link2 at pos 1.4 0 0 (the tip of link 2, where the 0.5 kg tip mass
  also is) with NO joint, so it is welded rigidly to link 2; its inertial is mass 0.2 kg at the
  body origin with diaginertia 1e-6 1e-6 1e-6 kg m^2 (MuJoCo needs a non-zero inertia). The two
  nominal tip masses (0.5 kg each) are unchanged. Dynamically this equals a link-2 tip mass of
  0.7 kg, except that the payload's own 1e-6 kg m^2 adds another 1e-6 to M11, M12 and M22
  (so the tiny-inertia terms are 3e-6, 2e-6, 2e-6 instead of the nominal 2e-6, 1e-6, 1e-6).
  Total mass 1.2 kg. A visual box geom (no mass, no contacts) marks the payload.

  WHY: the classic "the robot picked something up" scenario. Unlike a uniform mass scaling the
  error is localised at the distal end, so it changes the relative size of the entries of
  M(q) and g(q) and cannot be absorbed by a single scalar gain: with the arm straight, the
  payload adds 0.2 x 1.4^2 = 0.392 kg m^2 to M22 (nominal 0.98) and 0.2 x 2.4^2 = 1.152 kg m^2
  to M11 (nominal 3.38), and unmodelled static gravity torques of up to 4.71 N m at joint 1 and
  2.75 N m at joint 2 (arm horizontal).
-->
<mujoco model="two_link_paper_payload">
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
        <body name="payload" pos="1.4 0 0">
          <!-- no joint: welded to link2 -->
          <inertial pos="0 0 0" mass="0.2" diaginertia="1e-6 1e-6 1e-6"/>
          <geom name="payload" type="box" size="0.05 0.05 0.05" rgba="0.9 0.8 0.1 1"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="tau1" joint="q1" gear="1" ctrllimited="false"/>
    <motor name="tau2" joint="q2" gear="1" ctrllimited="false"/>
  </actuator>
</mujoco>
